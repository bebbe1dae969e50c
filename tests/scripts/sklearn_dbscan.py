"""DBSCAN as scikit-learn's users run it, as an independent reference.

    python3 sklearn_dbscan.py <points.f32> <eps> <min_samples> <out.i32>

Reads little-endian f32 triples and writes, per point, four little-endian
i32: scikit-learn's label (-1 for noise), 1 when it is a core sample, 1
when its own neighbour count could differ between f32 and f64 distances (a
neighbour within a relative 1e-5 of eps), and 1 when that holds for it or
for a neighbour (so whether it is noise could differ), for the caller to
leave such points out of the comparisons they would upset.
Used by tests/dbscan_against_sklearn.rs."""
import sys

import numpy as np
from scipy.spatial import cKDTree
from sklearn.cluster import DBSCAN

points = np.fromfile(sys.argv[1], dtype="<f4").reshape(-1, 3).astype(np.float64)
eps = float(sys.argv[2])
min_samples = int(sys.argv[3])
model = DBSCAN(eps=eps, min_samples=min_samples).fit(points)
core = np.zeros(len(points), dtype=np.int32)
core[model.core_sample_indices_] = 1
tree = cKDTree(points)
outer = tree.query_ball_point(points, eps * (1 + 1e-5), return_length=True)
inner = tree.query_ball_point(points, eps * (1 - 1e-5), return_length=True)
doubt = (outer != inner)
near_doubt = np.zeros(len(points), dtype=bool)
for index in np.nonzero(doubt)[0]:
    near_doubt[tree.query_ball_point(points[index], eps * (1 + 1e-5))] = True
out = np.stack(
    [model.labels_.astype(np.int32), core, doubt.astype(np.int32), (doubt | near_doubt).astype(np.int32)],
    axis=1,
)
out.astype("<i4").tofile(sys.argv[4])
