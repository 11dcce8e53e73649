"""The bytes written from Python are the binary's, for the same settings."""

import re
import subprocess

import numpy as np
import pytest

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


# Many options at once on a generated shape (no data needed): each keyword must map to the
# binary's flag exactly, or the bytes differ.
CASES = {
    "fdm.gcode": (
        ["--process", "fdm", "--units", "20", "--cusp", "0.01", "--nozzle", "0.5",
         "--line-width", "0.55", "--perimeters", "3", "--infill", "0.25", "--infill-angle", "30",
         "--top-thickness", "0.6", "--bottom-thickness", "0.4", "--first-layer-height", "0.25",
         "--filament", "2.85", "--temperature", "220", "--bed-temperature", "70",
         "--print-speed", "50", "--first-layer-speed", "15", "--travel-speed", "120",
         "--retract", "1.0", "--retract-speed", "40", "--bed-size", "200,180",
         "--resolution", "0.02", "--seam", "nearest", "--skirt-loops", "2",
         "--skirt-distance", "4", "--brim-width", "2", "--acceleration", "1500",
         "--infill-overlap", "0.2", "--containment", "excess", "--restack", "off",
         "--surface", "apss", "--h-factor", "3", "--curvature", "closed", "--cutoff", "2.5",
         "--data-edge", "off", "--outliers", "--outlier-neighbors", "12"],
        dict(process="fdm", units_mm=20, cusp=0.01, nozzle=0.5, line_width=0.55,
             perimeters=3, infill=0.25, infill_angle=30, top_thickness=0.6,
             bottom_thickness=0.4, first_layer_height=0.25, filament=2.85, temperature=220,
             bed_temperature=70, print_speed=50, first_layer_speed=15, travel_speed=120,
             retract=1.0, retract_speed=40, bed_size=(200, 180), resolution=0.02,
             seam="nearest", skirt_loops=2, skirt_distance=4, brim_width=2,
             acceleration=1500, infill_overlap=0.2, containment="excess", restack=False,
             surface="apss", h_factor=3, curvature="closed", cutoff=2.5, data_edge=False,
             outliers=True, outlier_neighbors=12),
    ),
    "slm.cli": (
        ["--process", "slm", "--units", "10", "--axis", "1,0,1", "--layer-min", "0.003",
         "--layer-max", "0.006", "--beam-offset", "0.04", "--hatch-spacing", "0.12",
         "--hatch-angle", "10", "--hatch-rotation", "45", "--hatch-stripes", "5",
         "--z-step", "0.01", "--surface", "ak", "--normal-smoothing", "1",
         "--normal-neighbors", "20", "--recompute-normals", "--hole-weight", "0.05",
         "--close-gaps", "0.01", "--threads", "2"],
        dict(process="slm", units_mm=10, axis=(1, 0, 1), layer_min=0.003, layer_max=0.006,
             beam_offset=0.04, hatch_spacing=0.12, hatch_angle=10, hatch_rotation=45,
             hatch_stripes=5, z_step=0.01, surface="ak", normal_smoothing=1,
             normal_neighbors=20, recompute_normals=True, hole_weight=0.05, close_gaps=0.01,
             threads=2),
    ),
    "contours.svg": (
        ["--uniform", "0.1", "--method", "projection", "--band", "0.05", "--h", "0.08",
         "--r-max", "2", "--chord", "0.002", "--max-memory", "4G", "--max-points", "100000"],
        dict(uniform=0.1, method="projection", band=0.05, h=0.08, r_max=2, chord=0.002,
             max_memory="4G", max_points=100000),
    ),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_many_options_are_the_binarys_flags(binary, tmp_path, name):
    flags, kwargs = CASES[name]
    spec = "synth:sphere:4000"
    expected = run_binary(binary, spec, tmp_path / name, *flags)
    result = mlsslice.slice(mlsslice.read(spec), **kwargs)
    assert result.to_bytes(name.split(".")[1]) == expected
