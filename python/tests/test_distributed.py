"""Issue 27: slabs as tasks on an engine give the bytes of the one-machine `--slabs N` run."""

import subprocess

import pytest

import mlsslice
import mlsslice.distributed as md

FLAGS = ["--process", "fdm", "--units", "40"]
SETTINGS = {"process": "fdm", "units_mm": 40}


@pytest.fixture(scope="module")
def glass(binary, tmp_path_factory):
    """A generated wine glass on disk, and the binary's `--slabs 3` G-code of it."""
    d = tmp_path_factory.mktemp("glass")
    path = d / "glass.ply"
    subprocess.run([str(binary), "synth", "wine-glass", "-n", "20000", "-o", str(path)],
                   check=True, capture_output=True)
    out = d / "one.gcode"
    subprocess.run([str(binary), "slice", str(path), "--slabs", "3", "-o", str(out), "--quiet",
                    *FLAGS], check=True)
    return path, out.read_bytes()


def test_local_is_the_binarys_slabs(glass, tmp_path):
    path, expected = glass
    result = md.slice(path, slabs=3, out=tmp_path / "local.gcode", engine="local", **SETTINGS)
    assert (tmp_path / "local.gcode").read_bytes() == expected
    assert result.stats["layers"] == len(result.layers)


def test_dask_with_two_workers_is_the_binarys_slabs(glass, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    path, expected = glass
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        md.slice(path, slabs=3, out=tmp_path / "dask.gcode", engine="dask", client=client,
                 workdir=tmp_path, **SETTINGS)
    assert (tmp_path / "dask.gcode").read_bytes() == expected
    assert sorted(p.name for p in tmp_path.glob("*.slab")) == [
        "part-1.slab", "part-2.slab", "part-3.slab"]


def test_ray_with_two_workers_is_the_binarys_slabs(glass, tmp_path):
    ray = pytest.importorskip("ray")
    path, expected = glass
    ray.init(num_cpus=2, include_dashboard=False)
    try:
        md.slice(path, slabs=3, out=tmp_path / "ray.gcode", engine="ray", **SETTINGS)
    finally:
        ray.shutdown()
    assert (tmp_path / "ray.gcode").read_bytes() == expected


def test_merge_refuses_a_missing_slab_and_other_settings(glass, tmp_path):
    path, _ = glass
    parts = [md.slice_slab(path, k, 3, tmp_path / f"p{k}.slab", SETTINGS) for k in (1, 3)]
    with pytest.raises(mlsslice.Error, match="2/3 missing"):
        md.merge(parts, **SETTINGS)
    parts.append(md.slice_slab(path, 2, 3, tmp_path / "p2.slab", SETTINGS))
    with pytest.raises(mlsslice.Error, match="other settings"):
        md.merge(parts, process="fdm", units_mm=40, cusp=0.05)
    with pytest.raises(ValueError, match="engine"):
        md.slice(path, slabs=3, engine="spark")
