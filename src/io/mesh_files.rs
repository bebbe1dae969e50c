//! Mesh files, by extension: PLY (the vertex element read as for clouds,
//! positions, normals, colours, nothing dropped so face indices stay
//! valid; the `face` element's index lists fan-triangulated; written with
//! a `face` element of `uchar` counts and `uint` indices after the
//! vertices), OBJ (`obj.rs`) and STL (`stl.rs`).

use std::fs::File;
use std::io::{BufWriter, Read, Write};
use std::path::Path;

use super::error::{PlyError, PlyResult};
use super::faces::FaceLayout;
use super::{PlyFormat, header, no_vertex_element, obj, read_payload, stl, writer};
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::mesh::TriangleMesh;

/// Loads a mesh from a file, by its extension (any case): `.ply`, `.obj`
/// (by `tobj`: faces triangulated, all objects in one mesh, vertex normals
/// when the faces index them as they index positions) or `.stl` (ascii or
/// binary, by `stl_io`: equal corners merged into shared vertices). Only
/// PLY round trips keep the vertex order bit for bit.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `path` for another extension, or an
/// OBJ or STL file its reader refuses;
/// [`Error::Io`] when the file cannot be read; [`Error::Ply`] when it is
/// not a PLY mesh (as [`load_point_cloud`](super::load_point_cloud), and a
/// face of fewer than 3 corners or a corner that is not one of the
/// vertices, named by its face row); [`Error::InvalidMesh`] for a
/// non-finite vertex.
///
/// ```
/// let path = std::env::temp_dir().join("vitreous_doc_mesh.ply");
/// let ball = vitreous::TriangleMesh::sphere(1.0, 10)?;
/// vitreous::io::save_mesh(&ball, &path)?;
/// assert_eq!(vitreous::io::load_mesh(&path)?, ball);
/// assert!(vitreous::io::load_mesh("part.step").is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn load_mesh(path: impl AsRef<Path>) -> Result<TriangleMesh> {
    let path = path.as_ref();
    let format = MeshFile::of(path)?;
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let source = path.display().to_string();
    match format {
        MeshFile::Ply => parse_named(&bytes, &source),
        MeshFile::Obj => obj::parse_obj(&bytes, &source),
        MeshFile::Stl => stl::parse_stl(&bytes, &source),
    }
}

/// Reads a PLY mesh stream to its end from any reader.
///
/// # Errors
/// [`Error::Io`] (with the path `<reader>`) when reading fails; otherwise
/// as [`load_mesh`].
///
/// ```
/// let bytes: &[u8] = b"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n\
///     property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n\
///     end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
/// let square = vitreous::io::read_mesh(bytes)?;
/// assert_eq!(square.triangles(), &[[0, 1, 2], [0, 2, 3]]);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn read_mesh(mut reader: impl Read) -> Result<TriangleMesh> {
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes).map_err(|source| Error::Io {
        path: "<reader>".into(),
        source,
    })?;
    parse_named(&bytes, "<reader>")
}

/// Parses a PLY mesh held in memory.
///
/// # Errors
/// As [`load_mesh`], with the source named `<bytes>`.
///
/// ```
/// let bytes: &[u8] = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n\
///     property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n\
///     end_header\n0 0 0\n1 0 0\n1 1 0\n3 0 1 7\n";
/// let err = vitreous::io::parse_mesh(bytes).unwrap_err().to_string();
/// assert!(err.contains("face' row 0"), "{err}");
/// ```
pub fn parse_mesh(bytes: &[u8]) -> Result<TriangleMesh> {
    parse_named(bytes, "<bytes>")
}

/// Saves `mesh` by the path's extension: binary little-endian PLY with its
/// vertex normals and colours, OBJ with its vertex normals, or binary STL
/// with each triangle's normal.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `path` for another extension;
/// [`Error::Io`] when the file cannot be written.
///
/// ```
/// let path = std::env::temp_dir().join("vitreous_doc_save_mesh.ply");
/// vitreous::io::save_mesh(&vitreous::TriangleMesh::cuboid(1.0, 2.0, 3.0)?, &path)?;
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn save_mesh(mesh: &TriangleMesh, path: impl AsRef<Path>) -> Result<()> {
    let path = path.as_ref();
    let format = MeshFile::of(path)?;
    let io_error = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut out = BufWriter::new(File::create(path).map_err(io_error)?);
    match format {
        MeshFile::Ply => write_to(mesh, PlyFormat::default(), &mut out),
        MeshFile::Obj => obj::write_obj(mesh, &mut out),
        MeshFile::Stl => stl::write_stl(mesh, &mut out),
    }
    .map_err(io_error)
}

