#!/usr/bin/env python3
"""Issue 24's figures: the bunny scan to G-code against PrusaSlicer 2.5 slicing its mesh, and
the bunny to contours, runs interleaved, medians.

    python3 scripts/gcode-speed.py [--runs 3] [--mlsslice BIN] [--old BIN] [--threads 2]

Each round runs, one after the other (so a busy machine slows all alike):
- `mlsslice slice bun_zipper.ply --units 1000 --axis 0,1,0 -o b.gcode` (the points to G-code),
- with `--old`, the same with the old binary,
- `prusa-slicer --export-gcode` of the bunny's mesh with the settings matched to ours
  (the STL and the config as `scripts/vs_prusaslicer.py` writes them; 0.2 mm layers),
- `mlsslice slice bun_zipper.ply --axis 0,1,0 -o b.cli` (contours only), and the old binary's.

It prints the medians of the wall-clock times (each process timed whole), ours / PrusaSlicer's
and the issue's targets: G-code ≤ 5 s and ≤ 0.25 × PrusaSlicer's, contours ≤ 0.30 s; then the
medians of the stage times our binary reports (`seconds …` of its summary). The load average
is printed before and after: read the ratios, not single figures, on a shared machine.
Plain Python 3 (no numpy); PrusaSlicer from Debian's `prusa-slicer`.
"""
import argparse
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared"


def matched_config():
    """PrusaSlicer's config matched to our FDM defaults: `vs_prusaslicer.py`'s (read from
    its source, so that script's numpy is not needed here)."""
    src = (Path(__file__).resolve().parent / "vs_prusaslicer.py").read_text()
    return re.search(r'CONFIG = """\\\n(.*?)"""', src, re.S).group(1)


def write_stl_mm(ply, stl):
    """The PLY mesh (metres, y up) as an ASCII STL in mm, z up, its bottom at z = 0, as
    `vs_prusaslicer.py` writes it."""
    with open(ply, "rb") as f:
        n_v = n_f = 0
        while True:
            line = f.readline().decode("ascii", "replace").strip()
            if line.startswith("element vertex"):
                n_v = int(line.split()[-1])
            elif line.startswith("element face"):
                n_f = int(line.split()[-1])
            elif line == "end_header":
                break
        v = []
        for _ in range(n_v):
            x, y, z = map(float, f.readline().split()[:3])
            v.append((x * 1000.0, -z * 1000.0, y * 1000.0))
        faces = []
        for _ in range(n_f):
            w = f.readline().split()
            idx = list(map(int, w[1 : 1 + int(w[0])]))
            faces += [(idx[0], idx[j], idx[j + 1]) for j in range(1, len(idx) - 1)]
    z0 = min(p[2] for p in v)
    v = [(x, y, z - z0) for x, y, z in v]
    with open(stl, "w") as out:
        out.write("solid bunny\n")
        for a, b, c in faces:
            pa, pb, pc = v[a], v[b], v[c]
            u = [pb[i] - pa[i] for i in range(3)]
            w = [pc[i] - pa[i] for i in range(3)]
            n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
            length = sum(c * c for c in n) ** 0.5 or 1.0
            out.write(f" facet normal {n[0] / length:e} {n[1] / length:e} {n[2] / length:e}\n  outer loop\n")
            for p in (pa, pb, pc):
                out.write(f"   vertex {p[0]:e} {p[1]:e} {p[2]:e}\n")
            out.write("  endloop\n endfacet\n")
        out.write("endsolid bunny\n")


def run(cmd, cwd):
    """Wall-clock seconds of `cmd` and its stderr."""
    t = time.perf_counter()
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - t
    if r.returncode != 0:
        sys.exit(f"{' '.join(map(str, cmd))} failed:\n{r.stderr[-2000:]}")
    return wall, r.stderr


def stages(stderr):
    """The stage times of one `mlsslice slice` summary, and the process stage's."""
    out = {}
    m = re.search(r"seconds\s+(.*)", stderr)
    if m:
        out.update({k: float(v) for k, v in re.findall(r"(\w+) ([0-9.]+)", m.group(1))})
    m = re.search(r"process\s+fdm:.*\(([0-9.]+) s", stderr)
    if m:
        out["process"] = float(m.group(1))
    return out


