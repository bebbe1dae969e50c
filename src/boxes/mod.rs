//! Boxes: the axis-aligned [`Aabb`] with a cloud's bounding box and the
//! filters that keep the points inside one (the SDK's bounding-box and
//! pass-through filters, in one vectorised pass as the plane filters); the
//! oriented [`Obb`], its fits and filter; the principal axes they share.

mod axes;
mod calipers;
mod fit;
mod oriented;

pub use axes::PrincipalAxesMethod;
pub use fit::OrientedBoxFit;
pub use oriented::Obb;

use nalgebra::{Point3, Vector3};

use crate::cloud::PointCloud;
use crate::cloud::compaction::{self, PointTest};
use crate::error::{Error, Result};
use crate::kernel::bounds::bounding_box;

/// An axis-aligned box from `min` to `max` (each `min <= max`), in f64.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::Aabb;
///
/// let aabb = Aabb::new([0.0, 0.0, 0.0], [2.0, 4.0, 1.0])?;
/// assert_eq!(aabb.center(), Point3::new(1.0, 2.0, 0.5));
/// assert_eq!(aabb.volume(), 8.0);
/// assert!(aabb.contains([2.0, 4.0, 1.0]));
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    min: Point3<f64>,
    max: Point3<f64>,
}

impl Aabb {
    /// The box from `min` to `max`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `bbox` when a corner is not finite
    /// or `min > max` on some axis (a flat box, `min == max`, is allowed).
    ///
    /// ```
    /// assert!(vitreous::Aabb::new([0.0, 0.0, 0.0], [1.0, -1.0, 1.0]).is_err());
    /// ```
    pub fn new(min: impl Into<Point3<f64>>, max: impl Into<Point3<f64>>) -> Result<Self> {
        let (min, max) = (min.into(), max.into());
        if !(min.iter().chain(max.iter()).all(|value| value.is_finite())) {
            return Err(Error::parameter(
                "bbox",
                format!(
                    "must have finite corners, got {:?} and {:?}",
                    min.coords.as_slice(),
                    max.coords.as_slice()
                ),
            ));
        }
        if let Some(axis) = (0..3).find(|&axis| min[axis] > max[axis]) {
            return Err(Error::parameter(
                "bbox",
                format!(
                    "must have min <= max on every axis, got {} > {} on axis {axis}",
                    min[axis], max[axis]
                ),
            ));
        }
        Ok(Aabb { min, max })
    }

    /// The box `[x_min, y_min, z_min, x_max, y_max, z_max]`, as the SDK's
    /// `Box3D.from_xyzxyz` takes it.
    ///
    /// # Errors
    /// As [`Aabb::new`].
    ///
    /// ```
    /// let aabb = vitreous::Aabb::from_xyzxyz([0.0, 1.0, 2.0, 3.0, 4.0, 5.0])?;
    /// assert_eq!(aabb.extent(), nalgebra::Vector3::new(3.0, 3.0, 3.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn from_xyzxyz([x_min, y_min, z_min, x_max, y_max, z_max]: [f64; 6]) -> Result<Self> {
        Self::new([x_min, y_min, z_min], [x_max, y_max, z_max])
    }

    /// The low corner.
    ///
    /// ```
    /// let aabb = vitreous::Aabb::new([-1.0, 0.0, 0.0], [1.0, 1.0, 1.0])?;
    /// assert_eq!(aabb.min().x, -1.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn min(&self) -> Point3<f64> {
        self.min
    }

    /// The high corner.
    ///
    /// ```
    /// let aabb = vitreous::Aabb::new([-1.0, 0.0, 0.0], [1.0, 1.0, 1.0])?;
    /// assert_eq!(aabb.max().x, 1.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn max(&self) -> Point3<f64> {
        self.max
    }

    /// The centre.
    ///
    /// ```
    /// let aabb = vitreous::Aabb::new([0.0; 3], [2.0; 3])?;
    /// assert_eq!(aabb.center(), nalgebra::Point3::new(1.0, 1.0, 1.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn center(&self) -> Point3<f64> {
        nalgebra::center(&self.min, &self.max)
    }

    /// The side lengths (the SDK's width, height and depth).
    ///
    /// ```
    /// let aabb = vitreous::Aabb::new([0.0; 3], [1.0, 2.0, 3.0])?;
    /// assert_eq!(aabb.extent().z, 3.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn extent(&self) -> Vector3<f64> {
        self.max - self.min
    }

    /// The volume.
    ///
    /// ```
    /// assert_eq!(vitreous::Aabb::new([0.0; 3], [1.0, 2.0, 3.0])?.volume(), 6.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn volume(&self) -> f64 {
        self.extent().product()
    }

    /// Whether `point` lies in the box, faces included.
    ///
    /// ```
    /// let aabb = vitreous::Aabb::new([0.0; 3], [1.0; 3])?;
    /// assert!(aabb.contains([1.0, 0.0, 0.5]) && !aabb.contains([1.0, 0.0, 1.5]));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn contains(&self, point: impl Into<Point3<f64>>) -> bool {
        let point = point.into();
        (0..3).all(|axis| self.min[axis] <= point[axis] && point[axis] <= self.max[axis])
    }

    /// The eight corners, `x` varying fastest, then `y`, then `z`.
    ///
    /// ```
    /// let corners = vitreous::Aabb::new([0.0; 3], [1.0; 3])?.corners();
    /// assert_eq!(corners[0], nalgebra::Point3::origin());
    /// assert_eq!(corners[7], nalgebra::Point3::new(1.0, 1.0, 1.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn corners(&self) -> [Point3<f64>; 8] {
        std::array::from_fn(|corner| {
            let pick = |axis: usize| {
                if corner >> axis & 1 == 0 {
                    self.min[axis]
                } else {
                    self.max[axis]
                }
            };
            Point3::new(pick(0), pick(1), pick(2))
        })
    }

    /// The SDK's `Box3D` layout: `[min_x, min_y, min_z, width, height, depth]`.
    ///
    /// ```
    /// let aabb = vitreous::Aabb::new([1.0, 2.0, 3.0], [2.0, 4.0, 6.0])?;
    /// assert_eq!(aabb.to_sdk_box(), [1.0, 2.0, 3.0, 1.0, 2.0, 3.0]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn to_sdk_box(&self) -> [f64; 6] {
        let extent = self.extent();
        [self.min.x, self.min.y, self.min.z, extent.x, extent.y, extent.z]
    }
}

