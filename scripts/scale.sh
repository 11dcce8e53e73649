#!/usr/bin/env bash
# Slices a large synthetic cloud under /usr/bin/time -v and prints wall time and peak memory.
#
#   scripts/scale.sh [SHAPE] [POINTS] [extra mlsslice flags…]
#   scripts/scale.sh sphere 10000000          # the default: 10 million points
#
# Builds the release binary first. The output goes to a temporary folder that is removed
# afterwards. Needs GNU time (`apt-get install time` where /usr/bin/time is missing).
set -euo pipefail
cd "$(dirname "$0")/.."
shape=${1:-sphere}
points=${2:-10000000}
shift $(( $# > 2 ? 2 : $# ))
if [[ ! -x /usr/bin/time ]]; then
    echo "scale.sh: /usr/bin/time (GNU time) is missing; install it with: apt-get install time" >&2
    exit 1
fi
cargo build --release -p mls-slicer --bin mlsslice >&2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
log="$out/time.log"
status=0
/usr/bin/time -v -o "$log" target/release/mlsslice slice "synth:$shape:$points" \
    -o "$out/out.cli" "$@" || status=$?
wall=$(sed -n 's/^\s*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$log")
rss_kb=$(sed -n 's/^\s*Maximum resident set size (kbytes): //p' "$log")
cpu=$(sed -n 's/^\s*Percent of CPU this job got: //p' "$log")
echo "scale: synth:$shape:$points exit $status, wall $wall, CPU $cpu, peak RSS $((rss_kb / 1024)) MiB ($(awk "BEGIN{printf \"%.2f\", $rss_kb/1048576}") GiB)"
exit "$status"
