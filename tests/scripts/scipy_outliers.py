"""Statistical outlier removal as scipy's users write it: for each point the
mean distance to its k nearest other points (cKDTree, f64), kept when at most
mean + ratio * sample standard deviation of those means.

    python3 scipy_outliers.py <points.f32> <k> <ratio> <means.f64>

Reads little-endian f32 triples, writes each point's mean distance as
little-endian f64 and prints the limit. Used by tests/outliers_against_scipy.rs
as an independent reference."""
import sys

import numpy as np
from scipy.spatial import cKDTree

points = np.fromfile(sys.argv[1], dtype="<f4").reshape(-1, 3).astype(np.float64)
k = int(sys.argv[2])
ratio = float(sys.argv[3])
distances, _ = cKDTree(points).query(points, k=k + 1)
means = distances[:, 1:].mean(axis=1)
limit = means.mean() + ratio * means.std(ddof=1)
means.astype("<f8").tofile(sys.argv[4])
print(repr(float(limit)))
