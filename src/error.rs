//! The crate-wide error type.

use std::path::PathBuf;

/// Everything that can go wrong in vitreous.
///
/// Messages are lowercase, name the SDK parameter (or the file position) and
/// carry the offending value.
///
/// ```
/// use vitreous::{Error, Plane};
///
/// let err = Plane::from_coefficients([0.0, 0.0, 0.0, 1.0]).unwrap_err();
/// assert!(matches!(err, Error::InvalidParameter { .. }));
/// assert!(err.to_string().starts_with("plane_coefficients"));
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is outside its documented range.
    #[error("{name} {message}")]
    InvalidParameter {
        /// The SDK name of the parameter, e.g. `distance_threshold`.
        name: &'static str,
        /// What is wrong with it, including the value given.
        message: String,
    },

    /// An input cloud holds a NaN or infinite position.
    #[error("point_cloud has a non-finite position at index {index}: {position:?}")]
    NonFinitePoint {
        /// Index of the first non-finite position.
        index: usize,
        /// The offending position.
        position: [f32; 3],
    },

    /// Attribute arrays whose length differs from the positions.
    #[error("{attribute} has {got} entries but the cloud has {expected} positions")]
    AttributeLength {
        /// `normals` or `colors`.
        attribute: &'static str,
        /// Number of positions.
        expected: usize,
        /// Number of attribute entries given.
        got: usize,
    },

    /// An index passed to a selection is out of range.
    #[error("indices[{position}] = {index} is out of range for a cloud of {len} points")]
    IndexOutOfRange {
        /// Where in the index list the bad index stands.
        position: usize,
        /// The index itself.
        index: usize,
        /// Number of points in the cloud.
        len: usize,
    },

    /// A mesh's vertex or triangle that the mesh cannot hold: a non-finite
    /// vertex, a triangle referring past the vertices.
    #[error("mesh {element} {index} {reason}")]
    InvalidMesh {
        /// `vertex` or `triangle`.
        element: &'static str,
        /// Its index.
        index: usize,
        /// What is wrong with it, with the values.
        reason: String,
    },

    /// The operation needs at least one point.
    #[error("point_cloud is empty: {operation} needs at least one point")]
    EmptyCloud {
        /// The operation that was asked for.
        operation: &'static str,
    },

    /// Plane segmentation drew only degenerate samples (repeated or collinear points).
    #[error("no plane found: all {iterations} samples were degenerate (repeated or collinear points)")]
    NoPlaneFound {
        /// Hypotheses drawn.
        iterations: usize,
    },

    /// The points do not span the dimensions the operation needs: a convex
    /// hull of coplanar points, an oriented box of collinear ones.
    #[error("point_cloud is degenerate for {operation}: {reason}")]
    Degenerate {
        /// The operation that was asked for.
        operation: &'static str,
        /// What the points lack, e.g. "all 12 points are coplanar".
        reason: String,
    },

    /// A registration has nothing to fit: too few points, or too few
    /// correspondences within the distance at the start.
    #[error("{method} cannot register the clouds: {reason}")]
    Registration {
        /// The registration asked for, e.g. `point-to-point ICP`.
        method: &'static str,
        /// What is missing, with the counts.
        reason: String,
    },

    /// A PLY file (or byte stream) that cannot be read as a point cloud:
    /// the [`PlyError`](crate::io::PlyError) says what kind of fault and
    /// where.
    #[error("{0}")]
    Ply(Box<crate::io::PlyError>),

    /// The k-d tree behind the neighbour search could not index the cloud
    /// (kiddo's construction error, in words: kiddo is not part of the
    /// public API).
    #[error("point_cloud cannot be indexed by the k-d tree: {message}")]
    SpatialIndex {
        /// What the tree reported.
        message: String,
    },

    /// A depth image that cannot be read or written as a 16-bit PNG: not a
    /// PNG, not one grey channel of 16 bits, larger than the limit, or a
    /// depth the format cannot hold.
    #[error("{source_name}: {message}")]
    DepthImage {
        /// The file, or `<reader>` / `<writer>`.
        source_name: String,
        /// What is wrong.
        message: String,
    },

    /// A picture could not be encoded as PNG (feature `render`).
    #[error("cannot encode the picture as PNG: {source}")]
    Render {
        /// The encoder's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },

    /// The Rerun SDK could not record or send (feature `rerun`).
    #[error("rerun: {source}")]
    Rerun {
        /// The SDK's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },

    /// An I/O error while reading or writing a file.
    #[error("{path}: {source}")]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

/// `Result` with the crate's [`Error`].
///
/// ```
/// fn centre(cloud: &vitreous::PointCloud) -> vitreous::Result<nalgebra::Point3<f64>> {
///     vitreous::calculate_point_cloud_centroid(cloud)
/// }
/// assert!(centre(&vitreous::PointCloud::default()).is_err());
/// ```
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An [`Error::Ply`] of `error`.
    pub(crate) fn ply(error: Box<crate::io::PlyError>) -> Self {
        Error::Ply(error)
    }

    /// An [`Error::Rerun`] of the SDK's `error`.
    #[cfg(feature = "rerun")]
    pub(crate) fn rerun(error: impl std::error::Error + Send + Sync + 'static) -> Self {
        Error::Rerun {
            source: Box::new(error),
        }
    }

    /// An [`Error::InvalidMesh`] of the mesh's `element` at `index`.
    pub(crate) fn mesh(element: &'static str, index: usize, reason: impl Into<String>) -> Self {
        Error::InvalidMesh {
            element,
            index,
            reason: reason.into(),
        }
    }

    /// An [`Error::InvalidParameter`] for the parameter `name`.
    pub(crate) fn parameter(name: &'static str, message: impl Into<String>) -> Self {
        Error::InvalidParameter {
            name,
            message: message.into(),
        }
    }
}