/// Saves `mesh` as PLY in `format`, whatever the path's extension.
///
/// # Errors
/// [`Error::Io`] when the file cannot be written.
///
/// ```
/// use vitreous::io::{PlyFormat, save_mesh_with_options};
/// let path = std::env::temp_dir().join("vitreous_doc_save_mesh_ascii.ply");
/// save_mesh_with_options(&vitreous::TriangleMesh::cuboid(1.0, 1.0, 1.0)?, &path, PlyFormat::Ascii)?;
/// assert!(std::fs::read_to_string(&path).unwrap().ends_with("3 1 3 7\n3 1 7 5\n"));
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn save_mesh_with_options(mesh: &TriangleMesh, path: impl AsRef<Path>, format: PlyFormat) -> Result<()> {
    let path = path.as_ref();
    let io_error = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = File::create(path).map_err(io_error)?;
    write_to(mesh, format, &mut BufWriter::new(file)).map_err(io_error)
}

/// Writes `mesh` as PLY in `format` to any writer.
///
/// # Errors
/// [`Error::Io`] (with the path `<writer>`) when writing fails.
///
/// ```
/// let mut bytes = Vec::new();
/// let slab = vitreous::TriangleMesh::cuboid(1.0, 1.0, 0.1)?;
/// vitreous::io::write_mesh(&slab, &mut bytes, vitreous::io::PlyFormat::BinaryBigEndian)?;
/// assert_eq!(vitreous::io::parse_mesh(&bytes)?, slab);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn write_mesh(mesh: &TriangleMesh, mut out: impl Write, format: PlyFormat) -> Result<()> {
    write_to(mesh, format, &mut out).map_err(|source| Error::Io {
        path: "<writer>".into(),
        source,
    })
}

/// Writes the mesh's vertices as a cloud's points, then its faces.
fn write_to(mesh: &TriangleMesh, format: PlyFormat, out: &mut impl Write) -> std::io::Result<()> {
    let vertices = PointCloud::from_parts(
        mesh.vertices().to_vec(),
        mesh.vertex_normals().map(<[_]>::to_vec),
        mesh.vertex_colors().map(<[_]>::to_vec),
    )
    .expect("a mesh's attributes have one entry a vertex");
    writer::write_ply_with_faces(&vertices, Some(mesh.triangles()), format, out)
}

/// The mesh file formats, known by extension.
enum MeshFile {
    Ply,
    Obj,
    Stl,
}

impl MeshFile {
    /// The format of `path`'s extension (any case).
    fn of(path: &Path) -> Result<Self> {
        let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        match extension.to_ascii_lowercase().as_str() {
            "ply" => Ok(MeshFile::Ply),
            "obj" => Ok(MeshFile::Obj),
            "stl" => Ok(MeshFile::Stl),
            _ => Err(Error::parameter(
                "path",
                format!(
                    "{}: meshes are .ply, .obj or .stl files, not .{extension}",
                    path.display()
                ),
            )),
        }
    }
}

fn parse_named(bytes: &[u8], source_name: &str) -> Result<TriangleMesh> {
    let to_error = |error: Box<PlyError>| Error::ply(error.from_source(source_name));
    let (cloud, triangles) = parse_parts(bytes).map_err(to_error)?;
    let (positions, normals, colors) = cloud.into_parts();
    TriangleMesh::from_parts(positions, triangles, normals, colors)
}

/// The vertex cloud and the triangles of a PLY mesh.
fn parse_parts(bytes: &[u8]) -> PlyResult<(PointCloud, Vec<[u32; 3]>)> {
    let header = header::parse_header(bytes).map_err(|error| error.prefixed("header "))?;
    let vertex = header
        .elements
        .iter()
        .position(|element| element.name == "vertex")
        .ok_or_else(no_vertex_element)?;
    let faces = FaceLayout::find(&header)?;
    let cloud = read_payload(bytes, &header, vertex)?;
    let triangles = match faces {
        Some(faces) => faces.triangles(bytes, &header, cloud.len())?,
        None => Vec::new(),
    };
    Ok((cloud, triangles))
}
