//! PLY reading and writing, of point clouds and of triangle meshes
//! ([`load_mesh`], [`save_mesh`]: the vertex element as for clouds, the
//! `face` element's `vertex_indices` lists of any integer type,
//! fan-triangulated).
//!
//! The reader takes ascii, binary little-endian and binary big-endian files;
//! every scalar type under both spellings; `x y z` of any numeric type
//! (doubles read as f64 and rounded once to f32); `nx ny nz`; colours as
//! `red green blue` or `diffuse_red diffuse_green diffuse_blue`, as `uchar`
//! or as floats in [0, 1] (alpha is ignored); any other property or element,
//! before or after the vertices, skipped exactly; comments and `obj_info`
//! anywhere in the header; LF, CRLF and CR line endings.
//!
//! Hostile files get an [`Error::Ply`] holding a [`PlyError`]: its
//! [`PlyErrorKind`], the header line or the element, row, property and byte
//! offset, and a message naming them; never a panic: every count is checked against the bytes that
//! remain before anything is reserved for it. Binary files loaded from a path
//! are streamed: the vertex rows are read in blocks, so a load needs little
//! more memory than the cloud it returns.
//!
//! ```
//! use vitreous::io;
//!
//! let bytes = b"ply\nformat ascii 1.0\nelement vertex 2\n\
//!               property float x\nproperty float y\nproperty float z\nend_header\n\
//!               0 0 0\n1 2 3\n";
//! let cloud = io::parse_point_cloud(bytes, &io::LoadOptions::default())?;
//! assert_eq!(cloud.len(), 2);
//! # Ok::<(), vitreous::Error>(())
//! ```

mod ascii;
mod binary;
mod cleanup;
mod duplicates;
mod error;
mod faces;
mod header;
mod mesh_files;
mod obj;
mod scalar;
mod stl;
mod stream;
mod vertex;
mod writer;

use std::fs::File;
use std::io::{BufWriter, Read, Write};
use std::path::Path;

pub use error::{PlyError, PlyErrorKind};
pub use mesh_files::{load_mesh, parse_mesh, read_mesh, save_mesh, save_mesh_with_options, write_mesh};

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use error::PlyResult;

/// What [`load_point_cloud_with_options`] drops after reading. Every option
/// defaults to `true`, as in the SDK: [`LoadOptions::new`] (or `Default`)
/// gives the defaults and setters of the fields' names change them.
///
/// ```
/// let keep_everything = vitreous::io::LoadOptions::new()
///     .remove_nan_points(false)
///     .remove_infinite_points(false)
///     .remove_duplicated_points(false);
/// assert!(!keep_everything.remove_duplicated_points);
/// assert_ne!(keep_everything, vitreous::io::LoadOptions::default());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub struct LoadOptions {
    /// Drop points with a NaN coordinate.
    pub remove_nan_points: bool,
    /// Drop points with an infinite coordinate.
    pub remove_infinite_points: bool,
    /// Drop points whose position exactly equals an earlier one (`-0.0`
    /// equals `0.0`), keeping the first occurrence and the file order.
    pub remove_duplicated_points: bool,
}

impl LoadOptions {
    /// The SDK's defaults: drop NaN, infinite and duplicated points. A
    /// `const fn`, so that options can be constants.
    ///
    /// ```
    /// const RAW: vitreous::io::LoadOptions = vitreous::io::LoadOptions::new().remove_nan_points(false);
    /// assert!(RAW.remove_infinite_points && !RAW.remove_nan_points);
    /// ```
    #[must_use]
    pub const fn new() -> Self {
        LoadOptions {
            remove_nan_points: true,
            remove_infinite_points: true,
            remove_duplicated_points: true,
        }
    }

    /// Sets [`LoadOptions::remove_nan_points`].
    ///
    /// ```
    /// assert!(!vitreous::io::LoadOptions::new().remove_nan_points(false).remove_nan_points);
    /// ```
    #[must_use]
    pub const fn remove_nan_points(mut self, remove: bool) -> Self {
        self.remove_nan_points = remove;
        self
    }