impl PointCloud {
    /// The smallest axis-aligned box holding every point: exact, since the
    /// f32 coordinates' minima and maxima are exact in f64.
    ///
    /// # Errors
    /// [`Error::EmptyCloud`] for an empty cloud; [`Error::NonFinitePoint`]
    /// for the first NaN or infinite position.
    ///
    /// ```
    /// use nalgebra::Point3;
    ///
    /// let cloud = vitreous::PointCloud::new(vec![Point3::new(1.0, -2.0, 0.5), Point3::new(-1.0, 3.0, 0.5)]);
    /// let aabb = cloud.axis_aligned_bounding_box()?;
    /// assert_eq!((aabb.min(), aabb.max()), (Point3::new(-1.0, -2.0, 0.5), Point3::new(1.0, 3.0, 0.5)));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn axis_aligned_bounding_box(&self) -> Result<Aabb> {
        if self.is_empty() {
            return Err(Error::EmptyCloud {
                operation: "axis-aligned bounding box",
            });
        }
        let (low, high) = bounding_box(self.positions())?;
        Ok(Aabb {
            min: Point3::from(low),
            max: Point3::from(high),
        })
    }

    /// The points inside `aabb` (faces included), in input order with all
    /// attributes. Coordinates are compared in f64, so a box given in f64
    /// is honoured to the last bit.
    ///
    /// # Errors
    /// [`Error::NonFinitePoint`] for the first NaN or infinite position.
    ///
    /// ```
    /// use nalgebra::Point3;
    ///
    /// let cloud = vitreous::PointCloud::new(vec![Point3::new(0.5, 0.5, 0.5), Point3::new(2.0, 0.5, 0.5)]);
    /// let inside = cloud.filter_by_box(&vitreous::Aabb::new([0.0; 3], [1.0; 3])?)?;
    /// assert_eq!(inside.len(), 1);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn filter_by_box(&self, aabb: &Aabb) -> Result<PointCloud> {
        compaction::kept_cloud(self, &InBox::new(aabb))
    }

    /// The ascending indices of the points inside `aabb`. See
    /// [`PointCloud::filter_by_box`].
    ///
    /// # Errors
    /// As [`PointCloud::filter_by_box`].
    ///
    /// ```
    /// use nalgebra::Point3;
    ///
    /// let cloud = vitreous::PointCloud::new(vec![Point3::new(2.0, 0.0, 0.0), Point3::new(0.5, 0.5, 0.5)]);
    /// assert_eq!(cloud.box_indices(&vitreous::Aabb::new([0.0; 3], [1.0; 3])?)?, vec![1]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn box_indices(&self, aabb: &Aabb) -> Result<Vec<usize>> {
        compaction::kept_indices(self.positions(), &InBox::new(aabb))
    }
}

/// Keeps the points inside a box, compared in f64 without a branch.
struct InBox {
    min: [f64; 3],
    max: [f64; 3],
}

impl InBox {
    fn new(aabb: &Aabb) -> Self {
        InBox {
            min: aabb.min.coords.into(),
            max: aabb.max.coords.into(),
        }
    }
}

impl PointTest for InBox {
    #[inline(always)]
    fn keep(&self, point: &Point3<f32>) -> bool {
        let [x, y, z] = [point.x, point.y, point.z].map(f64::from);
        (self.min[0] <= x)
            & (x <= self.max[0])
            & (self.min[1] <= y)
            & (y <= self.max[1])
            & (self.min[2] <= z)
            & (z <= self.max[2])
    }
}
