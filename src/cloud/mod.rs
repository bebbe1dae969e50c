//! The [`PointCloud`] type.

pub(crate) mod buffers;
mod centroid;
pub(crate) mod compaction;
mod concat;
mod interop;
mod partition;
#[cfg(feature = "serde")]
mod serialization;
mod stride;

use nalgebra::{Point3, Vector3};

pub(crate) use centroid::mean_of;
pub use concat::DroppedAttributes;
pub use partition::Partition;

use crate::error::{Error, Result};
use crate::kernel::parallel;

/// The parts of a [`PointCloud`]: positions, normals and colours.
///
/// ```
/// let (positions, normals, colors): vitreous::CloudParts = vitreous::synthetic::engine_parts(100, 1).into_parts();
/// assert_eq!(positions.len(), 100);
/// assert!(normals.is_some() && colors.is_some());
/// ```
pub type CloudParts = (Vec<Point3<f32>>, Option<Vec<Vector3<f32>>>, Option<Vec<[u8; 3]>>);

/// A cloud of float32 positions with optional normals and RGB colours.
///
/// Every attribute present has exactly one entry per position: the
/// constructors check it, and every operation of the crate keeps it.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::PointCloud;
///
/// let cloud = PointCloud::new(vec![Point3::new(0.0, 0.0, 1.0), Point3::new(1.0, 0.0, 1.0)])
///     .with_colors(vec![[255, 0, 0], [0, 255, 0]])?;
/// assert_eq!(cloud.len(), 2);
/// assert!(cloud.normals().is_none());
/// assert_eq!(cloud.colors().unwrap()[1], [0, 255, 0]);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "crate::cloud::serialization::CloudFields")
)]
pub struct PointCloud {
    positions: Vec<Point3<f32>>,
    normals: Option<Vec<Vector3<f32>>>,
    colors: Option<Vec<[u8; 3]>>,
}

impl PointCloud {
    /// A cloud of positions only.
    ///
    /// ```
    /// let cloud = vitreous::PointCloud::new(vec![nalgebra::Point3::origin()]);
    /// assert_eq!(cloud.len(), 1);
    /// ```
    #[must_use]
    pub fn new(positions: Vec<Point3<f32>>) -> Self {
        PointCloud {
            positions,
            normals: None,
            colors: None,
        }
    }

    /// A cloud from all its parts.
    ///
    /// # Errors
    /// [`Error::AttributeLength`] when `normals` or `colors` has a length other
    /// than `positions.len()`.
    ///
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// let ok = vitreous::PointCloud::from_parts(
    ///     vec![Point3::origin()], Some(vec![Vector3::z()]), None);
    /// assert!(ok.is_ok());
    /// let bad = vitreous::PointCloud::from_parts(vec![Point3::origin()], None, Some(vec![]));
    /// assert!(bad.is_err());
    /// ```
    pub fn from_parts(
        positions: Vec<Point3<f32>>,
        normals: Option<Vec<Vector3<f32>>>,
        colors: Option<Vec<[u8; 3]>>,
    ) -> Result<Self> {
        let cloud = PointCloud::new(positions);
        let cloud = match normals {
            Some(normals) => cloud.with_normals(normals)?,
            None => cloud,
        };
        match colors {
            Some(colors) => cloud.with_colors(colors),
            None => Ok(cloud),
        }
    }

