//! [`AffineTransform`]: a checked 4x4 affine matrix, with the inverse
//! transpose of its linear part that normals are carried by.

use nalgebra::{Matrix3, Matrix4, Point3, Vector3};

use crate::error::{Error, Result};

/// An invertible affine transform `p' = L p + t` in f64: a 4x4 matrix whose
/// last row is `[0, 0, 0, 1]` and whose linear part `L` is invertible.
///
/// "Invertible" is judged relative to the matrix's own scale: `L`'s
/// smallest singular value must exceed `1e-12` times its largest (a
/// condition number below `1e12`), so a transform in millimetres and the same
/// one in kilometres are both accepted, where the SDK's absolute `det ≈ 0`
/// test rejects small scales, and a matrix that all but flattens one
/// direction is rejected whatever its scale.
///
/// ```
/// use vitreous::AffineTransform;
///
/// let shift = AffineTransform::from_rows([
///     [1.0, 0.0, 0.0, 10.0],
///     [0.0, 1.0, 0.0, 0.0],
///     [0.0, 0.0, 1.0, 0.0],
///     [0.0, 0.0, 0.0, 1.0],
/// ])?;
/// assert_eq!(shift.apply([1.0, 2.0, 3.0]), nalgebra::Point3::new(11.0, 2.0, 3.0));
/// assert!(AffineTransform::from_rows([[0.0; 4]; 4]).is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AffineTransform {
    matrix: Matrix4<f64>,
    normal_matrix: Matrix3<f64>,
    /// The top three rows of `matrix`, as the kernels read them.
    rows: [[f64; 4]; 3],
    /// The rows of `normal_matrix`.
    normal_rows: [[f64; 3]; 3],
}

impl AffineTransform {
    /// The smallest ratio of `L`'s smallest to largest singular value
    /// accepted as invertible.
    ///
    /// ```
    /// use vitreous::AffineTransform;
    ///
    /// let flat = nalgebra::Matrix4::new_nonuniform_scaling(&nalgebra::Vector3::new(1.0, 1.0, 1e-13));
    /// assert!(AffineTransform::from_matrix(flat).is_err());
    /// assert!(AffineTransform::MIN_SINGULAR_RATIO > 0.0);
    /// ```
    pub const MIN_SINGULAR_RATIO: f64 = 1e-12;

    /// The identity.
    ///
    /// ```
    /// let identity = vitreous::AffineTransform::identity();
    /// assert_eq!(identity.apply([1.0, 2.0, 3.0]), nalgebra::Point3::new(1.0, 2.0, 3.0));
    /// ```
    #[must_use]
    pub fn identity() -> Self {
        Self::of_parts(Matrix4::identity(), Matrix3::identity())
    }

    /// The transform of `matrix`, whose linear part's inverse transpose is
    /// `normal_matrix`.
    fn of_parts(matrix: Matrix4<f64>, normal_matrix: Matrix3<f64>) -> Self {
        AffineTransform {
            matrix,
            normal_matrix,
            rows: std::array::from_fn(|row| std::array::from_fn(|column| matrix[(row, column)])),
            normal_rows: std::array::from_fn(|row| {
                std::array::from_fn(|column| normal_matrix[(row, column)])
            }),
        }
    }

    /// The transform of a 4x4 matrix given row by row, as numpy writes it.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `transformation_matrix` when a value
    /// is not finite, the last row is not `[0, 0, 0, 1]` (a projective
    /// matrix), or the linear part is not invertible.
    ///
    /// ```
    /// use vitreous::AffineTransform;
    ///
    /// let projective = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.5, 1.0]];
    /// let error = AffineTransform::from_rows(projective).unwrap_err().to_string();
    /// assert!(error.starts_with("transformation_matrix"));
    /// ```
    pub fn from_rows(rows: [[f64; 4]; 4]) -> Result<Self> {
        Self::from_matrix(Matrix4::from_fn(|row, column| rows[row][column]))
    }

