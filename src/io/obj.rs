//! Wavefront OBJ meshes: read by `tobj` (faces triangulated, every object
//! of the file in one mesh), written here as `v`, `vn` and `f` lines.

use std::io::Write;

use nalgebra::{Point3, Vector3};

use crate::error::{Error, Result};
use crate::mesh::TriangleMesh;

/// The mesh of an OBJ file's text, named `source` in errors. Vertices are
/// numbered as `tobj` numbers them (in order of first use by each object's
/// faces); per-vertex normals are kept when the faces index normals as
/// they index positions (as vitreous and most exporters write them), and
/// dropped otherwise; texture coordinates and materials are ignored.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `path` with `tobj`'s complaint for a
/// file it cannot read; [`Error::InvalidMesh`] for a non-finite vertex.
pub(crate) fn parse_obj(bytes: &[u8], source: &str) -> Result<TriangleMesh> {
    let options = tobj::LoadOptions {
        single_index: false,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let no_materials = |_: &std::path::Path| Err(tobj::LoadError::OpenFileFailed);
    let (models, _) = tobj::load_obj_buf(&mut std::io::Cursor::new(bytes), &options, no_materials)
        .map_err(|error| Error::parameter("path", format!("{source}: not a readable OBJ mesh: {error}")))?;
    let mut vertices = Vec::new();
    let mut normals = Vec::new();
    let mut triangles = Vec::new();
    let mut with_normals = true;
    for model in &models {
        let mesh = &model.mesh;
        let base = vertices.len() as u32;
        vertices.extend(
            mesh.positions
                .chunks_exact(3)
                .map(|p| Point3::new(p[0], p[1], p[2])),
        );
        let paired = mesh.normal_indices == mesh.indices && mesh.normals.len() == mesh.positions.len();
        with_normals &= paired;
        if paired {
            normals.extend(
                mesh.normals
                    .chunks_exact(3)
                    .map(|n| Vector3::new(n[0], n[1], n[2])),
            );
        }
        triangles.extend(
            mesh.indices
                .chunks_exact(3)
                .map(|corners| [corners[0] + base, corners[1] + base, corners[2] + base]),
        );
    }
    let normals = (with_normals && !normals.is_empty()).then_some(normals);
    TriangleMesh::from_parts(vertices, triangles, normals, None)
}

/// Writes `mesh` as OBJ: a `v` line a vertex (shortest round-tripping
/// decimals), a `vn` line a vertex normal if it has them, and an `f` line a
/// triangle (1-based, `a//a` with normals).
pub(crate) fn write_obj(mesh: &TriangleMesh, out: &mut impl Write) -> std::io::Result<()> {
    let mut text = ryu::Buffer::new();
    writeln!(out, "# written by vitreous")?;
    for vertex in mesh.vertices() {
        write_triple(out, "v", vertex.coords.as_slice(), &mut text)?;
    }
    for normal in mesh.vertex_normals().unwrap_or_default() {
        write_triple(out, "vn", normal.as_slice(), &mut text)?;
    }
    let with_normals = mesh.vertex_normals().is_some();
    for triangle in mesh.triangles() {
        let [a, b, c] = triangle.map(|corner| corner + 1);
        if with_normals {
            writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}")?;
        } else {
            writeln!(out, "f {a} {b} {c}")?;
        }
    }
    out.flush()
}

/// One `tag x y z` line.
fn write_triple(
    out: &mut impl Write,
    tag: &str,
    values: &[f32],
    text: &mut ryu::Buffer,
) -> std::io::Result<()> {
    write!(out, "{tag}")?;
    for &value in values {
        write!(out, " {}", text.format_finite(value))?;
    }
    writeln!(out)
}
