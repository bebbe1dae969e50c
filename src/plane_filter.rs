//! Filters that keep points by their position relative to a plane.

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::plane::Plane;
use crate::selection;

impl PointCloud {
    /// The points within `distance_threshold` of `plane` on either side
    /// (inclusive: a point at exactly the threshold is kept), in input order,
    /// with normals and colours carried along.
    ///
    /// Distances are computed in f64 from the f32 positions.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `distance_threshold` unless it is
    /// finite and `> 0`; [`Error::NonFinitePoint`] for the first NaN or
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
        check_distance_threshold(distance_threshold)?;
        selection::kept_cloud(self, |p| plane.signed_distance_f32(p).abs() <= distance_threshold)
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
        check_distance_threshold(distance_threshold)?;
        selection::kept_indices(self.positions(), |p| {
            plane.signed_distance_f32(p).abs() <= distance_threshold
        })
    }

    /// The points on one side of `plane`: with `keep_positive_side`, those with
    /// `n · p + d >= 0` (the plane itself included), otherwise those with
    /// `n · p + d < 0`; in input order with all attributes.
    ///
    /// # Errors
    /// [`Error::NonFinitePoint`] for the first NaN or infinite position.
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
        selection::kept_cloud(self, |p| is_on_side(plane, p, keep_positive_side))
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
        selection::kept_indices(self.positions(), |p| is_on_side(plane, p, keep_positive_side))
    }
}

#[inline]
fn is_on_side(plane: &Plane, point: &nalgebra::Point3<f32>, keep_positive_side: bool) -> bool {
    (plane.signed_distance_f32(point) >= 0.0) == keep_positive_side
}

/// Checks the SDK's `distance_threshold` parameter.
pub(crate) fn check_distance_threshold(distance_threshold: f64) -> Result<()> {
    if distance_threshold.is_finite() && distance_threshold > 0.0 {
        Ok(())
    } else {
        Err(Error::parameter(
            "distance_threshold",
            format!("must be finite and > 0, got {distance_threshold}"),
        ))
    }
}
