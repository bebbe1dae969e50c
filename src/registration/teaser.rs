//! TEASER++ (Yang, Shi and Carlone 2020): [`PointCloud::register_teaser`]
//! on FPFH correspondences and [`TeaserPlusPlus::solve`] on any
//! correspondences, with its options [`TeaserPlusPlus`].

use nalgebra::{Point3, Similarity3, Translation3, UnitQuaternion, Vector3};

use crate::check;
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::features::matching::FeatureMatching;
use crate::registration::Registration;
use crate::registration::closed_form::PointSums;
use crate::registration::correspondences::{Sums, measured_fit};
use crate::registration::feature_pairs::{FeaturePairs, fpfh_of};
use crate::registration::max_clique::Graph;
use crate::registration::motion::Motion;
use crate::registration::robust_rotation::{Graduation, truncated_rotation};
use crate::registration::truncated::truncated_least_squares;

const METHOD: &str = "TEASER++";

/// Correspondences [`TeaserPlusPlus::solve`] takes at most: its graph of
/// pairwise consistency holds one bit per pair (50 MB at this count).
pub const MAX_TEASER_CORRESPONDENCES: usize = 20_000;

/// How [`PointCloud::register_teaser`] and [`TeaserPlusPlus::solve`] run
/// TEASER++, with the SDK's names and defaults.
///
/// The correspondences are FPFH matches, as for
/// [`PointCloud::register_fast_global`] (whose notes on normals hold here) (with `use_crosscheck`,
/// `use_tuple_test`, `tuple_scale` and `max_correspondences` as
/// [`FeatureMatching`] has them). Then TEASER++'s steps, every bound being
/// `noise_bound * sqrt(cbar2)` for a point and twice that for the
/// difference of two points (each carries the noise):
///
/// 1. *Scale*: for every pair of correspondences, the ratio of their
///    distance in the target to that in the source; with `estimate_scaling`
///    the scale is the truncated least squares of those ratios (exact, by
///    adaptive voting), else 1. A pair is consistent when its two distances
///    agree at that scale within the bound.
/// 2. *Inliers*: the exact maximum clique of the graph of consistent pairs
///    (branch and bound with a colouring bound over a degeneracy order,
///    `O(n 2^d)` in the worst case for `n` correspondences and degeneracy
///    `d`: see the clique search's notes).
/// 3. *Rotation*: GNC-TLS (`rotation_gnc_factor`,
///    `rotation_max_iterations`, `rotation_cost_threshold`) on the
///    differences of the clique members (see below).
/// 4. *Translation*: truncated least squares axis by axis over the clique;
///    the inliers are the clique's members within the bound on every axis.
/// 5. *Refinement*: the least-squares motion over those inliers (Umeyama,
///    with scale when estimated), which TEASER++ leaves out: the robust
///    steps choose the inliers, and over inliers with Gaussian noise least
///    squares is the best estimate (kept from step 4 when the inliers are
///    fewer than 3 or collinear).
///
/// The rotation uses the differences of *every* pair of clique members,
/// TEASER++'s complete graph, rather than its default chain of consecutive
/// members: on noisy real scans the chain's few differences left the
/// rotation outside the accuracy the global registrations are held to,
/// where every pair brings it within (see `tests/global_registration.rs`).
///
/// `use_absolute_scale` is accepted for the SDK's signature and changes
/// nothing: the tuple test compares ratios of distances, which no common
/// scale of the points alters (TEASER++'s matcher normalises both clouds by
/// one factor, so it is a no-op there as well). The SDK's docs do not say
/// how `noise_bound` relates to the data: here, as in TEASER++, it is the
/// largest distance, in the clouds' units, between a moved inlier source
/// point and its target point (the translation's vote allows it on each
/// axis). The fit's `fitness` and `inlier_rmse` are
/// Open3D's within `noise_bound`.
///
/// ```
/// let teaser = vitreous::TeaserPlusPlus::new(0.02).estimate_scaling(true);
/// assert_eq!((teaser.noise_bound, teaser.max_correspondences), (0.02, 1000));
/// assert_eq!(teaser.rotation_gnc_factor, 1.4);
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct TeaserPlusPlus {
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
    /// Accepted for the SDK's signature; see above. Default `false`.
    pub use_absolute_scale: bool,
    /// Keep only mutual feature matches. Default `true`.
    pub use_crosscheck: bool,
    /// Keep only matches of consistent triples. Default `true`.
    pub use_tuple_test: bool,
    /// The tuple test's least ratio of distances, in `(0, 1]`. Default 0.95.
    pub tuple_scale: f64,
    /// Correspondences passed to the solver at most (1 to 20,000). Default
    /// 1000.
    pub max_correspondences: usize,
    /// The largest error of an inlier, in the clouds' units (finite,
    /// `> 0`). Default 0.01.
    pub noise_bound: f64,
    /// The square of the truncation, in bounds (`> 0`). Default 1.
    pub cbar2: f64,
    /// Whether to estimate a uniform scale. Default `false`.
    pub estimate_scaling: bool,
    /// GNC's growth of its parameter each step (`> 1`). Default 1.4.
    pub rotation_gnc_factor: f64,
    /// GNC steps at most (`> 0`). Default 100.
    pub rotation_max_iterations: usize,
    /// A change of GNC's cost below this ends it (`> 0`). Default 1e-12.
    pub rotation_cost_threshold: f64,
    /// The seed of the tuple test's draws. Default 42.
    pub seed: u64,
}

