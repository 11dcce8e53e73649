#!/usr/bin/env python3
"""mlsslice's G-code of a scan against PrusaSlicer 2.5's of the scan's mesh, side by side.

    python3 scripts/vs_prusaslicer.py [--runs 3] [--out target/vs-prusaslicer] [--ply PLY]

It needs numpy (and shapely for the G-code figures, matplotlib for the layer plot) and
PrusaSlicer 2.5 (Debian: `apt-get install prusa-slicer`); printrun's gcoder (Debian
`printrun`, read with /usr/bin/python3) parses both files where it is installed.

What it does, on the Stanford bunny (`../shared/data/real/stanford_bunny/reconstruction/
bun_zipper.ply`, metres, y up):
1. writes the mesh as an STL in mm, z up, and a PrusaSlicer config matched to mlsslice's
   FDM defaults (0.4 nozzle, 0.45 width, 2 perimeters, 20% rectilinear at 45°, 0.8/0.6 mm
   skins, 40/20/150 mm/s, 0.8 mm retraction at 35 mm/s, a skirt at 3 mm, aligned seams,
   0.0125 mm resolution, 1000 mm/s² acceleration; 0.2 mm layers);
2. runs `mlsslice slice bun_zipper.ply --units 1000 --axis 0,1,0 -o ours.gcode` (the
   points) and `prusa-slicer --export-gcode` (the mesh), interleaved, `--runs` times each,
   and takes the median wall-clock time;
3. prints a Markdown table: layers, extrusion moves and their lengths, travels and
   retractions, the slicers' own print-time estimates and printrun's, filament, deposited
   volume against the mesh's, and `../shared/tools/gcodestat.py`'s figures; and draws three
   layers of each next to each other (`layers.png`).
"""
import argparse
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared"
sys.path.insert(0, str(SHARED / "tools"))

CONFIG = """\
bed_shape = 0x0,220x0,220x220,0x220
bed_temperature = 60
first_layer_bed_temperature = 60
temperature = 210
first_layer_temperature = 210
nozzle_diameter = 0.4
filament_diameter = 1.75
layer_height = 0.2
first_layer_height = 0.2
extrusion_width = 0.45
first_layer_extrusion_width = 0.45
perimeter_extrusion_width = 0.45
external_perimeter_extrusion_width = 0.45
infill_extrusion_width = 0.45
solid_infill_extrusion_width = 0.45
top_infill_extrusion_width = 0.45
perimeters = 2
fill_density = 20%
fill_pattern = rectilinear
fill_angle = 45
infill_anchor = 600%
infill_anchor_max = 50
top_solid_layers = 1
bottom_solid_layers = 1
top_solid_min_thickness = 0.8
bottom_solid_min_thickness = 0.6
perimeter_speed = 40
external_perimeter_speed = 40
small_perimeter_speed = 40
infill_speed = 40
solid_infill_speed = 40
top_solid_infill_speed = 40
gap_fill_speed = 40
bridge_speed = 40
first_layer_speed = 20
travel_speed = 150
retract_length = 0.8
retract_speed = 35
retract_before_travel = 2
retract_lift = 0
skirts = 1
skirt_distance = 3
skirt_height = 1
brim_width = 0
seam_position = aligned
gcode_resolution = 0.0125
gcode_flavor = marlin2
machine_limits_usage = time_estimate_only
machine_max_acceleration_extruding = 1000
machine_max_acceleration_travel = 1000
machine_max_acceleration_x = 1000
machine_max_acceleration_y = 1000
default_acceleration = 1000
support_material = 0
gcode_comments = 0
use_relative_e_distances = 1
layer_gcode = G92 E0
"""


def read_ply(path):
    """Vertices (N, 3) and triangles (M, 3) of an ASCII PLY mesh."""
    with open(path, "rb") as f:
        n_v = n_f = 0
        while True:
            line = f.readline().decode("ascii", "replace").strip()
            if line.startswith("element vertex"):
                n_v = int(line.split()[-1])
            elif line.startswith("element face"):
                n_f = int(line.split()[-1])
            elif line == "end_header":
                break
        v = np.array([list(map(float, f.readline().split()[:3])) for _ in range(n_v)])
        faces = []
        for _ in range(n_f):
            w = f.readline().split()
            k = int(w[0])
            idx = list(map(int, w[1 : 1 + k]))
            faces += [[idx[0], idx[j], idx[j + 1]] for j in range(1, k - 1)]
    return v, np.array(faces)


def write_stl(path, v, f):
    """An ASCII STL of triangles `f` over vertices `v`."""
    with open(path, "w") as out:
        out.write("solid bunny\n")
        for a, b, c in v[f]:
            n = np.cross(b - a, c - a)
            n = n / (np.linalg.norm(n) or 1.0)
            out.write(f" facet normal {n[0]:e} {n[1]:e} {n[2]:e}\n  outer loop\n")
            for p in (a, b, c):
                out.write(f"   vertex {p[0]:e} {p[1]:e} {p[2]:e}\n")
            out.write("  endloop\n endfacet\n")
        out.write("endsolid bunny\n")


