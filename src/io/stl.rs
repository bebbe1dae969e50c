//! STL meshes, ascii or binary, by `stl_io`: a triangle soup whose equal
//! corners (bit for bit) are merged into shared vertices on reading;
//! written as binary STL with each triangle's own normal.

use std::io::Write;

use nalgebra::Point3;

use crate::error::{Error, Result};
use crate::mesh::TriangleMesh;

/// The mesh of an STL file's bytes, named `source` in errors: vertices in
/// order of first use, the file's face normals dropped (vertex normals are
/// [`TriangleMesh::compute_vertex_normals`]'s to make).
///
/// `stl_io` reserves nothing from a binary file's declared triangle count
/// and stops at the end of the bytes, so a hostile count costs nothing.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `path` for a file `stl_io` cannot
/// read (truncated, malformed); [`Error::InvalidMesh`] for a non-finite
/// vertex.
pub(crate) fn parse_stl(bytes: &[u8], source: &str) -> Result<TriangleMesh> {
    let stl = stl_io::read_stl(&mut std::io::Cursor::new(bytes))
        .map_err(|error| Error::parameter("path", format!("{source}: not a readable STL mesh: {error}")))?;
    let vertices = stl
        .vertices
        .iter()
        .map(|v| Point3::new(v[0], v[1], v[2]))
        .collect();
    let triangles = stl
        .faces
        .iter()
        .map(|face| face.vertices.map(|corner| corner as u32))
        .collect();
    TriangleMesh::new(vertices, triangles)
}

/// Writes `mesh` as binary STL, each triangle with its unit face normal.
pub(crate) fn write_stl(mesh: &TriangleMesh, out: &mut impl Write) -> std::io::Result<()> {
    let normals = mesh.face_normals();
    let triangles: Vec<stl_io::Triangle> = mesh
        .triangles()
        .iter()
        .zip(&normals)
        .map(|(triangle, normal)| stl_io::Triangle {
            normal: stl_io::Normal::new([normal.x, normal.y, normal.z]),
            vertices: triangle.map(|corner| {
                let v = mesh.vertices()[corner as usize];
                stl_io::Vertex::new([v.x, v.y, v.z])
            }),
        })
        .collect();
    stl_io::write_stl(out, triangles.iter())?;
    out.flush()
}
