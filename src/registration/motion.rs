//! [`Motion`]: what a registration finds, a rigid motion or a rigid motion
//! with a uniform scale, in f64.

use nalgebra::{Isometry3, Matrix3, Matrix4, Point3, Rotation3, Similarity3, Translation3, UnitQuaternion};

use crate::error::{Error, Result};
use crate::transform::AffineTransform;

/// How far `RᵀR` may be from the identity (largest entry) for a matrix to be
/// taken as a rotation, after its uniform scale is divided out: loose
/// enough for matrices written with four decimals, tight enough to reject
/// any shear or non-uniform scale a user would mean.
const ORTHOGONALITY_TOLERANCE: f64 = 1e-4;

/// How far from 1 a matrix's scale may be for it to count as rigid.
const RIGID_SCALE_TOLERANCE: f64 = 1e-6;

/// A registration's transform: `p' = R p + t` ([`Motion::Rigid`]) or
/// `p' = s R p + t` ([`Motion::Scaled`], when scale is estimated or the
/// start had one), in f64. It maps source coordinates into the target's.
///
/// ```
/// use vitreous::Motion;
///
/// let shift = Motion::from_rows([
///     [0.0, -1.0, 0.0, 1.0],
///     [1.0, 0.0, 0.0, 2.0],
///     [0.0, 0.0, 1.0, 3.0],
///     [0.0, 0.0, 0.0, 1.0],
/// ])?;
/// assert!(matches!(shift, Motion::Rigid(_)));
/// let moved = shift.apply([1.0, 0.0, 0.0]);
/// assert!((moved - nalgebra::Point3::new(1.0, 3.0, 3.0)).norm() < 1e-12);
/// assert!(Motion::from_rows([[2.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]).is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// A rotation and a translation.
    Rigid(Isometry3<f64>),
    /// A rotation, a uniform scale (`> 0`) and a translation.
    Scaled(Similarity3<f64>),
}

impl Default for Motion {
    fn default() -> Self {
        Motion::identity()
    }
}

impl Motion {
    /// The identity.
    ///
    /// ```
    /// assert_eq!(vitreous::Motion::identity().rows()[0], [1.0, 0.0, 0.0, 0.0]);
    /// ```
    #[must_use]
    pub fn identity() -> Self {
        Motion::Rigid(Isometry3::identity())
    }

