//! Fast Global Registration (Zhou, Park and Koltun 2016):
//! [`PointCloud::register_fast_global`] with its options
//! [`FastGlobalRegistration`].

use nalgebra::{Isometry3, Matrix6, Point3, Vector3, Vector6};

use crate::check;
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::features::matching::FeatureMatching;
use crate::registration::Registration;
use crate::registration::correspondences::measured_fit;
use crate::registration::feature_pairs::{FeaturePairs, fpfh_of};
use crate::registration::motion::Motion;

const METHOD: &str = "fast global registration";

/// The least final `mu` (normalised): a distance of 1e-12 of the clouds'
/// reach, far below f32 resolution, so the count of steps stays bounded
/// (about 330 with FGR's division factor).
const SMALLEST_FINAL_MU: f64 = 1e-24;

/// How [`PointCloud::register_fast_global`] runs FGR, with the SDK's names
/// and defaults and FGR's own for what the SDK leaves out.
///
/// The correspondences are the mutual nearest FPFH descriptors (see
/// [`Fpfh`](crate::Fpfh) for how normals are taken or estimated; FPFH depends on the
/// normals' orientation, so both clouds' normals should come alike, both
/// given by the same tool or both estimated) kept by FGR's tuple
/// test ([`FeatureMatching`] with `tuple_scale`, `maximum_tuple_count`
/// accepted triples, the draws seeded by `seed`). Both clouds are then
/// centred on their means and divided by one scale, the largest distance of
/// a point from its cloud's mean (1 with `use_absolute_scale`), and the
/// motion found by graduated non-convexity with the Geman-McClure penalty
/// `mu r^2 / (mu + r^2)`: `iteration_number` Gauss-Newton steps in f64 on
/// the penalty's weights, `mu` starting at 1 (the normalised radius
/// squared; with `use_absolute_scale`, 1 in the clouds' units, as FGR)
/// and divided by `division_factor` every 4 steps down to its
/// final value, then held. There are `iteration_number` steps, or more
/// when `mu` needs more to reach its final value and be held for 4 steps:
/// FGR stops at its count whether or not `mu` got there, which made the
/// final scale, the one parameter the SDK exposes, change nothing on
/// clouds a few hundred voxels across. That final value is `max_correspondence_distance` squared
/// in the clouds' units (normalised), the residual at which a pair's weight
/// falls to a quarter: the SDK calls the parameter "the maximum
/// feature-space distance, in the point clouds' coordinate units", which
/// cannot be both; this is the paper's scale, and the same distance
/// measures the result's `fitness` and `inlier_rmse` (Open3D's). The result
/// has `converged` unless a step met a singular system (all weights
/// vanishing), which ends the steps.
///
/// ```
/// let fgr = vitreous::FastGlobalRegistration::new(0.02).iteration_number(100);
/// assert_eq!((fgr.max_correspondence_distance, fgr.division_factor), (0.02, 1.4));
/// assert_eq!(fgr.iteration_number, 100);
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct FastGlobalRegistration {
    /// Where the source starts: the result includes it. Default the
    /// identity.
    pub initial_transformation_matrix: Motion,
    /// The radius of the normal estimation (`> 0`). Default 0.02.
    pub normal_radius: f64,
    /// Points in a normal's neighbourhood at most. Default 20.
    pub normal_max_neighbors: usize,
    /// The radius of the feature neighbourhood (`> 0`). Default 0.05.
    pub feature_radius: f64,
    /// Points in a feature neighbourhood at most. Default 30.
    pub feature_max_neighbors: usize,
    /// The final scale of the penalty and the distance of the fit, in the
    /// clouds' units (finite, `> 0`).
    pub max_correspondence_distance: f64,
    /// Gauss-Newton steps at least (`> 0`). Default 64, FGR's.
    pub iteration_number: usize,
    /// The division of `mu` every 4 steps (`> 1`). Default 1.4, FGR's.
    pub division_factor: f64,
    /// The tuple test's least ratio of distances, in `(0, 1]`. Default
    /// 0.95, FGR's.
    pub tuple_scale: f64,
    /// Accepted triples at most (`> 0`). Default 1000, FGR's.
    pub maximum_tuple_count: usize,
    /// Leave the clouds at their scale (only centred). Default `false`.
    pub use_absolute_scale: bool,
    /// The seed of the tuple test's draws. Default 42.
    pub seed: u64,
}

