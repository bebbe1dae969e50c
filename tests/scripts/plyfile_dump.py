"""Prints, as JSON, what plyfile reads from each PLY file named on the command
line: the vertex properties as lists of f32 bit patterns (floats) or integers.
Used by tests/plyfile_interop.rs as an independent reader of vitreous' output."""
import json
import sys

import numpy as np
from plyfile import PlyData

out = {}
for path in sys.argv[1:]:
    vertex = PlyData.read(path)["vertex"].data
    columns = {}
    for name in vertex.dtype.names:
        column = np.asarray(vertex[name])
        if column.dtype.kind == "f":
            columns[name] = column.astype("<f4").view("<u4").tolist()
        else:
            columns[name] = column.astype(np.int64).tolist()
    out[path] = columns
json.dump(out, sys.stdout)
