#!/usr/bin/env bash
# The whole test suite: unit, integration and doc tests of every crate.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --workspace --all-targets
cargo test --workspace --doc
# The Python package (python/): built into a venv of its own and its pytest suite run
# (PYTHON_TESTS=0 skips it).
if [ "${PYTHON_TESTS:-1}" != "0" ]; then
  scripts/python-test.sh
fi
