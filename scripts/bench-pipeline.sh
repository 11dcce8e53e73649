#!/usr/bin/env bash
# Whole-pipeline timing of the real `mlsslice slice` binary on the Stanford bunny.
#
# Usage: scripts/bench-pipeline.sh [INPUT.ply]        (default: the bunny below)
#   N=7            runs per case (the medians are over these)
#   SCALE_THREADS=1  --threads for the point-count and 1/δ scaling cases
#   SKIP_SCALING=1   only the thread comparison
#
# Prints Markdown tables: the median of every stage time the binary reports and of the wall
# time (date +%s.%N around the process) for --threads 1 and 2 with the speed-up; then how
# the time grows with the number of points (the bunny subsampled to every 2nd / 4th point,
# and MLS-upsampled with the `upsample` binary of mlsslice-experiments, k = 1 and 3
# projected jittered copies per point) and with 1/δ (cusp 1 %, 0.5 %, 0.25 %, 0.125 % of
# the height, chord half the cusp), with a least-squares exponent of each. Needs bash,
# python3 and cargo only.
#
# The machine may be shared: the medians are what to read, and two runs of this script
# can differ by 10 % or more.
set -euo pipefail

cd "$(dirname "$0")/.."
INPUT=${1:-/work/shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply}
N=${N:-7}
SCALE_THREADS=${SCALE_THREADS:-1}
AXIS=${AXIS:-0,1,0}

if [[ ! -f "$INPUT" ]]; then
    echo "bench-pipeline: $INPUT not found" >&2
    exit 1
fi

echo "building release binaries..." >&2
cargo build --release -q -p mls-slicer --bin mlsslice
cargo build --release -q -p mlsslice-experiments --bin upsample
BIN=target/release/mlsslice
UPSAMPLE=target/release/upsample

TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
RECORDS="$TMP/records.tsv"
: >"$RECORDS"

# run_once GROUP LABEL INPUT THREADS CUSP_FRACTION [extra slice flags...]: one run, one
# record. CUSP_FRACTION is of the model height; "" means the CLI default (0.5 %). The
# stage times come from the summary line on stderr (the JSON's own `stats.seconds` is
# written before the write stage ends, so it lacks `write`).
run_once() {
    local group=$1 label=$2 input=$3 threads=$4 frac=$5
    shift 5
    local flags=()
    if [[ -n "$frac" ]]; then
        local cusp chord
        cusp=$(python3 -c "print($frac * $HEIGHT)")
        chord=$(python3 -c "print(0.5 * $frac * $HEIGHT)")
        flags+=(--cusp "$cusp" --chord "$chord")
    fi
    local t0 t1
    t0=$(date +%s.%N)
    "$BIN" slice "$input" -o "$TMP/out.json" --axis "$AXIS" --threads "$threads" \
        "${flags[@]}" "$@" 2>"$TMP/summary.txt"
    t1=$(date +%s.%N)
    python3 - "$TMP/out.json" "$TMP/summary.txt" "$group" "$label" "$threads" \
        "${frac:-0.005}" "$t0" "$t1" >>"$RECORDS" <<'PY'
import json, re, sys
path, summary, group, label, threads, frac, t0, t1 = sys.argv[1:]
s = json.load(open(path))["stats"]
line = next(l for l in open(summary) if l.strip().startswith("seconds"))
sec = {k: float(v) for k, v in re.findall(r"(\w+) ([0-9.]+)", line.split("seconds", 1)[1])}
stages = ["read", "surface", "samples", "plan", "contours", "write", "total"]
row = [group, label, threads, frac, str(s["points_in"]), str(s["layers"]),
       str(s["contour_points"]), f"{float(t1) - float(t0):.6f}"]
row += [f"{sec.get(k, 0.0):.6f}" for k in stages]
print("\t".join(row))
PY
}

# run_case: N runs of one case.
run_case() {
    echo "  $1 / $2: $N runs (threads $4)" >&2
    for ((i = 1; i <= N; i++)); do
        run_once "$@"
    done
}

# The model height along the axis, from the CLI's default cusp (0.5 % of the height).
"$BIN" slice "$INPUT" -o "$TMP/out.json" --axis "$AXIS" --threads 2 --quiet
HEIGHT=$(python3 -c "import json; print(json.load(open('$TMP/out.json'))['params']['cusp'] / 0.005)")
echo "model height along $AXIS: $HEIGHT" >&2

echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
echo "threads: $N runs each, 1 and 2 threads interleaved" >&2
for ((i = 1; i <= N; i++)); do
    run_once threads "--threads 1" "$INPUT" 1 ""
    run_once threads "--threads 2" "$INPUT" 2 ""
done

if [[ -z "${SKIP_SCALING:-}" ]]; then
    echo "preparing subsampled and upsampled clouds..." >&2
    python3 - "$INPUT" "$TMP" <<'PY'
