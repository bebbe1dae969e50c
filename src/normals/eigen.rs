//! The smallest eigenvector of a 3 x 3 covariance, in closed form.
//!
//! A normal per point of a million-point cloud rules out an iterative
//! solver. The eigenvalues come from the trigonometric solution of the
//! characteristic cubic (Smith 1961) on the matrix scaled to unit size and
//! shifted by its mean eigenvalue, which keeps the cubic well conditioned;
//! the eigenvector of the smallest is the longest cross product of two rows
//! of `A - lambda I` (its rows span the plane the eigenvector is normal
//! to), after the smallest eigenvalue is refined by Rayleigh quotients. In
//! f64 the direction is good to about `1e-16 / gap`, the gap being the
//! distance between the two smallest eigenvalues relative to the largest,
//! far inside what a surface normal needs.

use nalgebra::{Matrix3, Vector3};

/// Two smallest eigenvalues closer than this, relative to the largest,
/// leave the normal undetermined (points along a line, or one point).
const MIN_GAP: f64 = 1e-12;

/// The smallest eigenvalue's unit eigenvector of the symmetric `matrix` and
/// the eigenvalues in ascending order, or `None` when the smallest
/// eigenvalue is not separated from the middle one (every direction
/// across a line is as good as another) or the matrix is zero.
pub(crate) fn smallest_eigenvector(matrix: &Matrix3<f64>) -> Option<(Vector3<f64>, [f64; 3])> {
    let size = matrix.amax();
    if size == 0.0 || !size.is_finite() {
        return None;
    }
    let scaled = matrix / size;
    let mean = scaled.trace() / 3.0;
    let shifted = scaled - Matrix3::identity() * mean;
    let spread = (shifted.norm_squared() / 6.0).sqrt();
    if spread == 0.0 {
        return None;
    }
    let half_determinant = ((shifted / spread).determinant() / 2.0).clamp(-1.0, 1.0);
    let angle = half_determinant.acos() / 3.0;
    let largest = mean + 2.0 * spread * angle.cos();
    let mut smallest = mean + 2.0 * spread * (angle + 2.0 * std::f64::consts::FRAC_PI_3).cos();
    // Near two equal smallest eigenvalues the arc cosine leaves the smallest
    // off by about the square root of the roundoff; two Rayleigh quotients
    // of its eigenvector bring it back to the roundoff (each squares the
    // vector's error, the largest eigenvalue is good to second order).
    for _ in 0..2 {
        let Some(vector) = eigenvector_of(&scaled, smallest) else {
            break;
        };
        smallest = vector.dot(&(scaled * vector));
    }
    let middle = 3.0 * mean - largest - smallest;
    if middle - smallest <= MIN_GAP * largest.abs() {
        return None;
    }
    let vector = eigenvector_of(&scaled, smallest)?;
    let values = [smallest, middle, largest].map(|value| value * size);
    Some((vector, values))
}

/// The unit eigenvector of `matrix` for its simple eigenvalue near `value`:
/// the longest cross product of two rows of `matrix - value I`, or `None`
/// when they are all zero (a repeated eigenvalue).
fn eigenvector_of(matrix: &Matrix3<f64>, value: f64) -> Option<Vector3<f64>> {
    let reduced = matrix - Matrix3::identity() * value;
    let rows = [0, 1, 2].map(|row| reduced.row(row).transpose());
    let longest = [
        rows[0].cross(&rows[1]),
        rows[0].cross(&rows[2]),
        rows[1].cross(&rows[2]),
    ]
    .into_iter()
    .max_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared()))?;
    let length = longest.norm();
    (length > 0.0).then(|| longest / length)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, SymmetricEigen};
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn agrees_with_an_iterative_solver(
            axis in prop::array::uniform3(-1.0f64..1.0),
            angle in 0.0f64..3.0,
            values in prop::array::uniform3(0.0f64..100.0),
        ) {
            let rotation = Rotation3::new(Vector3::from(axis) * angle);
            let matrix = rotation.matrix() * Matrix3::from_diagonal(&Vector3::from(values)) * rotation.matrix().transpose();
            let reference = SymmetricEigen::new(matrix);
            let mut order = [0, 1, 2];
            order.sort_by(|&a, &b| reference.eigenvalues[a].total_cmp(&reference.eigenvalues[b]));
            let ascending = order.map(|i| reference.eigenvalues[i]);
            let gap = (ascending[1] - ascending[0]) / ascending[2];
            prop_assume!(gap > 1e-6);
            let (vector, found) = smallest_eigenvector(&matrix).expect("separated eigenvalues");
            let expected = reference.eigenvectors.column(order[0]).into_owned();
            prop_assert!((vector.norm() - 1.0).abs() < 1e-12);
            let angle = vector.cross(&expected).norm().atan2(vector.dot(&expected).abs());
            prop_assert!(angle <= 1e-12 / gap, "{vector} vs {expected}: {angle} rad");
            for (got, want) in found.iter().zip(ascending) {
                prop_assert!((got - want).abs() <= 1e-9 * ascending[2]);
            }
        }
    }

    #[test]
    fn a_line_or_a_point_has_no_normal() {
        let line = Vector3::new(1.0, 2.0, 3.0);
        assert!(smallest_eigenvector(&(line * line.transpose())).is_none());
        assert!(smallest_eigenvector(&Matrix3::zeros()).is_none());
        let along_x = Matrix3::from_diagonal(&Vector3::new(0.7, 0.0, 0.0));
        assert!(
            smallest_eigenvector(&along_x).is_none(),
            "{:?}",
            smallest_eigenvector(&along_x)
        );
        assert!(smallest_eigenvector(&Matrix3::identity()).is_none());
    }

    #[test]
    fn a_plane_has_its_normal() {
        let matrix = Matrix3::from_diagonal(&Vector3::new(4.0, 1e-3, 9.0));
        let (normal, values) = smallest_eigenvector(&matrix).unwrap();
        assert!((normal.y.abs() - 1.0).abs() < 1e-12);
        assert!((values[0] - 1e-3).abs() < 1e-12 && (values[2] - 9.0).abs() < 1e-12);
    }
}