    /// Sets [`LoadOptions::remove_infinite_points`].
    ///
    /// ```
    /// assert!(!vitreous::io::LoadOptions::new().remove_infinite_points(false).remove_infinite_points);
    /// ```
    #[must_use]
    pub const fn remove_infinite_points(mut self, remove: bool) -> Self {
        self.remove_infinite_points = remove;
        self
    }

    /// Sets [`LoadOptions::remove_duplicated_points`].
    ///
    /// ```
    /// assert!(!vitreous::io::LoadOptions::new().remove_duplicated_points(false).remove_duplicated_points);
    /// ```
    #[must_use]
    pub const fn remove_duplicated_points(mut self, remove: bool) -> Self {
        self.remove_duplicated_points = remove;
        self
    }
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions::new()
    }
}

/// The encoding [`save_point_cloud_with_options`] writes.
///
/// ```
/// assert_eq!(vitreous::io::PlyFormat::default(), vitreous::io::PlyFormat::BinaryLittleEndian);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PlyFormat {
    /// Text; floats printed in their shortest form that reads back bit-exactly.
    Ascii,
    /// Binary, little-endian (the default).
    #[default]
    BinaryLittleEndian,
    /// Binary, big-endian.
    BinaryBigEndian,
}

/// Loads a PLY file with the default [`LoadOptions`].
///
/// # Errors
/// [`Error::Io`] when the file cannot be read; [`Error::Ply`] when it is not
/// a PLY point cloud (no `vertex` element, no `x`/`y`/`z`, malformed or
/// truncated), naming the position in the file.
///
/// ```no_run
/// let cloud = vitreous::io::load_point_cloud("data/engine_parts_0.ply")?;
/// println!("{} points", cloud.len());
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn load_point_cloud(path: impl AsRef<Path>) -> Result<PointCloud> {
    load_point_cloud_with_options(path, &LoadOptions::default())
}

/// Loads a PLY file, dropping what `options` says.
///
/// # Errors
/// As [`load_point_cloud`].
///
/// ```
/// use vitreous::io::{LoadOptions, load_point_cloud_with_options};
///
/// let missing = load_point_cloud_with_options("no/such/file.ply", &LoadOptions::default());
/// assert!(missing.unwrap_err().to_string().starts_with("no/such/file.ply"));
/// ```
pub fn load_point_cloud_with_options(path: impl AsRef<Path>, options: &LoadOptions) -> Result<PointCloud> {
    let path = path.as_ref();
    let cloud = stream::read_file(path)
        .map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?
        .map_err(|error| Error::ply(error.from_source(path.display().to_string())))?;
    Ok(cleanup::clean(cloud, options))
}

/// Reads a PLY stream to its end from any reader.
///
/// # Errors
/// [`Error::Io`] (with the path `<reader>`) when reading fails; otherwise as
/// [`load_point_cloud`].
///
/// ```
/// let bytes: &[u8] = b"ply\nformat ascii 1.0\nelement vertex 1\n\
///     property double x\nproperty double y\nproperty double z\nend_header\n1 2 3\n";
/// let cloud = vitreous::io::read_point_cloud(bytes, &Default::default())?;
/// assert_eq!(cloud.positions()[0].z, 3.0);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn read_point_cloud(mut reader: impl Read, options: &LoadOptions) -> Result<PointCloud> {
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes).map_err(|source| Error::Io {
        path: "<reader>".into(),
        source,
    })?;
    parse_named(&bytes, options, "<reader>")
}

/// Parses a PLY file held in memory.
///
/// # Errors
/// As [`load_point_cloud`], with the source named `<bytes>`.
///
/// ```
/// let err = vitreous::io::parse_point_cloud(b"not a ply", &Default::default()).unwrap_err();
/// assert_eq!(err.to_string(), "<bytes>: header line 1: not a PLY file (the first line must be 'ply')");
/// ```
pub fn parse_point_cloud(bytes: &[u8], options: &LoadOptions) -> Result<PointCloud> {
    parse_named(bytes, options, "<bytes>")
}

