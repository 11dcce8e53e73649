#!/usr/bin/env bash
# Writes every output format for the bunny, the can and the wine glass with a given
# mlsslice binary into DIR, so two builds can be compared byte for byte:
#   scripts/same-outputs.sh OLD_BINARY /tmp/before
#   scripts/same-outputs.sh target/release/mlsslice /tmp/after
#   scripts/same-outputs.sh --compare /tmp/before /tmp/after
# (With a binary that has --process, the G-code runs ask for --process contours; every
# other format runs with the defaults.)
# JSON files are compared with their "seconds" object (wall-clock stage times) emptied;
# every other byte must match.
set -euo pipefail
if [ "${1:-}" = "--compare" ]; then
  before=$2 after=$3 status=0
  for f in "$before"/*; do
    name=$(basename "$f")
    case "$name" in
      *.json)
        if ! python3 - "$f" "$after/$name" <<'PY'
import re, sys
def strip(path):
    # Byte for byte but for the wall-clock times of the stages.
    return re.sub(rb'"seconds":\{[^}]*\}', b'"seconds":{}', open(path, "rb").read())
sys.exit(0 if strip(sys.argv[1]) == strip(sys.argv[2]) else 1)
PY
        then echo "DIFFERENT $name"; status=1; else echo "same      $name"; fi ;;
      *) if cmp -s "$f" "$after/$name"; then echo "same      $name"; else echo "DIFFERENT $name"; status=1; fi ;;
    esac
  done
  exit $status
fi
bin=$1 out=$2
mkdir -p "$out"
# A binary with a process stage makes G-code into FDM toolpaths by default; the contours
# process is the old behaviour, so the G-code runs ask for it (older binaries have no
# --process). The other formats default to contours and run as they are.
process=()
if "$bin" slice --help | grep -q -- '--process'; then process=(--process contours); fi
bunny="$(dirname "$0")/../../shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply"
run() { # name input extra-args...
  local name=$1 input=$2; shift 2
  for ext in json cli clib svg gcode; do
    if [ "$ext" = gcode ]; then
      "$bin" slice "$input" -o "$out/$name.$ext" --quiet "${process[@]}" "$@"
    else
      "$bin" slice "$input" -o "$out/$name.$ext" --quiet "$@"
    fi
  done
}
if [ -f "$bunny" ]; then
  run bunny "$bunny" --axis 0,1,0
  run bunny-m "$bunny" --axis 0,1,0 --units 1000 --containment excess
else
  echo "note: $bunny not found; the bunny is skipped" >&2
fi
run can synth:can:5000
run can-deficient synth:can:5000 --containment deficient --curvature closed
run wine-glass synth:wine-glass:30000
run wine-glass-uniform synth:wine-glass:30000 --uniform 0.05
