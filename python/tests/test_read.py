"""read(): every format the binary reads, round-tripped through small files."""

import numpy as np
import pytest

import mlsslice

POINTS = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1.5]], dtype=np.float64)
NORMALS = np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0], [0, 0, 1], [0.6, 0, 0.8]], dtype=np.float64)


def ply_ascii(path):
    lines = ["ply", "format ascii 1.0", f"element vertex {len(POINTS)}",
             "property float x", "property float y", "property float z",
             "property float nx", "property float ny", "property float nz", "end_header"]
    lines += [" ".join(map(str, [*p, *n])) for p, n in zip(POINTS, NORMALS)]
    path.write_text("\n".join(lines) + "\n")


def ply_binary(path):
    header = ("ply\nformat binary_little_endian 1.0\n"
              f"element vertex {len(POINTS)}\n"
              "property double x\nproperty double y\nproperty double z\nend_header\n")
    path.write_bytes(header.encode() + POINTS.astype("<f8").tobytes())


def xyz(path):
    path.write_text("".join(" ".join(map(str, [*p, *n])) + "\n" for p, n in zip(POINTS, NORMALS)))


def csv(path):
    path.write_text("x,y,z\n" + "".join(",".join(map(str, p)) + "\n" for p in POINTS))


def pcd(path):
    header = ("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
              f"WIDTH {len(POINTS)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(POINTS)}\n"
              "DATA ascii\n")
    path.write_text(header + "".join(" ".join(map(str, p)) + "\n" for p in POINTS))


def obj(path):
    path.write_text("# a few vertices\n" + "".join(
        f"v {p[0]} {p[1]} {p[2]}\nvn {n[0]} {n[1]} {n[2]}\n" for p, n in zip(POINTS, NORMALS)))


@pytest.mark.parametrize(
    "name, writer, has_normals",
    [("a.ply", ply_ascii, True), ("b.ply", ply_binary, False), ("c.xyz", xyz, True),
     ("d.csv", csv, False), ("e.pcd", pcd, False), ("f.obj", obj, None)],
)
def test_round_trip(tmp_path, name, writer, has_normals):
    path = tmp_path / name
    writer(path)
    cloud = mlsslice.read(path)
    assert len(cloud) == len(POINTS)
    assert cloud.points.dtype == np.float64 and cloud.points.shape == (len(POINTS), 3)
    np.testing.assert_allclose(cloud.points, POINTS)
    if has_normals is True:
        np.testing.assert_allclose(cloud.normals, NORMALS, atol=1e-6)
    elif has_normals is False:
        assert cloud.normals is None
    # str and pathlib paths both work.
    assert len(mlsslice.read(str(path))) == len(POINTS)


def test_synth_and_errors(tmp_path):
    cloud = mlsslice.read("synth:torus:1000")
    assert 900 < len(cloud) < 1100 and cloud.normals.shape == (len(cloud), 3)
    with pytest.raises(FileNotFoundError):
        mlsslice.read(tmp_path / "missing.ply")
    bad = tmp_path / "bad.xyz"
    bad.write_text("0 0 0\n1 x 0\n")
    with pytest.raises(mlsslice.Error) as e:
        mlsslice.read(bad)
    assert "2" in str(e.value)  # names the line
    # A Cloud goes straight into slice, with its normals.
    assert len(mlsslice.slice(mlsslice.read("synth:sphere:3000"), uniform=0.5).layers) == 4


def test_bunny_reads_as_the_binary_reads(bunny):
    cloud = mlsslice.read(bunny)
    assert cloud.points.shape == (35947, 3)