setters!(TeaserPlusPlus: initial_transformation_matrix: Motion, normal_radius: f64,
    normal_max_neighbors: usize, feature_radius: f64, feature_max_neighbors: usize,
    use_absolute_scale: bool, use_crosscheck: bool, use_tuple_test: bool, tuple_scale: f64,
    max_correspondences: usize, noise_bound: f64, cbar2: f64, estimate_scaling: bool,
    rotation_gnc_factor: f64, rotation_max_iterations: usize, rotation_cost_threshold: f64,
    seed: u64);

impl TeaserPlusPlus {
    /// TEASER++ with inliers within `noise_bound` and the SDK's other
    /// defaults.
    ///
    /// ```
    /// assert!(vitreous::TeaserPlusPlus::new(0.01).use_crosscheck);
    /// ```
    #[must_use]
    pub fn new(noise_bound: f64) -> Self {
        TeaserPlusPlus {
            initial_transformation_matrix: Motion::identity(),
            normal_radius: 0.02,
            normal_max_neighbors: 20,
            feature_radius: 0.05,
            feature_max_neighbors: 30,
            use_absolute_scale: false,
            use_crosscheck: true,
            use_tuple_test: true,
            tuple_scale: 0.95,
            max_correspondences: 1000,
            noise_bound,
            cbar2: 1.0,
            estimate_scaling: false,
            rotation_gnc_factor: 1.4,
            rotation_max_iterations: 100,
            rotation_cost_threshold: 1e-12,
            seed: 42,
        }
    }

    /// The solver's settings, each checked against its SDK name.
    fn check(&self) -> Result<()> {
        check::positive("noise_bound", self.noise_bound)?;
        check::positive("cbar2", self.cbar2)?;
        check::positive("rotation_cost_threshold", self.rotation_cost_threshold)?;
        if !(self.rotation_gnc_factor.is_finite() && self.rotation_gnc_factor > 1.0) {
            return Err(Error::parameter(
                "rotation_gnc_factor",
                format!("must be > 1, got {}", self.rotation_gnc_factor),
            ));
        }
        if self.rotation_max_iterations == 0 {
            return Err(Error::parameter("rotation_max_iterations", "must be > 0, got 0"));
        }
        if !(1..=MAX_TEASER_CORRESPONDENCES).contains(&self.max_correspondences) {
            return Err(Error::parameter(
                "max_correspondences",
                format!(
                    "must be in 1..={MAX_TEASER_CORRESPONDENCES}, got {}",
                    self.max_correspondences
                ),
            ));
        }
        Ok(())
    }

    /// The bound of a point's error.
    fn point_bound(&self) -> f64 {
        self.noise_bound * self.cbar2.sqrt()
    }