setters!(FastGlobalRegistration: initial_transformation_matrix: Motion, normal_radius: f64,
    normal_max_neighbors: usize, feature_radius: f64, feature_max_neighbors: usize,
    max_correspondence_distance: f64, iteration_number: usize, division_factor: f64,
    tuple_scale: f64, maximum_tuple_count: usize, use_absolute_scale: bool, seed: u64);

impl FastGlobalRegistration {
    /// FGR whose penalty ends at `max_correspondence_distance`, with the
    /// SDK's neighbourhoods and FGR's other defaults.
    ///
    /// ```
    /// assert_eq!(vitreous::FastGlobalRegistration::new(0.015).feature_radius, 0.05);
    /// ```
    #[must_use]
    pub fn new(max_correspondence_distance: f64) -> Self {
        FastGlobalRegistration {
            initial_transformation_matrix: Motion::identity(),
            normal_radius: 0.02,
            normal_max_neighbors: 20,
            feature_radius: 0.05,
            feature_max_neighbors: 30,
            max_correspondence_distance,
            iteration_number: 64,
            division_factor: 1.4,
            tuple_scale: 0.95,
            maximum_tuple_count: 1000,
            use_absolute_scale: false,
            seed: 42,
        }
    }

    fn check(&self) -> Result<()> {
        check::positive("max_correspondence_distance", self.max_correspondence_distance)?;
        if self.iteration_number == 0 {
            return Err(Error::parameter("iteration_number", "must be > 0, got 0"));
        }
        if self.maximum_tuple_count == 0 {
            return Err(Error::parameter("maximum_tuple_count", "must be > 0, got 0"));
        }
        if !(self.division_factor.is_finite() && self.division_factor > 1.0) {
            return Err(Error::parameter(
                "division_factor",
                format!("must be > 1, got {}", self.division_factor),
            ));
        }
        Ok(())
    }
}

impl PointCloud {
    /// The motion carrying this (source) cloud onto `target` by Fast
    /// Global Registration as `fgr` says, with its fit: no start near the
    /// answer is needed. The same answer for any thread count.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming a parameter of `fgr` out of
    /// range; [`Error::EmptyCloud`] or [`Error::NonFinitePoint`] for either
    /// cloud; [`Error::Registration`] when a cloud has fewer than 3 points
    /// or fewer than 3 correspondences pass the tuple test.
    ///
    /// ```
    /// use vitreous::{FastGlobalRegistration, Motion, synthetic};
    ///
    /// let target = synthetic::tabletop_cans(20_000, 3);
    /// let turn = nalgebra::Isometry3::new([20.0, -10.0, 5.0].into(), [0.0, 0.0, 0.6].into());
    /// let source = target.transformed(&Motion::Rigid(turn.inverse()).affine())?;
    /// let fgr = FastGlobalRegistration::new(2.0).normal_radius(20.0).feature_radius(40.0);
    /// let fit = source.register_fast_global(&target, &fgr)?;
    /// let error = fit.transformation.isometry().inverse() * turn;
    /// assert!(error.rotation.angle() < 0.01 && error.translation.vector.norm() < 2.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn register_fast_global(
        &self,
        target: &PointCloud,
        fgr: &FastGlobalRegistration,
    ) -> Result<Registration> {
        fgr.check()?;
        let fpfh = fpfh_of(
            fgr.normal_radius,
            fgr.normal_max_neighbors,
            fgr.feature_radius,
            fgr.feature_max_neighbors,
        );
        let matching = FeatureMatching::new()
            .cross_check(true)
            .tuple_test(true)
            .tuple_scale(fgr.tuple_scale)
            .max_correspondences(fgr.maximum_tuple_count)
            .seed(fgr.seed);
        let found = FeaturePairs::new(
            METHOD,
            self,
            target,
            fgr.initial_transformation_matrix,
            &fpfh,
            &matching,
        )?;
        if found.pairs.len() < 3 {
            return Err(Error::Registration {
                method: METHOD,
                reason: format!(
                    "{} correspondences pass the tuple test; at least 3 are needed",
                    found.pairs.len()
                ),
            });
        }
        let (source_mean, source_reach) = mean_and_reach(found.moved.positions());
        let (target_mean, target_reach) = mean_and_reach(target.positions());
        let scale = if fgr.use_absolute_scale {
            1.0
        } else {
            source_reach.max(target_reach).max(f64::MIN_POSITIVE)
        };
        let (source_points, target_points) = found.points(target);
        let normalise = |points: Vec<Point3<f64>>, mean: Vector3<f64>| -> Vec<Vector3<f64>> {
            points.into_iter().map(|p| (p.coords - mean) / scale).collect()
        };
        let final_mu = (fgr.max_correspondence_distance / scale)
            .powi(2)
            .max(SMALLEST_FINAL_MU);
        let (normalised, steps, converged) = graduated(
            &normalise(source_points, source_mean),
            &normalise(target_points, target_mean),
            fgr,
            final_mu,
            step_count(fgr, final_mu)?,
        );
        // q' = R p' + t' for p' = (p - ms) / s and q' = (q - mt) / s.
        let rotation = normalised.rotation;
        let translation = target_mean - rotation * source_mean + scale * normalised.translation.vector;
        let found_motion = Motion::Rigid(Isometry3::from_parts(translation.into(), rotation));
        let motion = found_motion.after(&fgr.initial_transformation_matrix);
        measured_fit(
            self,
            target,
            motion,
            fgr.max_correspondence_distance,
            (steps, converged),
        )
    }
}