fn parse_named(bytes: &[u8], options: &LoadOptions, source_name: &str) -> Result<PointCloud> {
    let to_error = |error: Box<PlyError>| Error::ply(error.from_source(source_name));
    let header = header::parse_header(bytes).map_err(|error| to_error(error.prefixed("header ")))?;
    let vertex = header
        .elements
        .iter()
        .position(|element| element.name == "vertex")
        .ok_or_else(|| to_error(no_vertex_element()))?;
    let cloud = read_payload(bytes, &header, vertex).map_err(to_error)?;
    Ok(cleanup::clean(cloud, options))
}

/// The fault of a file without a `vertex` element.
fn no_vertex_element() -> Box<PlyError> {
    PlyError::new(PlyErrorKind::MissingProperty, "no 'vertex' element").in_element("vertex")
}

/// The vertex element `vertex` of a file held in memory whose header is `header`.
fn read_payload(bytes: &[u8], header: &header::Header, vertex: usize) -> PlyResult<PointCloud> {
    match header.format {
        header::Format::Ascii => ascii::read_ascii(bytes, header, vertex),
        _ => binary::read_binary(bytes, header, vertex),
    }
}

/// Saves `cloud` as binary little-endian PLY with every attribute it has.
///
/// # Errors
/// [`Error::Io`] when the file cannot be written.
///
/// ```
/// use nalgebra::Point3;
/// let cloud = vitreous::PointCloud::new(vec![Point3::new(1.0, 2.0, 3.0)]);
/// let path = std::env::temp_dir().join("vitreous_doc_save.ply");
/// vitreous::io::save_point_cloud(&cloud, &path)?;
/// assert_eq!(vitreous::io::load_point_cloud(&path)?, cloud);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn save_point_cloud(cloud: &PointCloud, path: impl AsRef<Path>) -> Result<()> {
    save_point_cloud_with_options(cloud, path, PlyFormat::default())
}

/// Saves `cloud` as PLY in `format`.
///
/// # Errors
/// [`Error::Io`] when the file cannot be written.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::io::{PlyFormat, save_point_cloud_with_options};
/// let cloud = vitreous::PointCloud::new(vec![Point3::new(0.1, 0.2, 0.3)]);
/// let path = std::env::temp_dir().join("vitreous_doc_save_ascii.ply");
/// save_point_cloud_with_options(&cloud, &path, PlyFormat::Ascii)?;
/// assert!(std::fs::read_to_string(&path).unwrap().ends_with("0.1 0.2 0.3\n"));
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn save_point_cloud_with_options(
    cloud: &PointCloud,
    path: impl AsRef<Path>,
    format: PlyFormat,
) -> Result<()> {
    let path = path.as_ref();
    let io_error = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = File::create(path).map_err(io_error)?;
    writer::write_ply(cloud, format, &mut BufWriter::new(file)).map_err(io_error)
}

/// Writes `cloud` as PLY in `format` to any writer.
///
/// # Errors
/// [`Error::Io`] (with the path `<writer>`) when writing fails.
///
/// ```
/// use nalgebra::Point3;
/// let cloud = vitreous::PointCloud::new(vec![Point3::new(1.0, 2.0, 3.0)]);
/// let mut bytes = Vec::new();
/// vitreous::io::write_point_cloud(&cloud, &mut bytes, vitreous::io::PlyFormat::BinaryBigEndian)?;
/// assert!(bytes.starts_with(b"ply\nformat binary_big_endian 1.0\n"));
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn write_point_cloud(cloud: &PointCloud, mut out: impl Write, format: PlyFormat) -> Result<()> {
    writer::write_ply(cloud, format, &mut out).map_err(|source| Error::Io {
        path: "<writer>".into(),
        source,
    })
}
