//! Least-squares plane fits in f64: two passes (centroid, then the covariance
//! about it), summed per work unit in a fixed order.

use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};

use crate::cloud::mean_of;
use crate::kernel::parallel;
use crate::plane::Plane;

/// Points whose spread across the plane's second direction is below this
/// fraction of the first are collinear: no plane is defined.
const MIN_SPREAD_RATIO: f64 = 1e-12;

/// The least-squares plane through `points` (indices into `positions`), or
/// `None` when they do not define one (fewer than three, all coincident or
/// collinear).
pub(crate) fn fit_plane(positions: &[Point3<f32>], points: &[usize]) -> Option<Plane> {
    if points.len() < 3 {
        return None;
    }
    let centroid = mean_of(points, |&i| positions[i].coords.cast::<f64>());
    let moments = parallel::map_chunks(points, |_, chunk| {
        chunk
            .iter()
            .map(|&i| {
                let d = positions[i].coords.cast::<f64>() - centroid;
                d * d.transpose()
            })
            .sum::<Matrix3<f64>>()
    });
    let covariance = moments.iter().sum::<Matrix3<f64>>();
    plane_from_moments(centroid, covariance)
}

/// The plane through `centroid` whose normal is the covariance's direction of
/// least spread, or `None` when the spread is degenerate.
fn plane_from_moments(centroid: Vector3<f64>, covariance: Matrix3<f64>) -> Option<Plane> {
    if !covariance.iter().all(|v| v.is_finite()) {
        return None;
    }
    let eigen = SymmetricEigen::new(covariance);
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
    let [_, middle, most] = order.map(|k| eigen.eigenvalues[k]);
    if most <= 0.0 || middle <= MIN_SPREAD_RATIO * most {
        return None;
    }
    let normal: Vector3<f64> = eigen.eigenvectors.column(order[0]).into_owned();
    Plane::from_point_normal(Point3::from(centroid), normal).ok()
}

/// The plane through three points, or `None` when they are (nearly) collinear.
pub(crate) fn plane_through(a: &Point3<f32>, b: &Point3<f32>, c: &Point3<f32>) -> Option<Plane> {
    let [a, b, c] = [a, b, c].map(|p| p.coords.cast::<f64>());
    let (ab, ac) = (b - a, c - a);
    let normal = ab.cross(&ac);
    let scale = ab.norm() * ac.norm();
    if normal.norm().is_nan() || normal.norm() <= 1e-9 * scale {
        return None;
    }
    Plane::from_point_normal(Point3::from(a), normal).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fits_a_tilted_plane_far_from_the_origin() {
        let positions: Vec<Point3<f32>> = (0..400)
            .map(|i| {
                let (u, v) = ((i % 20) as f64, (i / 20) as f64);
                Point3::new(1.0e5 + u, 2.0e5 + v, 3.0e5 + 0.5 * u - 0.25 * v).cast::<f32>()
            })
            .collect();
        let all: Vec<usize> = (0..positions.len()).collect();
        let plane = fit_plane(&positions, &all).unwrap();
        let expected = Vector3::new(-0.5, 0.25, 1.0).normalize();
        assert!(
            plane.normal().dot(&expected).abs() > 1.0 - 1e-9,
            "{:?}",
            plane.normal()
        );
    }

    #[test]
    fn degenerate_samples_define_no_plane() {
        let line: Vec<Point3<f32>> = (0..10)
            .map(|i| Point3::new(i as f32, 2.0 * i as f32, 0.0))
            .collect();
        assert!(fit_plane(&line, &(0..10).collect::<Vec<_>>()).is_none());
        assert!(plane_through(&line[0], &line[1], &line[2]).is_none());
        assert!(plane_through(&line[0], &line[0], &line[3]).is_none());
        let same = vec![Point3::new(1.0f32, 1.0, 1.0); 5];
        assert!(fit_plane(&same, &[0, 1, 2, 3, 4]).is_none());
    }
}
