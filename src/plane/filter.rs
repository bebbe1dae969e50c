//! Filters that keep points by their position relative to a plane.

use nalgebra::Point3;

use crate::check;
use crate::cloud::PointCloud;
use crate::cloud::compaction::{self, PointTest};
use crate::error::Result;
use crate::plane::Plane;

impl PointCloud {
    /// The points within `distance_threshold` of `plane` on either side
    /// (inclusive: a point at exactly the threshold is kept), in input order,
    /// with normals and colours carried along.
    ///
    /// Distances are computed in f64 from the f32 positions.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `distance_threshold` unless it is
    /// finite and `> 0`; [`Error::NonFinitePoint`](crate::Error::NonFinitePoint) for the first NaN or
    /// infinite position.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::{Plane, PointCloud};
    ///
    /// let cloud = PointCloud::new(vec![Point3::new(0.0, 0.0, 0.5), Point3::new(0.0, 0.0, 2.0)]);
    /// let floor = Plane::from_coefficients([0.0, 0.0, 1.0, 0.0])?;
    /// let near = cloud.filter_by_plane_distance(&floor, 0.5)?;
    /// assert_eq!(near.len(), 1);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn filter_by_plane_distance(&self, plane: &Plane, distance_threshold: f64) -> Result<PointCloud> {
        check::positive("distance_threshold", distance_threshold)?;
        compaction::kept_cloud(self, &NearPlane::new(plane, distance_threshold))
    }

    /// The sorted indices [`PointCloud::filter_by_plane_distance`] keeps.
    ///
    /// # Errors
    /// As [`PointCloud::filter_by_plane_distance`].
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::{Plane, PointCloud};
    ///
    /// let cloud = PointCloud::new(vec![Point3::new(0.0, 0.0, 3.0), Point3::new(0.0, 0.0, -0.05)]);
    /// let floor = Plane::from_coefficients([0.0, 0.0, 1.0, 0.0])?;
    /// assert_eq!(cloud.plane_distance_indices(&floor, 0.1)?, vec![1]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn plane_distance_indices(&self, plane: &Plane, distance_threshold: f64) -> Result<Vec<usize>> {
        check::positive("distance_threshold", distance_threshold)?;
        compaction::kept_indices(self.positions(), &NearPlane::new(plane, distance_threshold))
    }

    /// The points on one side of `plane`: with `keep_positive_side`, those with
    /// `n · p + d >= 0` (the plane itself included), otherwise those with
    /// `n · p + d < 0`; in input order with all attributes.
    ///
    /// # Errors
    /// [`Error::NonFinitePoint`](crate::Error::NonFinitePoint) for the first NaN or infinite position.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::{Plane, PointCloud};
    ///
    /// let cloud = PointCloud::new(vec![Point3::new(0.0, 0.0, 0.0), Point3::new(0.0, 0.0, -1.0)]);
    /// let floor = Plane::from_coefficients([0.0, 0.0, 1.0, 0.0])?;
    /// assert_eq!(cloud.filter_by_plane_side(&floor, true)?.len(), 1);
    /// assert_eq!(cloud.filter_by_plane_side(&floor, false)?.positions()[0].z, -1.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn filter_by_plane_side(&self, plane: &Plane, keep_positive_side: bool) -> Result<PointCloud> {
        compaction::kept_cloud(self, &PlaneSide::new(plane, keep_positive_side))
    }

    /// The sorted indices [`PointCloud::filter_by_plane_side`] keeps.
    ///
    /// # Errors
    /// As [`PointCloud::filter_by_plane_side`].
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::{Plane, PointCloud};
    ///
    /// let cloud = PointCloud::new(vec![Point3::new(0.0, 0.0, 2.0), Point3::new(0.0, 0.0, -1.0)]);
    /// let floor = Plane::from_coefficients([0.0, 0.0, 1.0, 0.0])?;
    /// assert_eq!(cloud.plane_side_indices(&floor, false)?, vec![1]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn plane_side_indices(&self, plane: &Plane, keep_positive_side: bool) -> Result<Vec<usize>> {
        compaction::kept_indices(self.positions(), &PlaneSide::new(plane, keep_positive_side))
    }
}

/// Keeps the points within a distance of a plane (inclusive, either side).
pub(crate) struct NearPlane {
    plane: Plane,
    distance_threshold: f64,
}

impl NearPlane {
    /// The test `|n · p + d| <= distance_threshold`.
    pub(crate) fn new(plane: &Plane, distance_threshold: f64) -> Self {
        NearPlane {
            plane: *plane,
            distance_threshold,
        }
    }
}

impl PointTest for NearPlane {
    #[inline(always)]
    fn keep(&self, point: &Point3<f32>) -> bool {
        self.plane.signed_distance_f32(point).abs() <= self.distance_threshold
    }
}

/// Keeps the points on one side of a plane (the positive side includes it).
struct PlaneSide {
    plane: Plane,
    keep_positive_side: bool,
}

impl PlaneSide {
    fn new(plane: &Plane, keep_positive_side: bool) -> Self {
        PlaneSide {
            plane: *plane,
            keep_positive_side,
        }
    }
}

impl PointTest for PlaneSide {
    #[inline(always)]
    fn keep(&self, point: &Point3<f32>) -> bool {
        (self.plane.signed_distance_f32(point) >= 0.0) == self.keep_positive_side
    }
}
