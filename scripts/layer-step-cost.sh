#!/bin/bash
# The cost of --layer-step in layers on the bunny, a wine glass and a can (docs/process.md):
# part | step | layers | largest step, steps > 0.05 | steps over the bound | seconds | measured cusp.
HERE=$(cd "$(dirname "$0")" && pwd)
B=${BUNNY:-$HERE/../../shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply}
M=${MLSSLICE:-$HERE/../target/release/mlsslice}
cd "${TMPDIR:-/tmp}"
for part in "$B --units 1000 --axis 0,1,0|bunny" "synth:wine-glass:150000 --units 40|wine glass (150000 points, 40 mm per unit)" "synth:can:30000 --units 20|can (30000 points, 20 mm per unit)"; do
  args=${part%%|*}; name=${part##*|}
  for st in 0 0.05 0.01; do
    s=$(date +%s.%N)
    out=$($M slice $args -o /tmp/sc.gcode --layer-step $st 2>&1)
    e=$(date +%s.%N)
    layers=$(echo "$out" | grep -o "→ [0-9]* layers" | grep -o "[0-9]*")
    maxstep=$(grep "^;HEIGHT:" /tmp/sc.gcode | cut -c9- | python3 -c "
import sys; t=[float(x) for x in sys.stdin]; d=[abs(a-b) for a,b in zip(t[1:],t[2:])]; print(f'{max(d):.3f}', sum(x>0.0505 for x in d) if True else '')")
    over=$(echo "$out" | grep -o "[0-9]* step(s) over" | grep -o "^[0-9]*")
    cusp=$(echo "$out" | grep "cusp  " | sed 's/.*cusp *//' | cut -c1-60)
    echo "$name | $st | $layers | $maxstep | ${over:--} | $(echo "$e - $s" | bc) | $cusp"
  done
done