    /// The motion carrying `source[i]` onto `target[i]` for the inliers
    /// among these correspondences (see [`TeaserPlusPlus`]), with the
    /// inliers' positions in the lists: the maximum clique's members whose
    /// moved source lies within the bound of its target on every axis. The
    /// same answer for any thread count.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming a setting out of range, or
    /// `target` when the lists differ in length, hold more than 20,000
    /// correspondences or a non-finite point; [`Error::Registration`] when
    /// fewer than 3 correspondences are consistent with each other.
    ///
    /// ```
    /// use nalgebra::{Isometry3, Point3, Vector3};
    ///
    /// let truth = Isometry3::new(Vector3::new(0.5, -1.0, 2.0), Vector3::new(0.3, 0.2, -0.4));
    /// let source: Vec<Point3<f64>> = (0..20).map(|i| Point3::new(i as f64, (i * i % 7) as f64, (i % 3) as f64)).collect();
    /// let mut target: Vec<Point3<f64>> = source.iter().map(|p| truth * p).collect();
    /// target[4] = Point3::new(40.0, 0.0, 0.0); // a wrong correspondence
    /// let fit = vitreous::TeaserPlusPlus::new(0.01).solve(&source, &target)?;
    /// let error = fit.transformation.isometry().inverse() * truth;
    /// assert!(error.rotation.angle() < 1e-9 && error.translation.vector.norm() < 1e-9);
    /// assert!(!fit.inliers.contains(&4) && fit.inliers.len() == 19);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn solve(&self, source: &[Point3<f64>], target: &[Point3<f64>]) -> Result<CorrespondenceFit> {
        self.check()?;
        check_correspondences(source, target)?;
        let bound = self.point_bound();
        let pair_bound = 2.0 * bound;
        let n = source.len();
        let mut distances = Vec::with_capacity(n * n.saturating_sub(1) / 2);
        for a in 0..n {
            for b in a + 1..n {
                distances.push(((source[b] - source[a]).norm(), (target[b] - target[a]).norm()));
            }
        }
        let scale = if self.estimate_scaling {
            let (ratios, bounds): (Vec<f64>, Vec<f64>) = distances
                .iter()
                .filter(|(in_source, _)| *in_source > 0.0)
                .map(|&(in_source, in_target)| (in_target / in_source, pair_bound / in_source))
                .unzip();
            match truncated_least_squares(&ratios, &bounds) {
                Some((scale, _)) if scale > 0.0 => scale,
                _ => return Err(too_few(0)),
            }
        } else {
            1.0
        };
        let mut graph = Graph::new(n);
        let mut at = 0;
        for a in 0..n {
            for b in a + 1..n {
                let (in_source, in_target) = distances[at];
                at += 1;
                if (in_target - scale * in_source).abs() <= pair_bound {
                    graph.join(a, b);
                }
            }
        }
        let clique = graph.maximum_clique();
        if clique.len() < 3 {
            return Err(too_few(clique.len()));
        }
        let (differences_source, differences_target): (Vec<Vector3<f64>>, Vec<Vector3<f64>>) = clique
            .iter()
            .enumerate()
            .flat_map(|(at, &a)| clique[at + 1..].iter().map(move |&b| (a, b)))
            .map(|(a, b)| (scale * (source[b] - source[a]), target[b] - target[a]))
            .unzip();
        let graduation = Graduation {
            noise_bound: pair_bound,
            gnc_factor: self.rotation_gnc_factor,
            max_iterations: self.rotation_max_iterations,
            cost_threshold: self.rotation_cost_threshold,
        };
        let (rotation, _) = truncated_rotation(&differences_source, &differences_target, &graduation);
        let offsets: Vec<Vector3<f64>> = clique
            .iter()
            .map(|&i| target[i].coords - scale * (rotation * source[i].coords))
            .collect();
        let bounds = vec![bound; clique.len()];
        let mut translation = Vector3::zeros();
        let mut inlier = vec![true; clique.len()];
        for axis in 0..3 {
            let values: Vec<f64> = offsets.iter().map(|o| o[axis]).collect();
            let (value, within) = truncated_least_squares(&values, &bounds).expect("the clique has members");
            translation[axis] = value;
            for (kept, within) in inlier.iter_mut().zip(within) {
                *kept &= within;
            }
        }
        let inliers: Vec<usize> = clique
            .iter()
            .zip(&inlier)
            .filter_map(|(&i, &kept)| kept.then_some(i))
            .collect();
        let robust = Similarity3::from_parts(
            Translation3::from(translation),
            UnitQuaternion::from_rotation_matrix(&rotation),
            scale,
        );
        let refined = least_squares(source, target, &inliers, self.estimate_scaling).unwrap_or(robust);
        let transformation = if self.estimate_scaling {
            Motion::Scaled(refined)
        } else {
            Motion::Rigid(refined.isometry)
        };
        Ok(CorrespondenceFit {
            transformation,
            inliers,
            clique,
        })
    }
}

/// Umeyama's least-squares motion over the `inliers`, summed about the
/// first inlier's target point (so far coordinates lose nothing); `None`
/// when the inliers cannot fix one (fewer than 3, or collinear).
fn least_squares(
    source: &[Point3<f64>],
    target: &[Point3<f64>],
    inliers: &[usize],
    with_scale: bool,
) -> Option<Similarity3<f64>> {
    let centre = target[*inliers.first()?].coords;
    let mut sums = PointSums::default();
    for &i in inliers {
        sums.add(source[i].coords - centre, target[i].coords - centre, i);
    }
    let to_centre = Similarity3::from_parts(Translation3::from(-centre), UnitQuaternion::identity(), 1.0);
    Some(to_centre.inverse() * sums.umeyama(with_scale)? * to_centre)
}

