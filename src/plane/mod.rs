//! The [`Plane`] type: a unit normal and an offset, held in f64.

pub(crate) mod filter;
mod fit;
mod projection;
mod segmentation;

use nalgebra::{Point3, Vector3};

pub use segmentation::{PlaneFit, PlaneSegmentation};

use crate::error::{Error, Result};

/// A plane `n · p + d = 0` with a unit normal `n`, held in f64.
///
/// A `Plane` can only be built through its checked constructors, so an invalid
/// plane (zero or non-finite normal, non-finite offset) cannot exist. Both
/// constructors normalise: a plane given with a non-unit normal or unnormalised
/// coefficients is the same plane as the normalised one.
///
/// ```
/// use vitreous::Plane;
///
/// let plane = Plane::from_coefficients([0.0, 0.0, 2.0, -1.0])?;
/// assert_eq!(plane.coefficients(), [0.0, 0.0, 1.0, -0.5]);
/// assert_eq!(plane.signed_distance([0.0, 0.0, 1.5]), 1.0);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "[f64; 4]", into = "[f64; 4]")
)]
pub struct Plane {
    normal: Vector3<f64>,
    offset: f64,
}

impl Plane {
    /// Normals (or `[a, b, c]` coefficient vectors) shorter than this are
    /// rejected as too close to zero to define a direction.
    ///
    /// ```
    /// use vitreous::Plane;
    ///
    /// assert!(Plane::from_point_normal([0.0; 3], [0.0, 0.0, Plane::MIN_NORMAL_LENGTH / 2.0]).is_err());
    /// ```
    pub const MIN_NORMAL_LENGTH: f64 = 1e-12;

    /// The plane through `point` with normal `normal` (any non-zero length).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `plane_normal` when the normal is
    /// non-finite or shorter than [`Plane::MIN_NORMAL_LENGTH`], and naming `point`
    /// when the point is non-finite.
    ///
    /// ```
    /// use vitreous::Plane;
    ///
    /// let plane = Plane::from_point_normal([0.0, 0.0, 5.0], [0.0, 0.0, -3.0])?;
    /// assert_eq!(plane.coefficients(), [0.0, 0.0, -1.0, 5.0]);
    /// assert!(Plane::from_point_normal([0.0; 3], [0.0; 3]).is_err());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn from_point_normal(point: impl Into<Point3<f64>>, normal: impl Into<Vector3<f64>>) -> Result<Self> {
        Self::from_named_point_normal(point.into(), "point", normal.into())
    }

    /// [`Plane::from_point_normal`] whose errors call the point
    /// `point_name`, as the SDK function at hand names it.
    pub(crate) fn from_named_point_normal(
        point: Point3<f64>,
        point_name: &'static str,
        normal: Vector3<f64>,
    ) -> Result<Self> {
        let normal = unit_normal(normal, "plane_normal")?;
        if !point.iter().all(|v| v.is_finite()) {
            return Err(Error::parameter(
                point_name,
                format!("must be finite, got {:?}", point.coords.as_slice()),
            ));
        }
        Ok(Plane {
            normal,
            offset: -normal.dot(&point.coords),
        })
    }

    /// The plane `a x + b y + c z + d = 0`; all four numbers are divided by
    /// `|(a, b, c)|`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `plane_coefficients` when any value
    /// is non-finite or `(a, b, c)` is shorter than [`Plane::MIN_NORMAL_LENGTH`].
    ///
    /// ```
    /// use vitreous::Plane;
    ///
    /// let plane = Plane::from_coefficients([0.0, 3.0, 4.0, 10.0])?;
    /// assert_eq!(plane.coefficients(), [0.0, 0.6, 0.8, 2.0]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn from_coefficients(coefficients: [f64; 4]) -> Result<Self> {
        let [a, b, c, d] = coefficients;
        if !coefficients.iter().all(|v| v.is_finite()) {
            return Err(Error::parameter(
                "plane_coefficients",
                format!("must be finite, got {coefficients:?}"),
            ));
        }
        let length = stable_length(&Vector3::new(a, b, c));
        if length < Plane::MIN_NORMAL_LENGTH {
            return Err(Error::parameter(
                "plane_coefficients",
                format!(
                    "must have a non-zero normal (a, b, c) of length >= {:e}, got {coefficients:?}",
                    Plane::MIN_NORMAL_LENGTH
                ),
            ));
        }
        Ok(Plane {
            normal: Vector3::new(a / length, b / length, c / length),
            offset: d / length,
        })
    }

    /// The unit normal `(a, b, c)`.
    ///
    /// ```
    /// let plane = vitreous::Plane::from_coefficients([2.0, 0.0, 0.0, 1.0])?;
    /// assert_eq!(plane.normal(), nalgebra::Vector3::new(1.0, 0.0, 0.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn normal(&self) -> Vector3<f64> {
        self.normal
    }

    /// The offset `d` of `n · p + d = 0` (minus the distance of the plane from
    /// the origin along the normal).
    ///
    /// ```
    /// let plane = vitreous::Plane::from_coefficients([0.0, 0.0, 1.0, -2.0])?;
    /// assert_eq!(plane.offset(), -2.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn offset(&self) -> f64 {
        self.offset
    }

    /// The normalised coefficients `[a, b, c, d]`.
    ///
    /// ```
    /// let plane = vitreous::Plane::from_coefficients([0.0, 0.0, -4.0, 8.0])?;
    /// assert_eq!(plane.coefficients(), [0.0, 0.0, -1.0, 2.0]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn coefficients(&self) -> [f64; 4] {
        [self.normal.x, self.normal.y, self.normal.z, self.offset]
    }

    /// The same plane with the normal (and so the positive side) reversed.
    ///
    /// ```
    /// let plane = vitreous::Plane::from_coefficients([0.0, 0.0, 1.0, -2.0])?;
    /// assert_eq!(plane.flipped().coefficients(), [-0.0, -0.0, -1.0, 2.0]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn flipped(&self) -> Self {
        Plane {
            normal: -self.normal,
            offset: -self.offset,
        }
    }

    /// Signed distance of `point` from the plane, positive on the side the
    /// normal points to. Computed in f64.
    ///
    /// ```
    /// let plane = vitreous::Plane::from_coefficients([0.0, 0.0, 1.0, 0.0])?;
    /// assert_eq!(plane.signed_distance([1.0, 2.0, -3.0]), -3.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn signed_distance(&self, point: impl Into<Point3<f64>>) -> f64 {
        self.normal.dot(&point.into().coords) + self.offset
    }

    /// The orthogonal projection of `point` onto the plane, in f64.
    ///
    /// ```
    /// let plane = vitreous::Plane::from_coefficients([0.0, 0.0, 1.0, -1.0])?;
    /// assert_eq!(plane.project([4.0, 5.0, 9.0]), nalgebra::Point3::new(4.0, 5.0, 1.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn project(&self, point: impl Into<Point3<f64>>) -> Point3<f64> {
        let point = point.into();
        point - self.normal * self.signed_distance(point)
    }

    /// Signed distance of an f32 point, widened to f64 first (the kernels' form).
    #[inline]
    pub(crate) fn signed_distance_f32(&self, point: &Point3<f32>) -> f64 {
        self.normal.x * f64::from(point.x)
            + self.normal.y * f64::from(point.y)
            + self.normal.z * f64::from(point.z)
            + self.offset
    }

    /// Projection of an f32 point computed in f64 and rounded once to f32.
    #[inline]
    pub(crate) fn project_f32(&self, point: &Point3<f32>) -> [f64; 3] {
        let distance = self.signed_distance_f32(point);
        [
            f64::from(point.x) - self.normal.x * distance,
            f64::from(point.y) - self.normal.y * distance,
            f64::from(point.z) - self.normal.z * distance,
        ]
    }
}