    /// The transform of a 4x4 matrix.
    ///
    /// # Errors
    /// As [`AffineTransform::from_rows`].
    ///
    /// ```
    /// use nalgebra::{Matrix4, Vector3};
    ///
    /// let doubled = vitreous::AffineTransform::from_matrix(Matrix4::new_scaling(2.0))?;
    /// assert_eq!(doubled.apply([1.0, 0.0, 0.0]).x, 2.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn from_matrix(matrix: Matrix4<f64>) -> Result<Self> {
        let invalid = |message: String| Err(Error::parameter("transformation_matrix", message));
        if !matrix.iter().all(|value| value.is_finite()) {
            return invalid(format!("must be finite, got {:?}", rows_of(&matrix)));
        }
        let last_row = [matrix[(3, 0)], matrix[(3, 1)], matrix[(3, 2)], matrix[(3, 3)]];
        if last_row != [0.0, 0.0, 0.0, 1.0] {
            return invalid(format!(
                "must be affine, with a last row of [0, 0, 0, 1], got {last_row:?}"
            ));
        }
        let linear: Matrix3<f64> = matrix.fixed_view::<3, 3>(0, 0).into();
        let singular = linear.singular_values();
        let (smallest, largest) = (singular.min(), singular.max());
        match linear.try_inverse() {
            Some(inverse) if smallest > Self::MIN_SINGULAR_RATIO * largest => {
                Ok(Self::of_parts(matrix, inverse.transpose()))
            }
            _ => invalid(format!(
                "must have an invertible linear part, got singular values from {smallest:e} to {largest:e}"
            )),
        }
    }

    /// The 4x4 matrix.
    ///
    /// ```
    /// let identity = vitreous::AffineTransform::identity();
    /// assert_eq!(identity.matrix(), nalgebra::Matrix4::identity());
    /// ```
    #[must_use]
    pub fn matrix(&self) -> Matrix4<f64> {
        self.matrix
    }

    /// The 4x4 matrix row by row.
    ///
    /// ```
    /// let rows = vitreous::AffineTransform::identity().rows();
    /// assert_eq!(rows[3], [0.0, 0.0, 0.0, 1.0]);
    /// ```
    #[must_use]
    pub fn rows(&self) -> [[f64; 4]; 4] {
        rows_of(&self.matrix)
    }

    /// The inverse transform.
    ///
    /// ```
    /// use vitreous::AffineTransform;
    ///
    /// let t = AffineTransform::from_rows([[0.0, -2.0, 0.0, 1.0], [2.0, 0.0, 0.0, 2.0], [0.0, 0.0, 2.0, 3.0], [0.0, 0.0, 0.0, 1.0]])?;
    /// let back = t.inverse().apply(t.apply([0.5, -1.0, 4.0]));
    /// assert!((back - nalgebra::Point3::new(0.5, -1.0, 4.0)).norm() < 1e-12);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn inverse(&self) -> Self {
        let linear: Matrix3<f64> = self.matrix.fixed_view::<3, 3>(0, 0).into();
        let inverse = self.normal_matrix.transpose();
        let translation: Vector3<f64> = self.matrix.fixed_view::<3, 1>(0, 3).into();
        let mut matrix = Matrix4::identity();
        matrix.fixed_view_mut::<3, 3>(0, 0).copy_from(&inverse);
        matrix
            .fixed_view_mut::<3, 1>(0, 3)
            .copy_from(&(-(inverse * translation)));
        Self::of_parts(matrix, linear.transpose())
    }

    /// The image of `point`, in f64.
    ///
    /// ```
    /// let t = vitreous::AffineTransform::from_matrix(nalgebra::Matrix4::new_scaling(3.0))?;
    /// assert_eq!(t.apply([1.0, 1.0, 1.0]), nalgebra::Point3::new(3.0, 3.0, 3.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn apply(&self, point: impl Into<Point3<f64>>) -> Point3<f64> {
        let point = point.into();
        Point3::from(self.map([point.x, point.y, point.z]))
    }

    /// `L p + t`, each coordinate summed in the order `((l0 x + l1 y) + l2
    /// z) + t`: the one formula of the cloud kernels and [`AffineTransform::apply`].
    #[inline(always)]
    pub(crate) fn map(&self, [x, y, z]: [f64; 3]) -> [f64; 3] {
        self.rows.map(|[a, b, c, t]| ((a * x + b * y) + c * z) + t)
    }

    /// The image of a surface normal: by the inverse transpose of the linear
    /// part, so that it stays perpendicular to the transformed surface under
    /// scaling and shear, then made unit length again (a zero normal stays
    /// zero).
    ///
    /// ```
    /// use nalgebra::{Matrix4, Vector3};
    ///
    /// let squash = vitreous::AffineTransform::from_matrix(Matrix4::new_nonuniform_scaling(&Vector3::new(1.0, 1.0, 0.5)))?;
    /// let n = squash.apply_to_normal(Vector3::new(0.0, 1.0, 1.0).normalize());
    /// assert!((n - Vector3::new(0.0, 1.0, 2.0).normalize()).norm() < 1e-12);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn apply_to_normal(&self, normal: Vector3<f64>) -> Vector3<f64> {
        Vector3::from(self.map_normal([normal.x, normal.y, normal.z]))
    }

    /// [`AffineTransform::apply_to_normal`] on plain coordinates.
    #[inline(always)]
    pub(crate) fn map_normal(&self, [x, y, z]: [f64; 3]) -> [f64; 3] {
        let mapped = self.normal_rows.map(|[a, b, c]| (a * x + b * y) + c * z);
        let length = ((mapped[0] * mapped[0] + mapped[1] * mapped[1]) + mapped[2] * mapped[2]).sqrt();
        if length > 0.0 {
            mapped.map(|value| value / length)
        } else {
            mapped
        }
    }
}

/// The rows of `matrix`.
fn rows_of(matrix: &Matrix4<f64>) -> [[f64; 4]; 4] {
    std::array::from_fn(|row| std::array::from_fn(|column| matrix[(row, column)]))
}
