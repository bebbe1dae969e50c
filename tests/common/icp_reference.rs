//! ICP written out plainly, point by point and in source order: a brute-force
//! nearest target point (measured as the crate's neighbour search measures,
//! f32 between coordinates centred on the target's f64 centroid, ties by
//! index), Umeyama's closed form and the linearised point-to-plane step in
//! f64, and the same stopping rule. The crate's registration must agree with
//! it to rounding.

use nalgebra::{
    Matrix3, Matrix6, Point3, Rotation3, Similarity3, Translation3, UnitQuaternion, Vector3, Vector6,
};
use vitreous::RobustKernel;

/// What the reference finds.
pub struct ReferenceFit {
    pub motion: Similarity3<f64>,
    pub correspondences: usize,
    pub rmse: f64,
    pub iterations: usize,
    /// Whether every step had one answer: pairs spanning a plane at least
    /// for point-to-point (else the rotation about their line is free and
    /// rounding picks it), a non-singular system for point-to-plane.
    pub well_posed: bool,
}

/// The step kind.
pub enum Objective<'a> {
    Point {
        with_scale: bool,
    },
    Plane {
        normals: &'a [Vector3<f32>],
        kernel: Option<(RobustKernel, f64)>,
    },
}

fn centroid(points: &[Point3<f32>]) -> Vector3<f64> {
    points
        .iter()
        .map(|p| p.coords.cast::<f64>())
        .sum::<Vector3<f64>>()
        / points.len() as f64
}

/// The pairs `(source index, target index)` of `source` moved by `motion`.
fn pairs(
    target: &[Point3<f32>],
    source: &[Point3<f32>],
    motion: &Similarity3<f64>,
    distance: f64,
) -> Vec<(usize, usize)> {
    let centre = centroid(target);
    let centred = |p: Vector3<f64>| (p - centre).cast::<f32>();
    let grid: Vec<Vector3<f32>> = target.iter().map(|p| centred(p.coords.cast())).collect();
    let mut found = Vec::new();
    for (index, point) in source.iter().enumerate() {
        let query = centred(motion.transform_point(&point.cast::<f64>()).coords);
        let mut best = (f32::INFINITY, usize::MAX);
        for (at, t) in grid.iter().enumerate() {
            let [dx, dy, dz] = [t.x - query.x, t.y - query.y, t.z - query.z];
            let squared = (dx * dx + dy * dy) + dz * dz;
            if squared < best.0 {
                best = (squared, at);
            }
        }
        if f64::from(best.0) <= distance * distance {
            found.push((index, best.1));
        }
    }
    found
}

fn umeyama(
    moved: &[Vector3<f64>],
    paired: &[Vector3<f64>],
    with_scale: bool,
) -> Option<(Similarity3<f64>, bool)> {
    let n = moved.len() as f64;
    if moved.len() < 3 {
        return None;
    }
    let mean_p = moved.iter().sum::<Vector3<f64>>() / n;
    let mean_q = paired.iter().sum::<Vector3<f64>>() / n;
    let mut covariance = Matrix3::zeros();
    let mut variance = 0.0;
    for (p, q) in moved.iter().zip(paired) {
        covariance += (q - mean_q) * (p - mean_p).transpose();
        variance += (p - mean_p).norm_squared();
    }
    covariance /= n;
    variance /= n;
    let svd = covariance.svd(true, true);
    let mut sorted = svd.singular_values;
    sorted.as_mut_slice().sort_by(|a, b| b.total_cmp(a));
    let well_posed = sorted[1] > 1e-6 * sorted[0];
    let (u, v_t) = (svd.u?, svd.v_t?);
    let mut signs = Vector3::new(1.0, 1.0, 1.0);
    if u.determinant() * v_t.determinant() < 0.0 {
        signs.z = -1.0;
    }
    let rotation = u * Matrix3::from_diagonal(&signs) * v_t;
    let scale = if with_scale {
        svd.singular_values.dot(&signs) / variance
    } else {
        1.0
    };
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rotation));
    let motion = Similarity3::from_parts((mean_q - scale * (rotation * mean_p)).into(), rotation, scale);
    Some((motion, well_posed))
}