# Every k-th vertex of a PLY (ASCII or binary) or XYZ file, as XYZ text.
import struct, sys
src, tmp = sys.argv[1:]
data = open(src, "rb").read()
points = []
if data.startswith(b"ply"):
    end = data.index(b"end_header") + len(b"end_header")
    end = data.index(b"\n", end) + 1
    header = data[:end].decode("ascii").splitlines()
    fmt = header[1].split()[1]
    count, props, in_vertex = 0, [], False
    sizes = {"float": "f", "float32": "f", "double": "d", "float64": "d", "uchar": "B",
             "uint8": "B", "char": "b", "int8": "b", "short": "h", "int16": "h",
             "ushort": "H", "uint16": "H", "int": "i", "int32": "i", "uint": "I",
             "uint32": "I"}
    for line in header:
        w = line.split()
        if w[:2] == ["element", "vertex"]:
            count, in_vertex = int(w[2]), True
        elif w and w[0] == "element":
            in_vertex = False
        elif in_vertex and w and w[0] == "property":
            props.append((w[2], w[1]))
    names = [n for n, _ in props]
    ix, iy, iz = names.index("x"), names.index("y"), names.index("z")
    if fmt == "ascii":
        lines = data[end:].decode("ascii").splitlines()[:count]
        for line in lines:
            v = line.split()
            points.append((v[ix], v[iy], v[iz]))
    else:
        order = "<" if fmt == "binary_little_endian" else ">"
        rec = struct.Struct(order + "".join(sizes[t] for _, t in props))
        for i in range(count):
            v = rec.unpack_from(data, end + i * rec.size)
            points.append(tuple(repr(v[j]) for j in (ix, iy, iz)))
else:
    for line in data.decode().splitlines():
        v = line.replace(",", " ").split()
        if len(v) >= 3 and not line.startswith("#"):
            points.append(tuple(v[:3]))
for k in (2, 4):
    with open(f"{tmp}/sub{k}.xyz", "w") as f:
        for p in points[::k]:
            f.write(" ".join(p) + "\n")
PY
    "$UPSAMPLE" "$INPUT" "$TMP/up1.ply" 1 >&2
    "$UPSAMPLE" "$INPUT" "$TMP/up3.ply" 3 >&2

    echo "points (threads $SCALE_THREADS):" >&2
    # The upsampled files carry the MLS normals; --recompute-normals makes every case
    # estimate its normals, as the raw bunny must.
    run_case points "every 4th point" "$TMP/sub4.xyz" "$SCALE_THREADS" ""
    run_case points "every 2nd point" "$TMP/sub2.xyz" "$SCALE_THREADS" ""
    run_case points "bunny" "$INPUT" "$SCALE_THREADS" ""
    run_case points "upsampled k=1" "$TMP/up1.ply" "$SCALE_THREADS" "" --recompute-normals
    run_case points "upsampled k=3" "$TMP/up3.ply" "$SCALE_THREADS" "" --recompute-normals

    echo "1/δ (threads $SCALE_THREADS):" >&2
    for frac in 0.01 0.005 0.0025 0.00125; do
        run_case delta "cusp $(python3 -c "print(f'{$frac * 100:g} %')")" "$INPUT" \
            "$SCALE_THREADS" "$frac"
    done
fi

echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
python3 - "$RECORDS" "$N" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'PY'
import math, statistics, sys
path, n, load = sys.argv[1], sys.argv[2], sys.argv[3]
stages = ["read", "surface", "samples", "plan", "contours", "write", "total"]
cases = {}
for line in open(path):
    f = line.rstrip("\n").split("\t")
    key = (f[0], f[1])
    c = cases.setdefault(key, {"threads": f[2], "frac": float(f[3]), "points": int(f[4]),
                               "layers": int(f[5]), "cpts": int(f[6]), "wall": [],
                               **{s: [] for s in stages}})
    c["wall"].append(float(f[7]))
    for s, v in zip(stages, f[8:]):
        c[s].append(float(v))
med = statistics.median

def table(group, first):
    rows = [(k[1], c) for k, c in cases.items() if k[0] == group]
    if not rows:
        return []
    print(f"| {first} | threads | points | layers | contour pts | "
          + " | ".join(stages) + " | wall |")
    print("|" + "---|" * (len(stages) + 6))
    for label, c in rows:
        cells = [f"{med(c[s]):.3f}" for s in stages] + [f"{med(c['wall']):.3f}"]
        print(f"| {label} | {c['threads']} | {c['points']} | {c['layers']} | {c['cpts']} | "
              + " | ".join(cells) + " |")
    print()
    return rows

def fit(xs, ys):
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    sxx = sum((a - mx) ** 2 for a in lx)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sxx

print(f"Medians over {n} runs, seconds (the stage times `mlsslice slice` reports; wall = the "
      f"whole process, date +%s.%N). Load average at the end: {load} (the machine is "
      f"shared; read ratios, not single figures).\n")
print("### Threads\n")
rows = table("threads", "case")
if len(rows) == 2:
    one, two = rows[0][1], rows[1][1]
    for s in ["surface", "samples", "contours", "total"]:
        print(f"- speed-up 1 → 2 threads, {s}: {med(one[s]) / med(two[s]):.2f}×")
    print(f"- speed-up 1 → 2 threads, wall: {med(one['wall']) / med(two['wall']):.2f}×\n")
print("### Points\n")
rows = table("points", "cloud")
if len(rows) >= 2:
    xs = [c["points"] for _, c in rows]
    for s in ["surface", "samples", "contours", "total"]:
        print(f"- {s} ∝ N^{fit(xs, [med(c[s]) for _, c in rows]):.2f}")
    print()
print("### 1/δ\n")
rows = table("delta", "cusp / height")
if len(rows) >= 2:
    xs = [1.0 / c["frac"] for _, c in rows]
    for s in ["contours", "total"]:
        print(f"- {s} ∝ (1/δ)^{fit(xs, [med(c[s]) for _, c in rows]):.2f}")
    print(f"- layers ∝ (1/δ)^{fit(xs, [c['layers'] for _, c in rows]):.2f}, contour points ∝ "
          f"(1/δ)^{fit(xs, [c['cpts'] for _, c in rows]):.2f}")
    print()
PY
