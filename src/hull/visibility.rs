//! Hidden-point removal (Katz, Tal and Basri 2007): which points a
//! viewpoint sees, with no surface reconstructed.
//!
//! Each point is flipped about the sphere of the radius `R` around the
//! viewpoint (`p -> p + 2 (R - |p|) p / |p|`, the viewpoint at the
//! origin): points near the viewpoint land far out, and a point hidden
//! behind another lands inside the convex hull of the flipped set and the
//! viewpoint. The visible points are those whose flips are hull vertices.
//! A larger `R` keeps more points of a surface seen at a grazing angle,
//! and also more hidden points peering between sparse near ones; the paper
//! and Open3D take it around a hundred times the cloud's size.

use nalgebra::{Point3, Vector3};

use super::ConvexHull;
use crate::check;
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::kernel::bounds::bounding_box;
use crate::kernel::parallel;

impl PointCloud {
    /// The ascending indices of the points visible from `viewpoint` by
    /// hidden-point removal with the flip radius `visibility_radius` (see
    /// the module's notes).
    ///
    /// Points farther than `visibility_radius` from the viewpoint are not
    /// visible (the SDK says so; the flip needs `|p| < R`), nor is a point at
    /// the viewpoint itself (it has no direction to flip along). Fewer than
    /// three points in range, or points that with the viewpoint span no
    /// volume (all on one plane through it), are all visible: nothing can
    /// hide them.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `viewpoint` (not finite) or
    /// `visibility_radius` (not finite and positive);
    /// [`Error::NonFinitePoint`].
    ///
    /// ```
    /// use nalgebra::Point3;
    ///
    /// // A near wall of 16 points hides a far one of the same size from a
    /// // viewpoint on the axis. (A much larger radius would also call far
    /// // points visible that peer between near ones this sparse.)
    /// let mut points = Vec::new();
    /// for depth in [1.0, 2.0] {
    ///     for i in 0..16 {
    ///         points.push(Point3::new((i % 4) as f32 * 0.1, (i / 4) as f32 * 0.1, depth));
    ///     }
    /// }
    /// let cloud = vitreous::PointCloud::new(points);
    /// let visible = cloud.visible_indices([0.15, 0.15, 0.0], 10.0)?;
    /// assert_eq!(visible, (0..16).collect::<Vec<usize>>());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn visible_indices(
        &self,
        viewpoint: impl Into<Point3<f64>>,
        visibility_radius: f64,
    ) -> Result<Vec<usize>> {
        let viewpoint = viewpoint.into();
        if !viewpoint.iter().all(|value| value.is_finite()) {
            return Err(Error::parameter(
                "viewpoint",
                format!("must be finite, got {:?}", viewpoint.coords.as_slice()),
            ));
        }
        check::positive("visibility_radius", visibility_radius)?;
        if self.is_empty() {
            return Ok(Vec::new());
        }
        bounding_box(self.positions())?;
        let radius = visibility_radius;
        let flips: Vec<Option<Vector3<f64>>> = parallel::map_collect(self.positions(), |point| {
            let offset = point.cast::<f64>() - viewpoint;
            let distance = offset.norm();
            (distance > 0.0 && distance <= radius).then(|| offset * (2.0 * radius / distance - 1.0))
        });
        let in_range: Vec<usize> = (0..flips.len()).filter(|&i| flips[i].is_some()).collect();
        let mut flipped: Vec<Point3<f64>> = Vec::with_capacity(in_range.len() + 1);
        flipped.extend(in_range.iter().filter_map(|&i| flips[i].map(Point3::from)));
        flipped.push(Point3::origin());
        match ConvexHull::of(&flipped, |&point| point) {
            Ok(hull) => Ok(hull
                .vertex_indices()
                .iter()
                .filter(|&&vertex| vertex < in_range.len())
                .map(|&vertex| in_range[vertex])
                .collect()),
            Err(Error::Degenerate { .. }) => Ok(in_range),
            Err(other) => Err(other),
        }
    }

    /// The cloud of [`PointCloud::visible_indices`], in order with every
    /// attribute.
    ///
    /// # Errors
    /// As [`PointCloud::visible_indices`].
    ///
    /// ```
    /// let scan = vitreous::synthetic::tabletop_cans(5_000, 1);
    /// let seen = scan.filter_by_visibility([0.0, 0.0, 0.0], 1e6)?;
    /// assert!(seen.len() < scan.len());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn filter_by_visibility(
        &self,
        viewpoint: impl Into<Point3<f64>>,
        visibility_radius: f64,
    ) -> Result<PointCloud> {
        self.select(&self.visible_indices(viewpoint, visibility_radius)?)
    }
}