def mesh_volume(v, f):
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    return abs(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def timed(cmd, cwd):
    t = time.perf_counter()
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{' '.join(map(str, cmd))} failed:\n{r.stderr[-2000:]}")
    return time.perf_counter() - t


def figures(path, filament=1.75):
    """The figures of one G-code file."""
    lines = Path(path).read_text(errors="replace").splitlines()
    e_total = 0.0
    retracts = 0
    for raw in lines:
        s = raw.split(";")[0].strip()
        if not s.startswith(("G1", "G0")):
            continue
        m = re.search(r"\bE([-+]?\d*\.?\d+)", s)
        if m:
            e = float(m.group(1))
            if e < 0:
                retracts += 1
            e_total += e
    own = None
    for raw in lines[:200] + lines[-400:]:
        m = re.match(r";TIME:(\d+)", raw)
        if m:
            own = int(m.group(1))
        m = re.match(r"; estimated printing time \(normal mode\) = (.+)", raw)
        if m:
            own = sum(int(n) * {"d": 86400, "h": 3600, "m": 60, "s": 1}[u] for n, u in re.findall(r"(\d+)([dhms])", m.group(1)))
    out = dict(lines=len(lines), retracts=retracts, own_time=own,
               filament_m=e_total / 1000.0, volume=e_total * math.pi * filament ** 2 / 4)
    try:
        import gcodestat as gs

        g = gs.parse(path)
        L = gs.ext_lengths(g)
        h = gs.heights(g)
        st = np.abs(np.diff(h[1:])) if len(h) > 2 else np.zeros(0)
        bad, n = gs.travels_leaving(g)
        runs = [np.linalg.norm(np.diff(P, axis=0), axis=1).sum() for Ly in g["layers"] for P in gs.paths(Ly, ("FILL", "INTERNAL INFILL"))]
        seam = gs.seam_steps(g)
        travels = [m for Ly in g["layers"] for m in Ly["moves"] if m["kind"] == "travel"]
        out.update(
            layers=len(g["layers"]), moves=len(L),
            under_005=100 * float(np.mean(L < 0.05)) if len(L) else 0.0,
            under_002=100 * float(np.mean(L < 0.02)) if len(L) else 0.0,
            median_move=float(np.median(L)) if len(L) else 0.0,
            steps=int(np.sum(st > 0.05 + 1e-6)), max_step=float(np.nanmax(st)) if len(st) else 0.0,
            travels=len(travels), unretracted=n, leaving=len(bad),
            fill_run=float(np.mean(runs)) if runs else 0.0,
            seam=float(np.median(seam)) if len(seam) else float("nan"),
            feed_time=gs.simple_time(g), gcodestat=g,
        )
    except ImportError as e:
        out["note"] = f"gcodestat needs numpy and shapely: {e}"
    return out


def printrun(path):
    """(unparsed lines, estimated seconds) by printrun's gcoder, or None without it."""
    py = "/usr/bin/python3"
    code = (
        "import sys\nfrom printrun import gcoder\n"
        "g = gcoder.GCode(open(sys.argv[1]).readlines())\n"
        "bad = sum(1 for l in g.lines if l.raw.strip() and not l.raw.strip().startswith(';') and l.command is None)\n"
        "d = g.estimate_duration()[1]\n"
        "print(bad, d.total_seconds() if hasattr(d, 'total_seconds') else d)\n"
    )
    if not Path(py).exists():
        return None
    r = subprocess.run([py, "-c", code, str(path)], capture_output=True, text=True)
    if r.returncode != 0:
        return None
    bad, secs = r.stdout.split()
    return int(bad), float(secs)


def hms(s):
    if s is None:
        return "–"
    s = int(round(s))
    return f"{s // 3600} h {s % 3600 // 60:02d} min"


def plot(ours, theirs, out):
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    colours = {"WALL-OUTER": "tab:red", "EXTERNAL PERIMETER": "tab:red", "WALL-INNER": "tab:orange",
               "PERIMETER": "tab:orange", "SKIN": "tab:blue", "SOLID INFILL": "tab:blue",
               "TOP SOLID INFILL": "tab:blue", "BRIDGE INFILL": "tab:cyan", "FILL": "tab:green",
               "INTERNAL INFILL": "tab:green", "SKIRT": "tab:gray", "SKIRT/BRIM": "tab:gray",
               "GAP FILL": "tab:purple"}
    fig, axes = plt.subplots(3, 2, figsize=(10, 15))
    for col, (name, g) in enumerate((("mlsslice (the scan's points)", ours), ("PrusaSlicer 2.5 (the mesh)", theirs))):
        top = max(Ly["z"] or 0 for Ly in g["layers"])
        for row, frac in enumerate((0.1, 0.5, 0.85)):
            want = frac * top
            Ly = min(g["layers"], key=lambda L: abs((L["z"] or 0) - want))
            ax = axes[row][col]
            for m in Ly["moves"]:
                if m["kind"] != "ext":
                    continue
                (x0, y0), (x1, y1) = m["a"], m["b"]
                ax.plot([x0, x1], [y0, y1], color=colours.get(m["type"], "k"), lw=0.6)
            ax.set_aspect("equal")
            ax.set_title(f"{name}\nz = {Ly['z']:.2f} mm", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--out", default=str(ROOT / "target" / "vs-prusaslicer"))
    ap.add_argument("--ply", default=str(SHARED / "data/real/stanford_bunny/reconstruction/bun_zipper.ply"))
    ap.add_argument("--mlsslice", default=str(ROOT / "target" / "release" / "mlsslice"))
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    prusa = shutil.which("prusa-slicer")
    if prusa is None:
        sys.exit("prusa-slicer is not installed (Debian: apt-get install prusa-slicer)")
    if not Path(args.mlsslice).exists():
        sys.exit(f"{args.mlsslice} is missing: cargo build --release -p mls-slicer")
    v, f = read_ply(args.ply)
    # Metres, y up → mm, z up (x, y, z) → (x, −z, y), the bottom on the bed.
    vm = np.stack([v[:, 0], -v[:, 2], v[:, 1]], axis=1) * 1000.0
    vm[:, 2] -= vm[:, 2].min()
    stl = out / "bunny.stl"
    write_stl(stl, vm, f)
    ini = out / "matched.ini"
    ini.write_text(CONFIG)
    ours_cmd = [args.mlsslice, "slice", str(Path(args.ply).resolve()), "--units", "1000", "--axis", "0,1,0", "-q", "-o", str(out / "ours.gcode")]
    theirs_cmd = [prusa, "--export-gcode", "--load", str(ini), "-o", str(out / "prusaslicer.gcode"), str(stl)]
    t_ours, t_theirs = [], []
    for _ in range(args.runs):
        t_ours.append(timed(ours_cmd, out))
        t_theirs.append(timed(theirs_cmd, out))
    a, b = figures(out / "ours.gcode"), figures(out / "prusaslicer.gcode")
    pa, pb = printrun(out / "ours.gcode"), printrun(out / "prusaslicer.gcode")
    vol = mesh_volume(vm, f)
    med_a, med_b = statistics.median(t_ours), statistics.median(t_theirs)
    rows = [
        ("wall-clock time, median of %d (s)" % args.runs, f"{med_a:.2f}", f"{med_b:.2f}"),
        ("layers", a.get("layers"), b.get("layers")),
        ("lines in the file", a["lines"], b["lines"]),
        ("extrusion moves", a.get("moves"), b.get("moves")),
        ("  shorter than 0.05 mm (%)", f"{a.get('under_005', 0):.2f}", f"{b.get('under_005', 0):.2f}"),
        ("  shorter than 0.02 mm (%)", f"{a.get('under_002', 0):.2f}", f"{b.get('under_002', 0):.2f}"),
        ("  median length (mm)", f"{a.get('median_move', 0):.3f}", f"{b.get('median_move', 0):.3f}"),
        ("adjacent height steps > 0.05 mm (max)", f"{a.get('steps')} ({a.get('max_step', 0):.3f})", f"{b.get('steps')} ({b.get('max_step', 0):.3f})"),
        ("travels", a.get("travels"), b.get("travels")),
        ("retractions", a["retracts"], b["retracts"]),
        ("unretracted travels > 2 mm", a.get("unretracted"), b.get("unretracted")),
        ("infill run mean (mm)", f"{a.get('fill_run', 0):.1f}", f"{b.get('fill_run', 0):.1f}"),
        ("seam step median (mm)", f"{a.get('seam', float('nan')):.2f}", f"{b.get('seam', float('nan')):.2f}"),
        ("own print-time estimate", hms(a["own_time"]), hms(b["own_time"])),
        ("printrun's estimate", hms(pa[1]) if pa else "–", hms(pb[1]) if pb else "–"),
        ("time at feed rates (gcodestat)", hms(a.get("feed_time")), hms(b.get("feed_time"))),
        ("filament (m)", f"{a['filament_m']:.2f}", f"{b['filament_m']:.2f}"),
        ("deposited volume / mesh volume", f"{a['volume'] / vol:.3f}", f"{b['volume'] / vol:.3f}"),
        ("lines printrun's gcoder did not parse", pa[0] if pa else "–", pb[0] if pb else "–"),
    ]
    print(f"mesh volume {vol:.0f} mm³; ratio of times ours / PrusaSlicer's {med_a / med_b:.3f} "
          f"(ours {', '.join(f'{t:.2f}' for t in t_ours)}; PrusaSlicer {', '.join(f'{t:.2f}' for t in t_theirs)})\n")
    print("| | mlsslice, the scan's points | PrusaSlicer 2.5, the mesh |\n|---|---|---|")
    for r in rows:
        print(f"| {r[0]} | {r[1]} | {r[2]} |")
    if "gcodestat" in a and "gcodestat" in b:
        png = plot(a["gcodestat"], b["gcodestat"], out / "layers.png")
        if png:
            print(f"\nthree layers drawn: {png}")


if __name__ == "__main__":
    main()