fn plane_step(
    moved: &[Vector3<f64>],
    paired: &[Vector3<f64>],
    normals: &[Vector3<f64>],
    kernel: Option<(RobustKernel, f64)>,
) -> Option<(Similarity3<f64>, bool)> {
    let mut a = Matrix6::zeros();
    let mut b = Vector6::zeros();
    for ((p, q), n) in moved.iter().zip(paired).zip(normals) {
        let r = (p - q).dot(n);
        let w = kernel.map_or(1.0, |(kernel, scale)| kernel.weight(r, scale));
        let arm = p.cross(n);
        let row = Vector6::new(arm.x, arm.y, arm.z, n.x, n.y, n.z);
        a += w * row * row.transpose();
        b -= w * r * row;
    }
    let well_posed = a.cholesky().is_some();
    let x = match a.cholesky() {
        Some(cholesky) => cholesky.solve(&b),
        None => {
            let svd = a.svd(true, true);
            let largest = svd.singular_values.max();
            if largest.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                return None;
            }
            svd.solve(&b, largest * 1e-12).ok()?
        }
    };
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_euler_angles(x[0], x[1], x[2]));
    let motion = Similarity3::from_parts(Translation3::new(x[3], x[4], x[5]), rotation, 1.0);
    Some((motion, well_posed))
}

/// ICP of `source` onto `target` from `start`, as the crate defines it.
pub fn icp(
    target: &[Point3<f32>],
    source: &[Point3<f32>],
    start: Similarity3<f64>,
    distance: f64,
    max_iterations: usize,
    objective: &Objective<'_>,
) -> ReferenceFit {
    let origin = centroid(target);
    let min_pairs = match objective {
        Objective::Point { .. } => 3,
        Objective::Plane { .. } => 6,
    };
    let measure = |motion: &Similarity3<f64>| {
        let found = pairs(target, source, motion, distance);
        let squared: f64 = found
            .iter()
            .map(|&(s, t)| {
                (motion.transform_point(&source[s].cast::<f64>()) - target[t].cast::<f64>()).norm_squared()
            })
            .sum();
        let rmse = if found.is_empty() {
            0.0
        } else {
            (squared / found.len() as f64).sqrt()
        };
        (found, rmse)
    };
    let mut motion = start;
    let (mut found, mut rmse) = measure(&motion);
    let mut iterations = 0;
    let mut well_posed = true;
    while iterations < max_iterations {
        let moved: Vec<_> = found
            .iter()
            .map(|&(s, _)| motion.transform_point(&source[s].cast::<f64>()).coords - origin)
            .collect();
        let paired: Vec<_> = found
            .iter()
            .map(|&(_, t)| target[t].coords.cast::<f64>() - origin)
            .collect();
        let step = match objective {
            Objective::Point { with_scale } => umeyama(&moved, &paired, *with_scale),
            Objective::Plane { normals, kernel } => {
                let normals: Vec<_> = found.iter().map(|&(_, t)| normals[t].cast::<f64>()).collect();
                plane_step(&moved, &paired, &normals, *kernel)
            }
        };
        let Some((step, posed)) = step else { break };
        well_posed &= posed;
        let to_frame = Similarity3::from_parts((-origin).into(), UnitQuaternion::identity(), 1.0);
        motion = to_frame.inverse() * step * to_frame * motion;
        let (next, next_rmse) = measure(&motion);
        iterations += 1;
        let settled = next.len() == found.len() && (next_rmse - rmse).abs() <= 1e-9 * distance;
        found = next;
        rmse = next_rmse;
        if settled || found.len() < min_pairs {
            break;
        }
    }
    ReferenceFit {
        motion,
        correspondences: found.len(),
        rmse,
        iterations,
        well_posed,
    }
}
