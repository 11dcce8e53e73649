#!/usr/bin/env python3
"""The usual route, for comparison: Open3D normals + Poisson (depth 8) + mesh slicing.

Usage: python3 scripts/compare-open3d.py [CLOUD.ply] [SLICE.json] [RUNS]

Reads the cloud's points only (faces ignored), estimates normals (k = 16, like mlsslice's
default), orients them (consistent tangent plane, k = 16), reconstructs a Poisson mesh at
depth 8, and cuts it with the planes of SLICE.json (the slice heights `mlsslice slice`
chose, along its axis) through `open3d.t.geometry.TriangleMesh.slice_plane`. Prints the
median of RUNS runs (default 5) per stage. Needs `pip install open3d`.
"""

import json
import statistics
import sys
import time

import numpy as np
import open3d as o3d


def estimate_normals(pcd):
    """Open3D normals, k = 16 (like mlsslice's default)."""
    pcd.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(knn=16))


def orient_normals(pcd):
    """Consistent orientation over the tangent-plane graph, k = 16."""
    pcd.orient_normals_consistent_tangent_plane(16)


def poisson(pcd):
    """Screened Poisson reconstruction at depth 8."""
    mesh, _densities = o3d.geometry.TriangleMesh.create_from_point_cloud_poisson(pcd, depth=8)
    return mesh


def poisson_mesh(pcd):
    """The whole route up to the mesh: normals, orientation, Poisson (the cloud's normals
    are replaced)."""
    estimate_normals(pcd)
    orient_normals(pcd)
    return poisson(pcd)


def cut(mesh, axis, heights):
    """The mesh cut by the planes {x : x·axis = h} (an Open3D tensor LineSet)."""
    tmesh = o3d.t.geometry.TriangleMesh.from_legacy(mesh)
    return tmesh.slice_plane([0.0, 0.0, 0.0], list(axis), list(heights))


def main():
    cloud_path = sys.argv[1] if len(sys.argv) > 1 else (
        "/work/shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply")
    slice_path = sys.argv[2] if len(sys.argv) > 2 else None
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 5

    axis = np.array([0.0, 1.0, 0.0])
    heights = None
    if slice_path:
        r = json.load(open(slice_path))
        axis = np.array(r["axis"], dtype=float)
        heights = [layer["slice_height"] for layer in r["layers"]]

    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    times = {k: [] for k in ["read", "normals", "orient", "poisson", "slice", "total"]}
    for run in range(runs):
        t_start = time.perf_counter()
        t = time.perf_counter()
        pcd = o3d.io.read_point_cloud(cloud_path)
        times["read"].append(time.perf_counter() - t)
        t = time.perf_counter()
        estimate_normals(pcd)
        times["normals"].append(time.perf_counter() - t)
        t = time.perf_counter()
        orient_normals(pcd)
        times["orient"].append(time.perf_counter() - t)
        t = time.perf_counter()
        mesh = poisson(pcd)
        times["poisson"].append(time.perf_counter() - t)
        t = time.perf_counter()
        if heights is None:
            d = np.asarray(pcd.points) @ axis
            heights = list(np.linspace(d.min(), d.max(), 91)[1:-1])
        lines = cut(mesh, axis, heights)
        segments = lines.line.indices.shape[0]
        times["slice"].append(time.perf_counter() - t)
        times["total"].append(time.perf_counter() - t_start)
        if run == 0:
            print(f"open3d {o3d.__version__}: {len(pcd.points)} points, Poisson mesh "
                  f"{len(mesh.triangles)} triangles, {len(heights)} planes, {segments} segments")

    print(f"medians over {runs} runs, seconds:")
    for k, v in times.items():
        print(f"  {k:8} {statistics.median(v):.3f}   (min {min(v):.3f}, max {max(v):.3f})")


if __name__ == "__main__":
    main()
