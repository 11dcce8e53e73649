"""The bytes written from Python are the binary's, for the same settings."""

import re
import subprocess

import numpy as np

import mlsslice


def strip_seconds(data: bytes) -> bytes:
    """The JSON with its wall-clock stage times removed (as scripts/same-outputs.sh does)."""
    return re.sub(rb'"seconds":\{[^}]*\}', b'"seconds":{}', data)


def run_binary(binary, bunny, out, *flags):
    subprocess.run(
        [str(binary), "slice", str(bunny), "-o", str(out), "--quiet", *flags],
        check=True,
    )
    return out.read_bytes()


def test_json_is_the_binarys(binary, bunny, tmp_path):
    expected = run_binary(binary, bunny, tmp_path / "cli.json", "--axis", "0,1,0")
    cloud = mlsslice.read(bunny)
    result = mlsslice.slice(cloud.points, cloud.normals, axis=(0, 1, 0))
    result.write(tmp_path / "py.json")
    assert strip_seconds((tmp_path / "py.json").read_bytes()) == strip_seconds(expected)
    assert strip_seconds(result.to_json().encode()) == strip_seconds(expected)
    assert result.stats["layers"] == len(result.layers)


def test_gcode_is_the_binarys(binary, bunny, tmp_path):
    # A 30 mm bunny (200 mm per unit of the scan's metres): ~100 layers, a few seconds.
    flags = ["--axis", "0,1,0", "--units", "200", "--process", "fdm", "--infill", "0.3",
             "--seam", "rear", "--perimeters", "3"]
    expected = run_binary(binary, bunny, tmp_path / "cli.gcode", *flags)
    cloud = mlsslice.read(bunny)
    result = mlsslice.slice(cloud, axis="0,1,0", units_mm=200, process="fdm", infill=0.3,
                            seam="rear", perimeters=3)
    result.write(tmp_path / "py.out", format="gcode")
    assert (tmp_path / "py.out").read_bytes() == expected
    assert result.to_bytes("gcode") == expected
    # The toolpaths are there, per layer and role.
    tp = result.toolpaths
    assert len(tp) == len(result.toolpath_heights) > 10
    assert "wall_outer" in tp[5]
    assert all(a.ndim == 2 and a.shape[1] == 2 and a.dtype == np.float64
               for paths in tp[5].values() for a in paths)
