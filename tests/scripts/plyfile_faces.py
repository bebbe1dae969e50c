"""Prints, as JSON, the face index lists and vertex x values of a PLY mesh
as plyfile reads them: an independent reader for tests/mesh_io.rs."""
import json
import sys

import plyfile

data = plyfile.PlyData.read(sys.argv[1])
faces = [[int(corner) for corner in face] for face in data["face"].data["vertex_indices"]]
xs = [float(x) for x in data["vertex"].data["x"]]
print(json.dumps({"faces": faces, "x": xs}))