def load():
    return " ".join(Path("/proc/loadavg").read_text().split()[:3])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--mlsslice", default=str(ROOT / "target" / "release" / "mlsslice"))
    ap.add_argument("--old", help="an older mlsslice binary, timed in the same rounds")
    ap.add_argument("--out", default=str(ROOT / "target" / "gcode-speed"))
    ap.add_argument("--ply", default=str(SHARED / "data/real/stanford_bunny/reconstruction/bun_zipper.ply"))
    ap.add_argument("--no-prusaslicer", action="store_true", help="time our binaries only")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    ply = str(Path(args.ply).resolve())
    prusa = shutil.which("prusa-slicer")
    if prusa is None and not args.no_prusaslicer:
        sys.exit("prusa-slicer is not installed (Debian: apt-get install prusa-slicer)")
    binaries = {"ours": args.mlsslice}
    if args.old:
        binaries["old"] = args.old
    for b in binaries.values():
        if not Path(b).exists():
            sys.exit(f"{b} is missing: cargo build --release -p mls-slicer")
    if not args.no_prusaslicer:
        stl = out / "bunny.stl"
        write_stl_mm(args.ply, stl)
        ini = out / "matched.ini"
        ini.write_text(matched_config())
    threads = ["--threads", str(args.threads)]
    times = {}
    stage_times = {}
    print(f"load average before: {load()}", file=sys.stderr)
    for i in range(args.runs):
        for name, b in binaries.items():
            cmd = [b, "slice", ply, "--units", "1000", "--axis", "0,1,0", *threads, "-o", str(out / f"{name}.gcode")]
            wall, err = run(cmd, out)
            times.setdefault(f"{name} gcode", []).append(wall)
            stage_times.setdefault(f"{name} gcode", []).append(stages(err))
        if not args.no_prusaslicer:
            cmd = [prusa, "--export-gcode", "--load", str(ini), "-o", str(out / "prusaslicer.gcode"), str(stl)]
            times.setdefault("prusaslicer gcode", []).append(run(cmd, out)[0])
        for name, b in binaries.items():
            cmd = [b, "slice", ply, "--axis", "0,1,0", *threads, "-o", str(out / f"{name}.cli")]
            wall, err = run(cmd, out)
            times.setdefault(f"{name} contours", []).append(wall)
            stage_times.setdefault(f"{name} contours", []).append(stages(err))
        print(f"round {i + 1} of {args.runs}: " + ", ".join(f"{k} {v[-1]:.2f} s" for k, v in times.items()), file=sys.stderr)
    print(f"load average after: {load()}", file=sys.stderr)
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"medians of {args.runs} interleaved runs, {args.threads} threads (seconds, wall clock, whole process)\n")
    print("| run | median | all |\n|---|---:|---|")
    for k, v in times.items():
        print(f"| {k} | {med[k]:.2f} | {', '.join(f'{t:.2f}' for t in v)} |")
    print()
    if "prusaslicer gcode" in med:
        ratio = med["ours gcode"] / med["prusaslicer gcode"]
        print(f"ours / PrusaSlicer: {ratio:.3f} (target ≤ 0.25: {'met' if ratio <= 0.25 else 'not met'})")
    print(f"bunny to G-code: {med['ours gcode']:.2f} s (target ≤ 5 s: {'met' if med['ours gcode'] <= 5 else 'not met'})")
    print(f"bunny to contours: {med['ours contours']:.2f} s (target ≤ 0.30 s: {'met' if med['ours contours'] <= 0.30 else 'not met'})")
    if args.old:
        print(f"old / ours: G-code {med['old gcode'] / med['ours gcode']:.2f}×, contours {med['old contours'] / med['ours contours']:.2f}×")
    keys = ["surface", "samples", "plan", "contours", "measure", "process", "write", "total"]
    print("\nmedians of the stage times the binary reports (s)\n")
    print("| run | " + " | ".join(keys) + " |\n|---|" + "---:|" * len(keys))
    for k, rows in stage_times.items():
        cells = []
        for key in keys:
            vals = [r[key] for r in rows if key in r]
            cells.append(f"{statistics.median(vals):.3f}" if vals else "–")
        print(f"| {k} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
