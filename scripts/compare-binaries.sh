#!/usr/bin/env bash
# Two mlsslice binaries timed in the same window, runs interleaved, so a busy machine slows
# both alike: the ratio is what to read.
#
#   OLD=/path/to/main/mlsslice NEW=target/release/mlsslice scripts/compare-binaries.sh N INPUT [flags…]
#
# N runs of each binary at --threads 1 and 2 (order OLD, NEW within each pair). Prints a
# Markdown table of the medians of the stage times `mlsslice slice` reports and of the wall
# time (date +%s.%N around the process), then the ratios OLD/NEW and the 1 → 2 thread
# speed-ups. Needs bash and python3. The load average is printed before and after.
set -euo pipefail
N=${1:?runs}
IN=${2:?input}
shift 2
OLD=${OLD:?set OLD to the binary to compare against}
NEW=${NEW:-target/release/mlsslice}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
for ((i = 0; i < N; i++)); do
    for t in 1 2; do
        for b in OLD NEW; do
            bin=${!b}
            t0=$(date +%s.%N)
            "$bin" slice "$IN" -o "$out/o.json" --threads "$t" "$@" 2>"$out/s.txt"
            t1=$(date +%s.%N)
            echo "$b $t $(python3 -c "print($t1 - $t0)") $(grep seconds "$out/s.txt")" >>"$out/rec"
        done
    done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
python3 - "$out/rec" <<'PY'
import re, statistics as st, sys
rows = {}
for line in open(sys.argv[1]):
    b, t, wall, rest = line.split(" ", 3)
    d = {k: float(v) for k, v in re.findall(r"(\w+) ([0-9.]+)", rest.split("seconds", 1)[1])}
    d["wall"] = float(wall)
    rows.setdefault((b, t), []).append(d)
keys = ["surface", "samples", "plan", "contours", "measure", "total", "wall"]
print("| binary | threads | " + " | ".join(keys) + " |")
print("|" + "---|" * (len(keys) + 2))
med = {}
for (b, t), v in sorted(rows.items()):
    med[(b, t)] = {k: st.median(x.get(k, 0.0) for x in v) for k in keys}
    print(f"| {b} | {t} | " + " | ".join(f"{med[(b, t)][k]:.3f}" for k in keys) + " |")
for t in "12":
    o, n = med[("OLD", t)], med[("NEW", t)]
    print(f"threads {t}: OLD/NEW total {o['total'] / n['total']:.2f}x, wall {o['wall'] / n['wall']:.2f}x")
for b in ("OLD", "NEW"):
    one, two = med[(b, "1")], med[(b, "2")]
    print(f"{b}: 1 -> 2 threads total {one['total'] / two['total']:.2f}x, wall {one['wall'] / two['wall']:.2f}x")
PY
