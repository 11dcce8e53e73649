#!/usr/bin/env bash
# Builds and tests the Python package (python/): a venv in target/py-venv (or $PY_VENV),
# maturin, pytest and numpy from PyPI, `pip install ./python`, then `pytest python/tests`.
# The byte-for-byte tests run the release `mlsslice` binary of this tree ($MLSSLICE_BIN, else
# built here) on the Stanford bunny (../shared/data/real/..., or $MLSSLICE_BUNNY; skipped
# without it). Honours CARGO_TARGET_DIR; PYTHON picks the interpreter (default python3).
set -euo pipefail
cd "$(dirname "$0")/.."
started=$SECONDS
target=${CARGO_TARGET_DIR:-$PWD/target}
# python/ is a workspace of its own (its default target folder would be python/target): build
# it into the root's target folder, where the binary's build shares its dependencies.
export CARGO_TARGET_DIR=$target
venv=${PY_VENV:-$target/py-venv}
python=${PYTHON:-python3}

if [ ! -x "$venv/bin/python" ]; then
  "$python" -m venv "$venv"
fi
export PATH="$venv/bin:$PATH" # maturin, for the build backend
"$venv/bin/python" -m pip install -q --upgrade pip
"$venv/bin/python" -m pip install -q "maturin>=1.7,<2" pytest numpy
# Dask, for the distributed slabs' test (tests/test_distributed.py; Ray is tested when
# installed). MLSSLICE_PY_EXTRAS="" leaves it out.
extras=${MLSSLICE_PY_EXTRAS-"dask[distributed]"}
if [ -n "$extras" ]; then
  # shellcheck disable=SC2086 # a list of requirements
  "$venv/bin/python" -m pip install -q $extras
fi
# maturin is in the venv already: no isolated build environment to download again.
"$venv/bin/python" -m pip install -q --no-build-isolation --force-reinstall --no-deps ./python
echo "python-test: package built and installed in $((SECONDS - started)) s"

if [ -z "${MLSSLICE_BIN:-}" ]; then
  cargo build --release -q -p mls-slicer --bin mlsslice
  export MLSSLICE_BIN=$target/release/mlsslice
fi
"$venv/bin/python" -m pytest python/tests -q -p no:cacheprovider
echo "python-test: done in $((SECONDS - started)) s"
