"""Writes the FPFH golden files of tests/fpfh_against_open3d.rs with Open3D.

    pip install open3d-cpu scipy
    python3 open3d_fpfh_golden.py <scan.ply> <radius> <max_nn> <stride> <out.csv>

Reads the scan with its own normals (Open3D's reader keeps every point, as
the test's loader is told to), computes Open3D's
`compute_fpfh_feature(KDTreeSearchParamHybrid(radius, max_nn))` and writes
every `stride`-th point's descriptor, rounded to 2 decimals, as
`index,doubt,bin0,...,bin32`. `doubt` is 1 when the point's descriptor
could differ for a reason outside the definition: it or one of its
neighbours has a tie (within a relative 1e-6, beyond what f32 distances
resolve) between the last neighbour kept and the first one cut by max_nn,
or a neighbour within a relative 1e-6 of the radius; Open3D breaks such
ties in its tree's order, vitreous by index. The test leaves those points
out and requires them to be few. Run once; the files are committed."""
import sys

import numpy as np
import open3d as o3d
from scipy.spatial import cKDTree

scan, radius, max_nn, stride, out = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
cloud = o3d.io.read_point_cloud(scan, remove_nan_points=False, remove_infinite_points=False)
assert cloud.has_normals(), "the golden files use the scan's own normals"
features = o3d.pipelines.registration.compute_fpfh_feature(
    cloud, o3d.geometry.KDTreeSearchParamHybrid(radius=radius, max_nn=max_nn)
)
features = np.asarray(features.data).T
points = np.asarray(cloud.points)
tree = cKDTree(points)
# The max_nn + 1 nearest, the point itself first: enough to see the cut.
distances, indices = tree.query(points, k=max_nn + 1)
kept = max_nn - 1
others = distances[:, 1:]
ties = np.abs(others[:, kept] - others[:, kept - 1]) <= 1e-6 * others[:, kept - 1]
ties &= others[:, kept] <= radius * (1 + 1e-6)
edge = np.any(np.abs(others - radius) <= 1e-6 * radius, axis=1)
own_doubt = ties | edge
doubt = own_doubt.copy()
inside = others <= radius
for column in range(kept):
    neighbours = indices[:, column + 1]
    doubt |= inside[:, column] & own_doubt[neighbours]
with open(out, "w") as file:
    file.write(f"# open3d {o3d.__version__} compute_fpfh_feature radius={radius} max_nn={max_nn} of {scan.split('/')[-1]}, every {stride}th point\n")
    for index in range(0, len(points), stride):
        values = ",".join(f"{value:.2f}".rstrip("0").rstrip(".") for value in features[index])
        file.write(f"{index},{int(doubt[index])},{values}\n")
print(f"{len(points)} points, {doubt.sum()} in doubt, {len(range(0, len(points), stride))} rows")
