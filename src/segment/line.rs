//! [`Line`] and the points near it.

use nalgebra::{Point3, Vector3};

use crate::check;
use crate::cloud::PointCloud;
use crate::cloud::compaction::{self, PointTest};
use crate::error::{Error, Result};
use crate::plane::unit_normal;

/// An infinite line through `point` along a unit `direction`, in f64.
///
/// ```
/// use vitreous::Line;
///
/// let axis = Line::new([0.0, 0.0, 0.0], [0.0, 0.0, 5.0])?;
/// assert_eq!(axis.direction(), nalgebra::Vector3::z());
/// assert_eq!(axis.distance([3.0, 4.0, 10.0]), 5.0);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    point: Point3<f64>,
    direction: Vector3<f64>,
}

impl Line {
    /// The line through `point` along `direction` (any non-zero length: it
    /// is normalised).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `reference_point` when the point is
    /// not finite, or `reference_vector` when the direction is not finite or
    /// shorter than [`crate::Plane::MIN_NORMAL_LENGTH`].
    ///
    /// ```
    /// assert!(vitreous::Line::new([0.0; 3], [0.0; 3]).is_err());
    /// ```
    pub fn new(point: impl Into<Point3<f64>>, direction: impl Into<Vector3<f64>>) -> Result<Self> {
        let point = point.into();
        let direction = unit_normal(direction.into(), "reference_vector")?;
        if !point.iter().all(|value| value.is_finite()) {
            return Err(Error::parameter(
                "reference_point",
                format!("must be finite, got {:?}", point.coords.as_slice()),
            ));
        }
        Ok(Line { point, direction })
    }

    /// A point of the line.
    ///
    /// ```
    /// let line = vitreous::Line::new([1.0, 2.0, 3.0], [1.0, 0.0, 0.0])?;
    /// assert_eq!(line.point(), nalgebra::Point3::new(1.0, 2.0, 3.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn point(&self) -> Point3<f64> {
        self.point
    }

    /// The unit direction.
    ///
    /// ```
    /// let line = vitreous::Line::new([0.0; 3], [0.0, 2.0, 0.0])?;
    /// assert_eq!(line.direction(), nalgebra::Vector3::y());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn direction(&self) -> Vector3<f64> {
        self.direction
    }

    /// The distance from `point` to the line: `|(p - a) × u|`, which loses
    /// no precision near the line as `|p - a|² - ((p - a) · u)²` would.
    ///
    /// ```
    /// let line = vitreous::Line::new([0.0; 3], [1.0, 1.0, 0.0])?;
    /// assert!((line.distance([1.0, 0.0, 0.0]) - 0.5f64.sqrt()).abs() < 1e-15);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn distance(&self, point: impl Into<Point3<f64>>) -> f64 {
        self.squared_distance(point.into().into()).sqrt()
    }

    /// The squared distance from `[x, y, z]`, the one formula of the filter
    /// and [`Line::distance`].
    #[inline(always)]
    fn squared_distance(&self, [x, y, z]: [f64; 3]) -> f64 {
        let [dx, dy, dz] = [x - self.point.x, y - self.point.y, z - self.point.z];
        let [ux, uy, uz] = [self.direction.x, self.direction.y, self.direction.z];
        let [cx, cy, cz] = [dy * uz - dz * uy, dz * ux - dx * uz, dx * uy - dy * ux];
        (cx * cx + cy * cy) + cz * cz
    }
}

impl PointCloud {
    /// The points within `distance_threshold` of `line` (inclusive), in
    /// input order with all attributes.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `distance_threshold` unless it is
    /// finite and `> 0`; [`Error::NonFinitePoint`] for the first NaN or
    /// infinite position.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::{Line, PointCloud};
    ///
    /// let cloud = PointCloud::new(vec![Point3::new(0.5, 0.0, 9.0), Point3::new(3.0, 0.0, 0.0)]);
    /// let near = cloud.filter_by_line_distance(&Line::new([0.0; 3], [0.0, 0.0, 1.0])?, 1.0)?;
    /// assert_eq!(near.len(), 1);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn filter_by_line_distance(&self, line: &Line, distance_threshold: f64) -> Result<PointCloud> {
        check::positive("distance_threshold", distance_threshold)?;
        compaction::kept_cloud(self, &NearLine::new(line, distance_threshold))
    }

    /// The ascending indices of the points within `distance_threshold` of
    /// `line`. See [`PointCloud::filter_by_line_distance`].
    ///
    /// # Errors
    /// As [`PointCloud::filter_by_line_distance`].
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::{Line, PointCloud};
    ///
    /// let cloud = PointCloud::new(vec![Point3::new(3.0, 0.0, 0.0), Point3::new(0.5, 0.0, 9.0)]);
    /// assert_eq!(cloud.line_distance_indices(&Line::new([0.0; 3], [0.0, 0.0, 1.0])?, 1.0)?, vec![1]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn line_distance_indices(&self, line: &Line, distance_threshold: f64) -> Result<Vec<usize>> {
        check::positive("distance_threshold", distance_threshold)?;
        compaction::kept_indices(self.positions(), &NearLine::new(line, distance_threshold))
    }
}

/// Keeps the points within a distance of a line, compared squared in f64.
struct NearLine {
    line: Line,
    squared_threshold: f64,
}

impl NearLine {
    fn new(line: &Line, distance_threshold: f64) -> Self {
        NearLine {
            line: *line,
            squared_threshold: distance_threshold * distance_threshold,
        }
    }
}

impl PointTest for NearLine {
    #[inline(always)]
    fn keep(&self, point: &Point3<f32>) -> bool {
        self.line
            .squared_distance([point.x, point.y, point.z].map(f64::from))
            <= self.squared_threshold
    }
}