    /// The same cloud with `normals` attached (replacing any it had).
    ///
    /// # Errors
    /// [`Error::AttributeLength`] when `normals.len() != self.len()`.
    ///
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// let cloud = vitreous::PointCloud::new(vec![Point3::origin()]).with_normals(vec![Vector3::x()])?;
    /// assert_eq!(cloud.normals().unwrap(), &[Vector3::x()]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn with_normals(mut self, normals: Vec<Vector3<f32>>) -> Result<Self> {
        check_length("normals", self.len(), normals.len())?;
        self.normals = Some(normals);
        Ok(self)
    }

    /// The same cloud with `colors` attached (replacing any it had).
    ///
    /// # Errors
    /// [`Error::AttributeLength`] when `colors.len() != self.len()`.
    ///
    /// ```
    /// let cloud = vitreous::PointCloud::new(vec![nalgebra::Point3::origin()]).with_colors(vec![[1, 2, 3]])?;
    /// assert_eq!(cloud.colors().unwrap(), &[[1, 2, 3]]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn with_colors(mut self, colors: Vec<[u8; 3]>) -> Result<Self> {
        check_length("colors", self.len(), colors.len())?;
        self.colors = Some(colors);
        Ok(self)
    }

    /// The positions, in cloud order.
    ///
    /// ```
    /// let cloud = vitreous::PointCloud::new(vec![nalgebra::Point3::new(1.0, 2.0, 3.0)]);
    /// assert_eq!(cloud.positions()[0].y, 2.0);
    /// ```
    #[must_use]
    pub fn positions(&self) -> &[Point3<f32>] {
        &self.positions
    }

    /// The normals, when the cloud has them.
    ///
    /// ```
    /// assert!(vitreous::PointCloud::default().normals().is_none());
    /// ```
    #[must_use]
    pub fn normals(&self) -> Option<&[Vector3<f32>]> {
        self.normals.as_deref()
    }

    /// The RGB colours, when the cloud has them.
    ///
    /// ```
    /// assert!(vitreous::PointCloud::default().colors().is_none());
    /// ```
    #[must_use]
    pub fn colors(&self) -> Option<&[[u8; 3]]> {
        self.colors.as_deref()
    }

    /// Number of points.
    ///
    /// ```
    /// assert_eq!(vitreous::PointCloud::default().len(), 0);
    /// ```
    #[must_use]
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether the cloud has no points.
    ///
    /// ```
    /// assert!(vitreous::PointCloud::default().is_empty());
    /// ```
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// The parts `(positions, normals, colors)`, moved out.
    ///
    /// ```
    /// let (positions, normals, colors) = vitreous::PointCloud::default().into_parts();
    /// assert!(positions.is_empty() && normals.is_none() && colors.is_none());
    /// ```
    #[must_use]
    pub fn into_parts(self) -> CloudParts {
        (self.positions, self.normals, self.colors)
    }

    /// The points at `indices`, in the order given (repeats allowed), with
    /// every attribute carried along.
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for the first index `>= self.len()`.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// let cloud = vitreous::PointCloud::new(vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0)])
    ///     .with_colors(vec![[0, 0, 0], [9, 9, 9]])?;
    /// let picked = cloud.select(&[1, 0, 1])?;
    /// assert_eq!(picked.positions()[0].x, 1.0);
    /// assert_eq!(picked.colors().unwrap(), &[[9, 9, 9], [0, 0, 0], [9, 9, 9]]);
    /// assert!(cloud.select(&[2]).is_err());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn select(&self, indices: &[usize]) -> Result<PointCloud> {
        if let Some((position, &index)) = indices.iter().enumerate().find(|(_, i)| **i >= self.len()) {
            return Err(Error::IndexOutOfRange {
                position,
                index,
                len: self.len(),
            });
        }
        Ok(self.gather(indices))
    }

    /// [`PointCloud::select`] for indices known to be in range.
    pub(crate) fn gather(&self, indices: &[usize]) -> PointCloud {
        PointCloud {
            positions: parallel::map_collect(indices, |&i| self.positions[i]),
            normals: self
                .normals
                .as_ref()
                .map(|normals| parallel::map_collect(indices, |&i| normals[i])),
            colors: self
                .colors
                .as_ref()
                .map(|colors| parallel::map_collect(indices, |&i| colors[i])),
        }
    }

    /// Mutable access to the positions for the crate's in-place kernels; the
    /// length cannot change through a slice, so the invariant holds.
    pub(crate) fn positions_mut(&mut self) -> &mut [Point3<f32>] {
        &mut self.positions
    }

    /// The normals, to change in place (their count cannot change).
    pub(crate) fn normals_mut(&mut self) -> Option<&mut [Vector3<f32>]> {
        self.normals.as_deref_mut()
    }

    /// Replaces every normal, where the cloud has normals, by `normal`.
    pub(crate) fn fill_normals(&mut self, normal: Vector3<f32>) {
        if let Some(normals) = self.normals.as_mut() {
            normals.fill(normal);
        }
    }
}

fn check_length(attribute: &'static str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(Error::AttributeLength {
            attribute,
            expected,
            got,
        })
    }
}
