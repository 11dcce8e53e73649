#!/usr/bin/env bash
# Regenerates docs/curvature.md: the prose of docs/curvature.head.md, then the estimator
# comparison (mlsslice-experiments binary curvature_table, ~1 min on 2 cores) and the slicer
# comparison (binary curvature_effect, ~10 s; needs the bunny, see that binary).
#
# Usage: scripts/curvature-doc.sh [BUNNY.ply]
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p mlsslice-experiments --bin curvature_table --bin curvature_effect
{
  cat docs/curvature.head.md
  echo
  echo "## Measured: curvature error per estimator"
  echo
  ./target/release/curvature_table
  echo
  echo "## Measured: the slicer with the closed formula and with the default"
  echo
  echo "Same bounds for both: cusp δ = 0.5% of the height along the axis, chord δs = δ/2,"
  echo "layer limits as the CLI's defaults. The fewest possible layers come from the exact"
  echo "geometry of the can (crates/experiments/src/optimum.rs, optimum_layers)."
  echo
  ./target/release/curvature_effect "$@"
} > docs/curvature.md.tmp
mv docs/curvature.md.tmp docs/curvature.md
echo "wrote docs/curvature.md"
