#!/usr/bin/env bash
# Regenerates docs/accuracy.md, the mesh route's rows included (section (e)).
#
#   scripts/accuracy.sh            (PYTHON=/path/to/python with open3d and numpy, default python3)
#
# 1. builds `mlsslice` and the `accuracy` experiment (release);
# 2. slices the bunny (bun_zipper.ply) and the merged range scans (range_scans/bun.conf) with
#    the defaults, `--axis 0,1,0`, for their layer heights;
# 3. runs the mesh route at those heights (scripts/poisson-route.py: Open3D normals k = 16,
#    orientation, screened Poisson depth 8, the mesh cut at our heights);
# 4. runs `accuracy`, which measures our contour points and the route's against the bunny's
#    mesh, and writes docs/accuracy.md.
# Needs the shared bunny data (/work/shared/data/real/stanford_bunny) and Open3D
# (`python3 -m venv /tmp/venv-o3d && /tmp/venv-o3d/bin/pip install open3d numpy`).
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-python3}
TARGET=${CARGO_TARGET_DIR:-target}
DATA=/work/shared/data/real/stanford_bunny
OUT="$TARGET/poisson-route"
mkdir -p "$OUT"

"$PYTHON" -c 'import open3d, numpy' || {
    echo "scripts/accuracy.sh: $PYTHON lacks open3d/numpy; set PYTHON to a venv that has them" >&2
    exit 1
}
cargo build --release -p mls-slicer --bin mlsslice -p mlsslice-experiments --bin accuracy
"$TARGET/release/mlsslice" slice "$DATA/reconstruction/bun_zipper.ply" \
    -o "$OUT/bunny-defaults.json" --axis 0,1,0 --quiet
"$TARGET/release/mlsslice" slice "$DATA/range_scans/bun.conf" \
    -o "$OUT/scans-defaults.json" --axis 0,1,0 --quiet
"$PYTHON" scripts/poisson-route.py "$DATA/reconstruction/bun_zipper.ply" \
    "$OUT/bunny-defaults.json" "$OUT/poisson-bunny.json"
"$PYTHON" scripts/poisson-route.py "$DATA/range_scans/bun.conf" \
    "$OUT/scans-defaults.json" "$OUT/poisson-scans.json"
MLSSLICE_POISSON_DIR="$OUT" "$TARGET/release/accuracy" > docs/accuracy.md.new
mv docs/accuracy.md.new docs/accuracy.md
echo "docs/accuracy.md written"