/// Steps at most, whatever the division factor.
const MAX_STEPS: usize = 100_000;

/// The steps of the optimisation: `iteration_number`, or enough for `mu`
/// to fall to `final_mu` and be held for 4 steps.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `division_factor` when that would
/// take more than 100,000 steps.
fn step_count(fgr: &FastGlobalRegistration, final_mu: f64) -> Result<usize> {
    let falls = ((1.0 / final_mu).ln() / fgr.division_factor.ln()).ceil().max(0.0);
    let needed = 4.0 * (falls + 1.0);
    if needed > MAX_STEPS as f64 {
        return Err(Error::parameter(
            "division_factor",
            format!(
                "{} would take {needed} steps to reach max_correspondence_distance; at most {MAX_STEPS}",
                fgr.division_factor
            ),
        ));
    }
    Ok(fgr.iteration_number.max(needed as usize))
}

/// The f64 mean of `points` and the largest distance of one from it.
fn mean_and_reach(points: &[Point3<f32>]) -> (Vector3<f64>, f64) {
    let sum: Vector3<f64> = points.iter().map(|p| p.coords.cast::<f64>()).sum();
    let mean = sum / points.len() as f64;
    let reach = points
        .iter()
        .map(|p| (p.coords.cast::<f64>() - mean).norm())
        .fold(0.0, f64::max);
    (mean, reach)
}

/// FGR's optimisation on normalised pairs: the motion of `source` onto
/// `target`, the steps it took and whether `mu` reached `final_mu` without
/// a singular system on the way.
fn graduated(
    source: &[Vector3<f64>],
    target: &[Vector3<f64>],
    fgr: &FastGlobalRegistration,
    final_mu: f64,
    steps: usize,
) -> (Isometry3<f64>, usize, bool) {
    let mut motion = Isometry3::identity();
    let mut mu: f64 = 1.0;
    let mut singular = false;
    for step in 0..steps {
        if step % 4 == 0 && mu > final_mu {
            mu = (mu / fgr.division_factor).max(final_mu);
        }
        let mut normal = Matrix6::<f64>::zeros();
        let mut gradient = Vector6::<f64>::zeros();
        for (p, q) in source.iter().zip(target) {
            let moved = motion * Point3::from(*p);
            let residual = moved.coords - q;
            let weight = (mu / (mu + residual.norm_squared())).powi(2);
            // d(residual)/d(rotation, translation) for a small turn w and
            // shift v applied after the motion: w x moved + v.
            for axis in 0..3 {
                let mut row = Vector6::zeros();
                let unit = Vector3::ith(axis, 1.0);
                row.fixed_rows_mut::<3>(0).copy_from(&moved.coords.cross(&unit));
                row[3 + axis] = 1.0;
                normal += weight * row * row.transpose();
                gradient += weight * residual[axis] * row;
            }
        }
        let Some(cholesky) = normal.cholesky() else {
            singular = true;
            break;
        };
        let step = -cholesky.solve(&gradient);
        let increment = Isometry3::new(
            step.fixed_rows::<3>(3).into_owned(),
            step.fixed_rows::<3>(0).into_owned(),
        );
        motion = increment * motion;
    }
    (motion, steps, !singular && mu <= final_mu)
}
