//! The rotation between two sets of translation-free vectors under
//! truncated least squares, by graduated non-convexity (Yang, Antonante,
//! Tzoumas and Carlone 2020): TEASER++'s rotation step.

use nalgebra::{Matrix3, Rotation3, Vector3};

/// How the rotation is graduated, with TEASER++'s names.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Graduation {
    /// The largest residual of an inlier.
    pub(crate) noise_bound: f64,
    /// The factor by which the surrogate's `mu` grows each step (`> 1`).
    pub(crate) gnc_factor: f64,
    pub(crate) max_iterations: usize,
    /// A change of cost below this ends the steps.
    pub(crate) cost_threshold: f64,
}

/// The rotation `R` of least weighted `sum w |target - R source|^2` (Kabsch,
/// no reflection); the identity when the weights leave nothing to fit.
pub(crate) fn weighted_rotation(
    source: &[Vector3<f64>],
    target: &[Vector3<f64>],
    weights: &[f64],
) -> Rotation3<f64> {
    let mut covariance = Matrix3::zeros();
    for ((s, t), &w) in source.iter().zip(target).zip(weights) {
        covariance += w * t * s.transpose();
    }
    let svd = covariance.svd(true, true);
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return Rotation3::identity();
    };
    let flip = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, (u * v_t).determinant().signum()));
    Rotation3::from_matrix_unchecked(u * flip * v_t)
}

/// The rotation taking `source` onto `target` with the truncated cost
/// `sum min(|target - R source|^2, noise_bound^2)`, and which pairs are
/// inliers of it (residual within the bound).
///
/// The steps of TEASER++'s GNC-TLS: weights all 1; at each step the
/// weighted rotation, then the closed-form weights of the surrogate with
/// parameter `mu` (started from the largest residual, so the first
/// surrogate is convex, and multiplied by `gnc_factor` each step), until
/// `max_iterations` steps or the weighted cost changes by less than
/// `cost_threshold`. When every residual is already within the bound's
/// half, the least-squares rotation is the answer.
pub(crate) fn truncated_rotation(
    source: &[Vector3<f64>],
    target: &[Vector3<f64>],
    graduation: &Graduation,
) -> (Rotation3<f64>, Vec<bool>) {
    let bound_squared = graduation.noise_bound * graduation.noise_bound;
    let residuals = |rotation: &Rotation3<f64>| -> Vec<f64> {
        source
            .iter()
            .zip(target)
            .map(|(s, t)| (t - rotation * s).norm_squared())
            .collect()
    };
    let mut weights = vec![1.0; source.len()];
    let mut rotation = weighted_rotation(source, target, &weights);
    let largest = residuals(&rotation).into_iter().fold(0.0, f64::max);
    let mut mu = 1.0 / (2.0 * largest / bound_squared - 1.0);
    if mu > 0.0 {
        let mut previous_cost = f64::INFINITY;
        for step in 0..graduation.max_iterations {
            if step > 0 {
                rotation = weighted_rotation(source, target, &weights);
            }
            let squared = residuals(&rotation);
            let upper = (mu + 1.0) / mu * bound_squared;
            let lower = mu / (mu + 1.0) * bound_squared;
            let mut cost = 0.0;
            for (weight, &r2) in weights.iter_mut().zip(&squared) {
                cost += *weight * r2;
                *weight = if r2 >= upper {
                    0.0
                } else if r2 <= lower {
                    1.0
                } else {
                    (bound_squared * mu * (mu + 1.0) / r2).sqrt() - mu
                };
            }
            mu *= graduation.gnc_factor;
            let change = (cost - previous_cost).abs();
            previous_cost = cost;
            if change < graduation.cost_threshold {
                break;
            }
        }
        rotation = weighted_rotation(source, target, &weights);
    }
    let inliers = residuals(&rotation)
        .into_iter()
        .map(|r2| r2 <= bound_squared)
        .collect();
    (rotation, inliers)
}

#[cfg(test)]
mod tests {
    use super::{Graduation, truncated_rotation};
    use nalgebra::{Rotation3, Vector3};

    #[test]
    fn gross_outliers_do_not_move_the_rotation() {
        let truth = Rotation3::from_euler_angles(0.4, -0.9, 2.0);
        let mut source = Vec::new();
        let mut target = Vec::new();
        for i in 0..60 {
            let s = Vector3::new(
                (i as f64 * 0.7).sin(),
                (i as f64 * 1.3).cos(),
                (i as f64 * 0.37).sin(),
            );
            source.push(s);
            // Every third pair points anywhere.
            target.push(if i % 3 == 0 {
                Vector3::new(s.z, -s.x, 2.0 * s.y)
            } else {
                truth * s
            });
        }
        let graduation = Graduation {
            noise_bound: 0.01,
            gnc_factor: 1.4,
            max_iterations: 100,
            cost_threshold: 1e-12,
        };
        let (rotation, inliers) = truncated_rotation(&source, &target, &graduation);
        // The angle of a near-identity rotation resolves only to 1e-8.
        assert!((rotation.matrix() - truth.matrix()).norm() < 1e-12);
        for (i, inlier) in inliers.into_iter().enumerate() {
            assert_eq!(inlier, i % 3 != 0, "pair {i}");
        }
    }
}