/// What [`TeaserPlusPlus::solve`] found on a list of correspondences.
///
/// ```
/// use nalgebra::Point3;
/// let source: Vec<Point3<f64>> = (0..5).map(|i| Point3::new(i as f64, (i * i) as f64, 1.0)).collect();
/// let fit = vitreous::TeaserPlusPlus::new(0.01).solve(&source, &source)?;
/// assert_eq!((fit.clique.len(), fit.inliers.len()), (5, 5));
/// # Ok::<(), vitreous::Error>(())
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct CorrespondenceFit {
    /// The motion of the source into the target's frame.
    pub transformation: Motion,
    /// The positions in the lists of the inliers, ascending.
    pub inliers: Vec<usize>,
    /// The positions of the maximum clique, ascending (the inliers are among
    /// them).
    pub clique: Vec<usize>,
}

/// What [`PointCloud::register_teaser`] found: the fit, and the inlier
/// correspondences, which the SDK's example expects and its code drops.
///
/// ```
/// let fit = vitreous::synthetic::tabletop_cans(20_000, 3).register_teaser(
///     &vitreous::synthetic::tabletop_cans(20_000, 3),
///     &vitreous::TeaserPlusPlus::new(2.0).normal_radius(20.0).feature_radius(40.0),
/// )?;
/// assert!(fit.registration.fitness > 0.99 && fit.inliers.len() >= 3);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct TeaserRegistration {
    /// The motion (the initial one included) and its fit within
    /// `noise_bound`.
    pub registration: Registration,
    /// The inlier correspondences as `(source_index, target_index)`,
    /// ascending by source index.
    pub inliers: Vec<(usize, usize)>,
}

/// The error of a clique too small to fit.
fn too_few(found: usize) -> Error {
    Error::Registration {
        method: METHOD,
        reason: format!("{found} correspondences are consistent with each other; at least 3 are needed"),
    }
}

/// The two lists must pair finite points, at most the graph's limit.
fn check_correspondences(source: &[Point3<f64>], target: &[Point3<f64>]) -> Result<()> {
    if source.len() != target.len() || source.len() > MAX_TEASER_CORRESPONDENCES {
        return Err(Error::parameter(
            "target",
            format!(
                "has {} points for {} source points; they must pair, at most {MAX_TEASER_CORRESPONDENCES}",
                target.len(),
                source.len()
            ),
        ));
    }
    match source
        .iter()
        .chain(target)
        .position(|p| !p.coords.iter().all(|c| c.is_finite()))
    {
        Some(at) => Err(Error::parameter(
            "target",
            format!("point {at} of the two lists is not finite"),
        )),
        None => Ok(()),
    }
}

impl PointCloud {
    /// The motion carrying this (source) cloud onto `target` by TEASER++
    /// on FPFH correspondences, as `teaser` says, with its fit and inliers.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming a parameter of `teaser` out of
    /// range; [`Error::EmptyCloud`] or [`Error::NonFinitePoint`] for either
    /// cloud; [`Error::Registration`] when a cloud has fewer than 3 points
    /// or fewer than 3 correspondences are consistent.
    ///
    /// ```
    /// use vitreous::{Motion, TeaserPlusPlus, synthetic};
    ///
    /// let target = synthetic::tabletop_cans(20_000, 3);
    /// let turn = nalgebra::Isometry3::new([20.0, -10.0, 5.0].into(), [0.0, 0.0, 0.6].into());
    /// let source = target.transformed(&Motion::Rigid(turn.inverse()).affine())?;
    /// let teaser = TeaserPlusPlus::new(2.0).normal_radius(20.0).feature_radius(40.0);
    /// let fit = source.register_teaser(&target, &teaser)?;
    /// let error = fit.registration.transformation.isometry().inverse() * turn;
    /// assert!(error.rotation.angle() < 0.01 && error.translation.vector.norm() < 2.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn register_teaser(
        &self,
        target: &PointCloud,
        teaser: &TeaserPlusPlus,
    ) -> Result<TeaserRegistration> {
        teaser.check()?;
        let fpfh = fpfh_of(
            teaser.normal_radius,
            teaser.normal_max_neighbors,
            teaser.feature_radius,
            teaser.feature_max_neighbors,
        );
        let matching = FeatureMatching::new()
            .cross_check(teaser.use_crosscheck)
            .tuple_test(teaser.use_tuple_test)
            .tuple_scale(teaser.tuple_scale)
            .max_correspondences(teaser.max_correspondences)
            .seed(teaser.seed);
        let found = FeaturePairs::new(
            METHOD,
            self,
            target,
            teaser.initial_transformation_matrix,
            &fpfh,
            &matching,
        )?;
        let (source_points, target_points) = found.points(target);
        let fit = teaser.solve(&source_points, &target_points)?;
        let motion = fit.transformation.after(&teaser.initial_transformation_matrix);
        Ok(TeaserRegistration {
            registration: measured_fit(self, target, motion, teaser.noise_bound, (1, true))?,
            inliers: fit.inliers.iter().map(|&at| found.pairs[at]).collect(),
        })
    }
}
