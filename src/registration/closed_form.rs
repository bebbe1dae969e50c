//! The steps of ICP, each solved in f64 from one pass's sums: the closed
//! form of Umeyama (1991) for point-to-point (Kabsch's rotation, with a
//! uniform scale on request), and the linearised point-to-plane step of
//! Low (2004), weighted by a robust kernel on request.

use nalgebra::{Matrix3, Matrix6, Rotation3, Similarity3, Translation3, UnitQuaternion, Vector3, Vector6};

use crate::registration::correspondences::Sums;
use crate::registration::plane_icp::RobustKernel;

/// The sums of point-to-point pairs `(p, q)`: count, `Σp`, `Σq`, `Σ q pᵀ`
/// and `Σ |p|²`, all that Umeyama's closed form needs.
#[derive(Default)]
pub(crate) struct PointSums {
    count: usize,
    moved: Vector3<f64>,
    target: Vector3<f64>,
    cross: Matrix3<f64>,
    moved_squared: f64,
}

impl Sums for PointSums {
    fn add(&mut self, moved: Vector3<f64>, target: Vector3<f64>, _at: usize) {
        self.count += 1;
        self.moved += moved;
        self.target += target;
        self.cross += target * moved.transpose();
        self.moved_squared += moved.norm_squared();
    }

    fn merge(&mut self, later: Self) {
        self.count += later.count;
        self.moved += later.moved;
        self.target += later.target;
        self.cross += later.cross;
        self.moved_squared += later.moved_squared;
    }
}

impl PointSums {
    /// The motion `q ≈ s R p + t` of least squared error over the pairs
    /// (scale 1 unless `with_scale`), in the frame the pairs were summed
    /// in; `None` with fewer than 3 pairs or, with scale, pairs whose source
    /// points coincide.
    pub(crate) fn umeyama(&self, with_scale: bool) -> Option<Similarity3<f64>> {
        if self.count < 3 {
            return None;
        }
        let count = self.count as f64;
        let mean_moved = self.moved / count;
        let mean_target = self.target / count;
        let covariance = self.cross / count - mean_target * mean_moved.transpose();
        let svd = covariance.svd(true, true);
        let (u, v_t) = (svd.u?, svd.v_t?);
        let mut signs = Vector3::new(1.0, 1.0, 1.0);
        if u.determinant() * v_t.determinant() < 0.0 {
            signs.z = -1.0;
        }
        let rotation = u * Matrix3::from_diagonal(&signs) * v_t;
        let scale = if with_scale {
            let variance = self.moved_squared / count - mean_moved.norm_squared();
            if variance <= 0.0 {
                return None;
            }
            svd.singular_values.dot(&signs) / variance
        } else {
            1.0
        };
        let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rotation));
        let translation = mean_target - scale * (rotation * mean_moved);
        Some(Similarity3::from_parts(
            Translation3::from(translation),
            rotation,
            scale,
        ))
    }
}

/// The normal equations of the linearised point-to-plane step, each pair
/// weighted by the robust kernel at its residual when one is given.
pub(crate) struct PlaneSums<'a> {
    normals: &'a [Vector3<f32>],
    kernel: Option<(RobustKernel, f64)>,
    normal_matrix: Matrix6<f64>,
    right_side: Vector6<f64>,
}

impl<'a> PlaneSums<'a> {
    /// Empty sums over the target's `normals`, with `kernel` at its scale.
    pub(crate) fn new(normals: &'a [Vector3<f32>], kernel: Option<(RobustKernel, f64)>) -> Self {
        PlaneSums {
            normals,
            kernel,
            normal_matrix: Matrix6::zeros(),
            right_side: Vector6::zeros(),
        }
    }

    /// The motion minimising `Σ w ((R p + t - q) · n)²` to first order in
    /// the rotation angles, `R = Rz(γ) Ry(β) Rx(α)` as Open3D composes it,
    /// in the frame the pairs were summed in, by Cholesky's factorisation of
    /// the normal equations. When they are singular, directions the pairs
    /// leave free (a flat target's slide within its plane) are left
    /// unmoved: the least-norm solution, singular values below `1e-12` of
    /// the largest taken as zero.
    pub(crate) fn linearised_step(&self) -> Option<Similarity3<f64>> {
        let x = match self.normal_matrix.cholesky() {
            Some(cholesky) => cholesky.solve(&self.right_side),
            None => {
                let svd = self.normal_matrix.svd(true, true);
                let largest = svd.singular_values.max();
                if !(largest > 0.0 && largest.is_finite()) {
                    return None;
                }
                svd.solve(&self.right_side, largest * 1e-12).ok()?
            }
        };
        let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_euler_angles(x[0], x[1], x[2]));
        Some(Similarity3::from_parts(
            Translation3::new(x[3], x[4], x[5]),
            rotation,
            1.0,
        ))
    }
}

impl Sums for PlaneSums<'_> {
    fn add(&mut self, moved: Vector3<f64>, target: Vector3<f64>, at: usize) {
        let normal = self.normals[at].cast::<f64>();
        let residual = (moved - target).dot(&normal);
        let weight = self
            .kernel
            .map_or(1.0, |(kernel, scale)| kernel.weight(residual, scale));
        if weight == 0.0 {
            return;
        }
        let arm = moved.cross(&normal);
        let row = Vector6::new(arm.x, arm.y, arm.z, normal.x, normal.y, normal.z);
        self.normal_matrix += weight * row * row.transpose();
        self.right_side -= weight * residual * row;
    }

    fn merge(&mut self, later: Self) {
        self.normal_matrix += later.normal_matrix;
        self.right_side += later.right_side;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn summed(pairs: &[(Vector3<f64>, Vector3<f64>)]) -> PointSums {
        let mut sums = PointSums::default();
        for &(moved, target) in pairs {
            sums.add(moved, target, 0);
        }
        sums
    }

    #[test]
    fn umeyama_recovers_a_similarity_exactly() {
        let truth = Similarity3::from_parts(
            Translation3::new(0.3, -1.0, 2.0),
            UnitQuaternion::from_euler_angles(0.4, -0.7, 2.9),
            1.7,
        );
        let points = [
            [0.0, 0.0, 0.0],
            [1.0, 0.2, 0.0],
            [0.1, 1.0, 0.3],
            [0.5, 0.4, 1.2],
            [-0.3, 0.8, -0.6],
        ];
        let pairs: Vec<_> = points
            .iter()
            .map(|&p| {
                let p = Vector3::from(p);
                (p, truth.transform_vector(&p) + truth.isometry.translation.vector)
            })
            .collect();
        let found = summed(&pairs).umeyama(true).unwrap();
        assert!((found.to_homogeneous() - truth.to_homogeneous()).amax() < 1e-9);
        let rigid = summed(&pairs).umeyama(false).unwrap();
        assert_eq!(rigid.scaling(), 1.0);
        assert!(rigid.isometry.rotation.angle_to(&truth.isometry.rotation) < 1e-9);
    }

    #[test]
    fn a_reflection_is_never_returned_and_two_pairs_are_too_few() {
        let mirror = |p: [f64; 3]| (Vector3::from(p), Vector3::new(p[0], p[1], -p[2]));
        let pairs: Vec<_> = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 1.0, 1.0]]
            .map(mirror)
            .into();
        let found = summed(&pairs).umeyama(false).unwrap();
        assert!(
            (found
                .isometry
                .rotation
                .to_rotation_matrix()
                .matrix()
                .determinant()
                - 1.0)
                .abs()
                < 1e-12
        );
        assert!(summed(&pairs[..2]).umeyama(false).is_none());
    }
}
