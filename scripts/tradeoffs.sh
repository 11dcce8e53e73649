#!/usr/bin/env bash
# What the speed targets of issue 13 would cost in output: the bunny, the merged range
# scans (bun.conf) and the 150 000-point wine glass sliced with the defaults and with the options that trade output for time,
# N runs of each (interleaved, so a busy machine slows all alike), 2 threads.
#
#   scripts/tradeoffs.sh [N] [BINARY]      (N = 5, BINARY = target/release/mlsslice)
#
# Prints a Markdown table: median whole-run seconds (the `total` the binary reports), the
# ratio to the defaults, layers, contours, contour points, the largest measured cusp
# over the bound δ, and the layers left over the bound. Needs bash and python3; skips the
# bunny and the scans with a message when ../shared/data is absent.
set -euo pipefail
N=${1:-5}
BIN=${2:-target/release/mlsslice}
here=$(cd "$(dirname "$0")" && pwd)
bunny="$here/../../shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply"
scans="$here/../../shared/data/real/stanford_bunny/range_scans/bun.conf"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
inputs=()
if [ -f "$bunny" ]; then
    inputs+=("bunny|$bunny --axis 0,1,0")
else
    echo "(bunny skipped: $bunny is absent)" >&2
fi
if [ -f "$scans" ]; then
    inputs+=("merged range scans|$scans --axis 0,1,0")
else
    echo "(scans skipped: $scans is absent)" >&2
fi
inputs+=("wine glass 150 000|synth:wine-glass:150000")
variants=(
    "defaults|"
    "--restack off|--restack off"
    "--curvature closed|--curvature closed"
    "--curvature closed --restack off|--curvature closed --restack off"
    "--cutoff 2.5|--cutoff 2.5"
)
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
for ((i = 0; i < N; i++)); do
    for input in "${inputs[@]}"; do
        name=${input%%|*}
        args=${input#*|}
        for v in "${variants[@]}"; do
            label=${v%%|*}
            flags=${v#*|}
            # shellcheck disable=SC2086 # the flags are words
            "$BIN" slice $args $flags --threads 2 --quiet -o "$out/o.json" 2>/dev/null
            python3 - "$out/o.json" "$name" "$label" >>"$out/rec" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
s = d["stats"]
print(json.dumps([sys.argv[2], sys.argv[3], s["seconds"]["total"], s["layers"],
                  f'{s["contours"]} ({s["open_contours"]})', s["contour_points"],
                  s["measured"]["cusp"] / d["params"]["cusp"],
                  s["cusp_violations"]]))
PY
        done
    done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
python3 - "$out/rec" <<'PY'
import json, statistics, sys
rows = {}
for line in open(sys.argv[1]):
    name, label, secs, *rest = json.loads(line)
    rows.setdefault((name, label), {"secs": [], "rest": rest})["secs"].append(secs)
print("| input | options | seconds (median) | × defaults | layers | contours (open) | points | measured cusp / δ | over δ |")
print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
base = {}
for (name, label), r in rows.items():
    med = statistics.median(r["secs"])
    if label == "defaults":
        base[name] = med
    layers, contours, points, cusp, over = r["rest"]
    ratio = med / base[name] if name in base else float("nan")
    print(f"| {name} | {label} | {med:.3f} | {ratio:.2f} | {layers} | {contours} | {points} | {cusp:.4f} | {over} |")
PY