/// The unit vector along `normal`, or an error naming `parameter`.
pub(crate) fn unit_normal(normal: Vector3<f64>, parameter: &'static str) -> Result<Vector3<f64>> {
    if !normal.iter().all(|v| v.is_finite()) {
        return Err(Error::parameter(
            parameter,
            format!("must be finite, got {:?}", normal.as_slice()),
        ));
    }
    let length = stable_length(&normal);
    if length < Plane::MIN_NORMAL_LENGTH {
        return Err(Error::parameter(
            parameter,
            format!(
                "must be a non-zero vector of length >= {:e}, got {:?}",
                Plane::MIN_NORMAL_LENGTH,
                normal.as_slice()
            ),
        ));
    }
    Ok(normal / length)
}

/// Two unit axes square to the unit `normal` and to each other, `normal`
/// crossed with whichever of x and y lies less along it, then `normal`
/// crossed with that: the same pair for the same normal, for drawing or
/// measuring in the plane across it.
pub(crate) fn in_plane_axes(normal: &Vector3<f64>) -> [Vector3<f64>; 2] {
    let helper = if normal.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let first = normal.cross(&helper).normalize();
    [first, normal.cross(&first)]
}

/// Euclidean length that neither overflows for huge nor underflows for tiny
/// components: the vector is scaled by its largest magnitude first.
fn stable_length(v: &Vector3<f64>) -> f64 {
    let scale = v.amax();
    if scale == 0.0 {
        return 0.0;
    }
    (v / scale).norm() * scale
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_and_tiny_coefficients_normalise_without_overflow() {
        let huge = Plane::from_coefficients([1e300, 0.0, 1e300, 1e300]).unwrap();
        let s = std::f64::consts::FRAC_1_SQRT_2;
        approx::assert_relative_eq!(huge.normal(), Vector3::new(s, 0.0, s), epsilon = 1e-15);
        let tiny = Plane::from_coefficients([3e-11, 4e-11, 0.0, 1e-11]).unwrap();
        approx::assert_relative_eq!(tiny.offset(), 0.2, epsilon = 1e-15);
    }

    #[test]
    fn rejects_degenerate_inputs_naming_the_parameter() {
        let messages = [
            Plane::from_coefficients([0.0, 0.0, 1e-13, 1.0]),
            Plane::from_coefficients([f64::NAN, 0.0, 1.0, 1.0]),
            Plane::from_coefficients([0.0, 0.0, 1.0, f64::INFINITY]),
        ]
        .map(|r| r.unwrap_err().to_string());
        assert!(messages.iter().all(|m| m.starts_with("plane_coefficients")));
        let normal = Plane::from_point_normal([0.0; 3], [0.0, f64::NAN, 1.0]).unwrap_err();
        assert!(normal.to_string().starts_with("plane_normal must be finite"));
        let point = Plane::from_point_normal([f64::INFINITY, 0.0, 0.0], [0.0, 0.0, 1.0]);
        assert!(point.unwrap_err().to_string().starts_with("point must be finite"));
    }

    #[test]
    fn point_normal_plane_contains_its_point() {
        let plane = Plane::from_point_normal([1.0, 2.0, 3.0], [1.0, 1.0, 1.0]).unwrap();
        assert!(plane.signed_distance([1.0, 2.0, 3.0]).abs() < 1e-15);
        approx::assert_relative_eq!(plane.normal().norm(), 1.0, epsilon = 1e-15);
    }
}
