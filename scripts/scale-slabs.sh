#!/usr/bin/env bash
# Slab-wise slicing measured: peak RSS and wall time of a whole-cloud run against
# `--slabs N`, and of one `--slab K/N` job, on a synthetic cloud written to disk first.
#
#   scripts/scale-slabs.sh [POINTS] [N…]        # default: 10000000 points, N = 4 16
#   MLSSLICE_BIN=… SHAPE=sphere KEEP=dir scripts/scale-slabs.sh 30000000 16
#
# The cloud is `mlsslice synth SHAPE -n POINTS` (exact normals, binary PLY); the runs write
# CLI contours. One line per run: what, exit, wall, CPU, peak RSS. Needs GNU time.
set -euo pipefail
cd "$(dirname "$0")/.."
points=${1:-10000000}
shift $(( $# > 0 ? 1 : 0 ))
slabs=("$@")
[[ ${#slabs[@]} -gt 0 ]] || slabs=(4 16)
shape=${SHAPE:-sphere}
if [[ ! -x /usr/bin/time ]]; then
    echo "scale-slabs.sh: /usr/bin/time (GNU time) is missing: apt-get install time" >&2
    exit 1
fi
bin=${MLSSLICE_BIN:-}
if [[ -z $bin ]]; then
    cargo build --release -q -p mls-slicer --bin mlsslice >&2
    bin=${CARGO_TARGET_DIR:-target}/release/mlsslice
fi
dir=${KEEP:-$(mktemp -d)}
mkdir -p "$dir"
[[ -n ${KEEP:-} ]] || trap 'rm -rf "$dir"' EXIT
cloud="$dir/$shape-$points.ply"
[[ -f $cloud ]] || "$bin" synth "$shape" -n "$points" -o "$cloud" >&2

measure() { # measure NAME ARGS…
    local name=$1 status=0
    shift
    /usr/bin/time -v -o "$dir/time.log" "$bin" "$@" 2>"$dir/err.log" || status=$?
    local wall rss cpu
    wall=$(sed -n 's/^\s*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$dir/time.log")
    rss=$(sed -n 's/^\s*Maximum resident set size (kbytes): //p' "$dir/time.log")
    cpu=$(sed -n 's/^\s*Percent of CPU this job got: //p' "$dir/time.log")
    user=$(sed -n 's/^\s*User time (seconds): //p' "$dir/time.log")
    sys=$(sed -n 's/^\s*System time (seconds): //p' "$dir/time.log")
    echo "scale-slabs: $name: exit $status, wall $wall, CPU $cpu (user $user s, sys $sys s), peak RSS $((rss / 1024)) MiB"
    [[ $status -eq 0 ]] || cat "$dir/err.log" >&2
}

measure "whole cloud ($points points)" slice "$cloud" -o "$dir/whole.cli" --quiet
for n in "${slabs[@]}"; do
    measure "--slabs $n" slice "$cloud" --slabs "$n" -o "$dir/s$n.cli" --quiet
    k=$(( (n + 1) / 2 ))
    measure "--slab $k/$n alone" slice "$cloud" --slab "$k/$n" -o "$dir/p$k-$n.slab" --quiet
done
