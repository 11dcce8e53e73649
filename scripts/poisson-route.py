#!/usr/bin/env python3
"""The mesh route's contour points at mlsslice's layer heights, for docs/accuracy.md (e).

Usage: python3 scripts/poisson-route.py CLOUD SLICE.json OUT.json

CLOUD is a point cloud Open3D reads (`.ply`, faces ignored) or a Stanford `.conf` scan list
(its scans merged as mlsslice merges them: p' = R(q)ᵀ·p + t, q = (qx, qy, qz, qw); see
crates/mls-core/src/cloud/io/conf.rs). The route is that of scripts/compare-open3d.py
(whose steps this script imports): Open3D normals (k = 16), consistent orientation
(tangent plane, k = 16), screened Poisson at depth 8, the mesh cut by the planes of
SLICE.json (the slice heights `mlsslice slice` chose, along its axis). OUT.json holds the
heights and every vertex of the cut (points on the Poisson mesh's edges, on the planes);
`cargo run --release -p mlsslice-experiments --bin accuracy` measures them against the
bunny's mesh beside mlsslice's contour points. Needs `pip install open3d numpy`.
"""

import importlib.util
import json
import os
import sys
import time

import numpy as np
import open3d as o3d


def compare_module():
    """scripts/compare-open3d.py, imported for its route (one definition of the steps)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "compare-open3d.py")
    spec = importlib.util.spec_from_file_location("compare_open3d", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def read_conf(path):
    """The scans of a `.conf` merged into one frame (mlsslice's convention)."""
    folder = os.path.dirname(os.path.abspath(path))
    merged = []
    with open(path) as f:
        for line in f:
            w = line.split()
            if not w or w[0] not in ("bmesh", "mesh"):
                continue
            name = w[1]
            t = np.array([float(v) for v in w[2:5]])
            qx, qy, qz, qw = (float(v) for v in w[5:9])
            q = np.array([qw, qx, qy, qz])
            q /= np.linalg.norm(q)
            rot = o3d.geometry.get_rotation_matrix_from_quaternion(q)
            scan = o3d.io.read_point_cloud(os.path.join(folder, name))
            p = np.asarray(scan.points)
            # Row vectors times R is Rᵀ acting on columns.
            merged.append(p @ rot + t)
    if not merged:
        sys.exit(f"{path}: no bmesh line")
    pcd = o3d.geometry.PointCloud()
    pcd.points = o3d.utility.Vector3dVector(np.vstack(merged))
    return pcd


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    cloud_path, slice_path, out_path = sys.argv[1:4]
    route = compare_module()
    with open(slice_path) as f:
        sliced = json.load(f)
    axis = np.array(sliced["axis"], dtype=float)
    heights = [layer["slice_height"] for layer in sliced["layers"]]
    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    start = time.perf_counter()
    if cloud_path.endswith(".conf"):
        pcd = read_conf(cloud_path)
    else:
        pcd = o3d.io.read_point_cloud(cloud_path)
    mesh = route.poisson_mesh(pcd)
    points = []
    for h in heights:
        lines = route.cut(mesh, axis, [h])
        points.extend(lines.point.positions.numpy().tolist())
    seconds = time.perf_counter() - start
    with open(out_path, "w") as f:
        json.dump({
            "cloud": cloud_path,
            "open3d": o3d.__version__,
            "axis": axis.tolist(),
            "heights": heights,
            "input_points": len(pcd.points),
            "triangles": len(mesh.triangles),
            "seconds": seconds,
            "points": points,
        }, f)
    print(f"{out_path}: {len(points)} Poisson contour points on {len(heights)} planes "
          f"({len(pcd.points)} input points, {len(mesh.triangles)} triangles, {seconds:.1f} s)")


if __name__ == "__main__":
    main()
