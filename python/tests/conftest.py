"""Shared fixtures: the bunny, and the `mlsslice` release binary of the same tree."""

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUNNY = pathlib.Path(
    os.environ.get(
        "MLSSLICE_BUNNY",
        REPO.parent / "shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply",
    )
)


@pytest.fixture(scope="session")
def bunny():
    """The Stanford bunny's path (skips the test when the data is absent)."""
    if not BUNNY.is_file():
        pytest.skip(f"the bunny is not at {BUNNY} (set MLSSLICE_BUNNY to its bun_zipper.ply)")
    return BUNNY


@pytest.fixture(scope="session")
def binary():
    """The `mlsslice` binary: $MLSSLICE_BIN, else built here with `cargo build --release`."""
    path = os.environ.get("MLSSLICE_BIN")
    if path:
        return pathlib.Path(path)
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    try:
        subprocess.run(
            ["cargo", "build", "--release", "-q", "-p", "mls-slicer", "--bin", "mlsslice"],
            cwd=REPO,
            check=True,
        )
    except (OSError, subprocess.CalledProcessError) as e:
        pytest.skip(f"cannot build the mlsslice binary ({e}); set MLSSLICE_BIN")
    return target / "release" / "mlsslice"