    /// The motion of a 4x4 matrix given row by row, as numpy writes it: a
    /// rotation with an optional uniform scale, and a translation.
    ///
    /// The rotation is the nearest one to the matrix's linear part divided
    /// by its scale (the cube root of its determinant), so matrices printed
    /// with a few decimals are accepted; the motion is rigid when that
    /// scale is within `1e-6` of 1.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `initial_transformation_matrix`
    /// when a value is not finite, the last row is not `[0, 0, 0, 1]`, the
    /// determinant is not positive (a reflection or a flattening), or the
    /// linear part is not a scaled rotation (a shear or a non-uniform
    /// scale, more than `1e-4` from orthogonal).
    ///
    /// ```
    /// let scaled = vitreous::Motion::from_rows([
    ///     [2.0, 0.0, 0.0, 0.0],
    ///     [0.0, 2.0, 0.0, 0.0],
    ///     [0.0, 0.0, 2.0, 0.0],
    ///     [0.0, 0.0, 0.0, 1.0],
    /// ])?;
    /// assert_eq!(scaled.scale(), 2.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn from_rows(rows: [[f64; 4]; 4]) -> Result<Self> {
        Self::from_matrix(&Matrix4::from_fn(|row, column| rows[row][column]))
    }

    /// As [`Motion::from_rows`], from a matrix.
    ///
    /// # Errors
    /// As [`Motion::from_rows`].
    ///
    /// ```
    /// let motion = vitreous::Motion::from_matrix(&nalgebra::Matrix4::identity())?;
    /// assert_eq!(motion, vitreous::Motion::identity());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn from_matrix(matrix: &Matrix4<f64>) -> Result<Self> {
        let invalid = |message: String| Err(Error::parameter("initial_transformation_matrix", message));
        let rows = rows_of(matrix);
        if !matrix.iter().all(|value| value.is_finite()) {
            return invalid(format!("must be finite, got {rows:?}"));
        }
        if rows[3] != [0.0, 0.0, 0.0, 1.0] {
            return invalid(format!("must have a last row of [0, 0, 0, 1], got {rows:?}"));
        }
        let linear: Matrix3<f64> = matrix.fixed_view::<3, 3>(0, 0).into();
        let determinant = linear.determinant();
        if !(determinant > 0.0 && determinant.is_finite()) {
            return invalid(format!(
                "must have a positive determinant (no reflection), got {determinant} in {rows:?}"
            ));
        }
        let scale = determinant.cbrt();
        let rotation = linear / scale;
        let off = (rotation.transpose() * rotation - Matrix3::identity()).amax();
        if off > ORTHOGONALITY_TOLERANCE {
            return invalid(format!(
                "must be a rotation with at most a uniform scale (a rigid motion or a similarity), \
                 but its linear part is {off:e} from orthogonal in {rows:?}"
            ));
        }
        let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&rotation));
        let translation = Translation3::new(matrix[(0, 3)], matrix[(1, 3)], matrix[(2, 3)]);
        let isometry = Isometry3::from_parts(translation, rotation);
        Ok(if (scale - 1.0).abs() <= RIGID_SCALE_TOLERANCE {
            Motion::Rigid(isometry)
        } else {
            Motion::Scaled(Similarity3::from_isometry(isometry, scale))
        })
    }

    /// The motion as a similarity (scale 1 when rigid).
    ///
    /// ```
    /// assert_eq!(vitreous::Motion::identity().similarity().scaling(), 1.0);
    /// ```
    #[must_use]
    pub fn similarity(&self) -> Similarity3<f64> {
        match *self {
            Motion::Rigid(isometry) => Similarity3::from_isometry(isometry, 1.0),
            Motion::Scaled(similarity) => similarity,
        }
    }

    /// The uniform scale: 1 for a rigid motion.
    ///
    /// ```
    /// assert_eq!(vitreous::Motion::identity().scale(), 1.0);
    /// ```
    #[must_use]
    pub fn scale(&self) -> f64 {
        self.similarity().scaling()
    }

    /// The rigid part: the rotation and the translation (of a scaled
    /// motion, `p' = s R p + t` gives `R` and `t`).
    ///
    /// ```
    /// let isometry = vitreous::Motion::identity().isometry();
    /// assert_eq!(isometry, nalgebra::Isometry3::identity());
    /// ```
    #[must_use]
    pub fn isometry(&self) -> Isometry3<f64> {
        match *self {
            Motion::Rigid(isometry) => isometry,
            Motion::Scaled(similarity) => similarity.isometry,
        }
    }

    /// The 4x4 matrix.
    ///
    /// ```
    /// assert_eq!(vitreous::Motion::identity().matrix(), nalgebra::Matrix4::identity());
    /// ```
    #[must_use]
    pub fn matrix(&self) -> Matrix4<f64> {
        self.similarity().to_homogeneous()
    }

    /// The 4x4 matrix row by row, as the SDK returns it.
    ///
    /// ```
    /// assert_eq!(vitreous::Motion::identity().rows()[3], [0.0, 0.0, 0.0, 1.0]);
    /// ```
    #[must_use]
    pub fn rows(&self) -> [[f64; 4]; 4] {
        rows_of(&self.matrix())
    }

    /// `point` moved, in f64.
    ///
    /// ```
    /// let moved = vitreous::Motion::identity().apply([1.0, 2.0, 3.0]);
    /// assert_eq!(moved, nalgebra::Point3::new(1.0, 2.0, 3.0));
    /// ```
    #[must_use]
    pub fn apply(&self, point: impl Into<Point3<f64>>) -> Point3<f64> {
        self.similarity().transform_point(&point.into())
    }

    /// The same motion as an [`AffineTransform`], to move a cloud with
    /// [`crate::PointCloud::transformed`].
    ///
    /// ```
    /// let cloud = vitreous::PointCloud::from(vec![[1.0f32, 2.0, 3.0]]);
    /// let moved = cloud.transformed(&vitreous::Motion::identity().affine())?;
    /// assert_eq!(moved.positions(), cloud.positions());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn affine(&self) -> AffineTransform {
        AffineTransform::from_matrix(self.matrix()).expect("a similarity of positive scale is invertible")
    }

    /// `self` after `first`: the motion that applies `first`, then `self`.
    /// Scaled when either is.
    pub(crate) fn after(&self, first: &Motion) -> Motion {
        match (self, first) {
            (Motion::Rigid(second), Motion::Rigid(first)) => Motion::Rigid(second * first),
            _ => Motion::Scaled(self.similarity() * first.similarity()),
        }
    }
}

/// The rows of `matrix`.
fn rows_of(matrix: &Matrix4<f64>) -> [[f64; 4]; 4] {
    std::array::from_fn(|row| std::array::from_fn(|column| matrix[(row, column)]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_matrix_round_trips_through_its_motion() {
        let rotation = Rotation3::from_euler_angles(0.3, -0.2, 1.1);
        let similarity = Similarity3::from_parts(
            Translation3::new(1e5, -2.0, 0.5),
            UnitQuaternion::from_rotation_matrix(&rotation),
            0.25,
        );
        let motion = Motion::from_matrix(&similarity.to_homogeneous()).unwrap();
        assert!(matches!(motion, Motion::Scaled(_)));
        assert!((motion.matrix() - similarity.to_homogeneous()).amax() < 1e-9);
        let rigid = Motion::from_matrix(&similarity.isometry.to_homogeneous()).unwrap();
        assert!(matches!(rigid, Motion::Rigid(_)));
    }

    #[test]
    fn shears_reflections_and_projections_name_the_parameter() {
        let mut shear = Matrix4::identity();
        shear[(0, 1)] = 0.01;
        let reflection = Matrix4::new_nonuniform_scaling(&nalgebra::Vector3::new(1.0, 1.0, -1.0));
        let mut projective = Matrix4::identity();
        projective[(3, 2)] = 0.5;
        let mut infinite = Matrix4::identity();
        infinite[(0, 3)] = f64::NAN;
        for bad in [shear, reflection, projective, infinite, Matrix4::zeros()] {
            let message = Motion::from_matrix(&bad).unwrap_err().to_string();
            assert!(message.starts_with("initial_transformation_matrix"), "{message}");
        }
    }
}
