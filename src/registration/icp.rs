//! Point-to-point ICP ([`PointCloud::register_point_to_point`] with
//! [`PointToPointIcp`]) and the loop every ICP variant runs.

use nalgebra::Similarity3;

use crate::check;
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::registration::Registration;
use crate::registration::closed_form::PointSums;
use crate::registration::correspondences::{Pass, Sums, Target, pass};
use crate::registration::motion::Motion;

/// How [`PointCloud::register_point_to_point`] runs ICP (Besl and McKay
/// 1992), with the SDK's names.
///
/// Each iteration pairs every source point, moved by the current motion,
/// with its nearest target point within `max_correspondence_distance`
/// (inclusive, ties by index), then moves by the closed form of Umeyama
/// (1991) over those pairs, in f64: the rotation and translation of least
/// squared error, and the uniform scale too with `estimate_scaling` (which
/// the SDK does not support). It stops after `max_iterations` steps or
/// when a step changes the fitness by at most `relative_fitness` of its
/// value and the inlier RMSE by at most `relative_rmse` of its value
/// (Open3D's criteria, made relative so they do not depend on units; an
/// RMSE change below `1e-9` of the distance counts as none, so a perfect
/// fit settles), and
/// earlier, not converged, if fewer than 3 pairs remain.
///
/// ```
/// let icp = vitreous::PointToPointIcp::new(0.05).max_iterations(30).estimate_scaling(true);
/// assert_eq!((icp.max_iterations, icp.max_correspondence_distance), (30, 0.05));
/// assert_eq!(icp.relative_rmse, 1e-6);
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct PointToPointIcp {
    /// Where the source starts: the result includes it. Default the
    /// identity.
    pub initial_transformation_matrix: Motion,
    /// Steps at most (`> 0`). Default 50, the SDK's.
    pub max_iterations: usize,
    /// The farthest a pair may be apart, in the clouds' units (finite,
    /// `> 0`).
    pub max_correspondence_distance: f64,
    /// Whether to estimate a uniform scale as well. Default `false`.
    pub estimate_scaling: bool,
    /// The relative change of fitness that counts as converged (finite,
    /// `>= 0`). Default `1e-6`.
    pub relative_fitness: f64,
    /// The relative change of inlier RMSE that counts as converged
    /// (finite, `>= 0`). Default `1e-6`.
    pub relative_rmse: f64,
}

impl PointToPointIcp {
    /// Point-to-point ICP with pairs at most `max_correspondence_distance`
    /// apart, from the identity, 50 steps at most, without scale.
    ///
    /// ```
    /// assert_eq!(vitreous::PointToPointIcp::new(0.02).max_iterations, 50);
    /// ```
    #[must_use]
    pub fn new(max_correspondence_distance: f64) -> Self {
        PointToPointIcp {
            initial_transformation_matrix: Motion::identity(),
            max_iterations: 50,
            max_correspondence_distance,
            estimate_scaling: false,
            relative_fitness: 1e-6,
            relative_rmse: 1e-6,
        }
    }

    /// Sets [`PointToPointIcp::initial_transformation_matrix`].
    ///
    /// ```
    /// use vitreous::{Motion, PointToPointIcp};
    /// let start = Motion::from_rows([[1.0, 0.0, 0.0, 0.5], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])?;
    /// assert_eq!(PointToPointIcp::new(1.0).initial_transformation_matrix(start).initial_transformation_matrix, start);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn initial_transformation_matrix(mut self, initial_transformation_matrix: Motion) -> Self {
        self.initial_transformation_matrix = initial_transformation_matrix;
        self
    }

    /// Sets [`PointToPointIcp::max_iterations`].
    ///
    /// ```
    /// assert_eq!(vitreous::PointToPointIcp::new(1.0).max_iterations(7).max_iterations, 7);
    /// ```
    #[must_use]
    pub fn max_iterations(mut self, max_iterations: usize) -> Self {
        self.max_iterations = max_iterations;
        self
    }

    /// Sets [`PointToPointIcp::max_correspondence_distance`].
    ///
    /// ```
    /// let icp = vitreous::PointToPointIcp::new(1.0).max_correspondence_distance(0.1);
    /// assert_eq!(icp.max_correspondence_distance, 0.1);
    /// ```
    #[must_use]
    pub fn max_correspondence_distance(mut self, max_correspondence_distance: f64) -> Self {
        self.max_correspondence_distance = max_correspondence_distance;
        self
    }

    /// Sets [`PointToPointIcp::estimate_scaling`].
    ///
    /// ```
    /// assert!(vitreous::PointToPointIcp::new(1.0).estimate_scaling(true).estimate_scaling);
    /// ```
    #[must_use]
    pub fn estimate_scaling(mut self, estimate_scaling: bool) -> Self {
        self.estimate_scaling = estimate_scaling;
        self
    }

    /// Sets [`PointToPointIcp::relative_fitness`].
    ///
    /// ```
    /// assert_eq!(vitreous::PointToPointIcp::new(1.0).relative_fitness(0.0).relative_fitness, 0.0);
    /// ```
    #[must_use]
    pub fn relative_fitness(mut self, relative_fitness: f64) -> Self {
        self.relative_fitness = relative_fitness;
        self
    }

    /// Sets [`PointToPointIcp::relative_rmse`].
    ///
    /// ```
    /// assert_eq!(vitreous::PointToPointIcp::new(1.0).relative_rmse(1e-9).relative_rmse, 1e-9);
    /// ```
    #[must_use]
    pub fn relative_rmse(mut self, relative_rmse: f64) -> Self {
        self.relative_rmse = relative_rmse;
        self
    }

    /// The loop's settings, checked.
    pub(crate) fn criteria(&self) -> Result<Criteria> {
        Criteria::checked(
            self.max_iterations,
            self.max_correspondence_distance,
            self.relative_fitness,
            self.relative_rmse,
        )
    }
}

impl PointCloud {
    /// The motion carrying this (source) cloud onto `target` by
    /// point-to-point ICP as `icp` says, with its fit.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming a parameter of `icp` out of
    /// range; [`Error::EmptyCloud`] or [`Error::NonFinitePoint`] for either
    /// cloud; [`Error::Registration`] when fewer than 3 source points have a
    /// target point within the distance at the start.
    ///
    /// ```
    /// use vitreous::{Motion, PointToPointIcp, synthetic};
    ///
    /// let target = synthetic::tabletop_cans(20_000, 3);
    /// let turn = nalgebra::Isometry3::new([20.0, -10.0, 5.0].into(), [0.0, 0.0, 0.05].into());
    /// let source = target.transformed(&Motion::Rigid(turn.inverse()).affine())?;
    /// let fit = source.register_point_to_point(&target, &PointToPointIcp::new(50.0).max_iterations(100))?;
    /// let error = fit.transformation.isometry().inverse() * turn;
    /// assert!(error.rotation.angle() < 1e-3 && error.translation.vector.norm() < 0.5);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn register_point_to_point(
        &self,
        target: &PointCloud,
        icp: &PointToPointIcp,
    ) -> Result<Registration> {
        let criteria = icp.criteria()?;
        let target = Target::new(target)?;
        point_to_point_on(&target, self, icp, &criteria)
    }
}

/// [`PointCloud::register_point_to_point`] of `source` on an indexed
/// target, with `icp`'s checked `criteria`: what the samplers run many
/// times over one index.
pub(crate) fn point_to_point_on(
    target: &Target<'_>,
    source: &PointCloud,
    icp: &PointToPointIcp,
    criteria: &Criteria,
) -> Result<Registration> {
    iterate(
        "point-to-point ICP",
        target,
        source,
        icp.initial_transformation_matrix,
        criteria,
        3,
        PointSums::default,
        |sums| sums.umeyama(icp.estimate_scaling),
    )
}

/// A change of inlier RMSE below this fraction of the correspondence
/// distance is rounding, not motion: without it, a perfect fit (RMSE near
/// 0) would never count as settled relative to itself.
const RMSE_ROUNDING: f64 = 1e-9;

/// The settings of the loop, checked.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Criteria {
    max_iterations: usize,
    distance: f64,
    relative_fitness: f64,
    relative_rmse: f64,
}

impl Criteria {
    /// The settings, each checked against its SDK name.
    pub(crate) fn checked(
        max_iterations: usize,
        max_correspondence_distance: f64,
        relative_fitness: f64,
        relative_rmse: f64,
    ) -> Result<Self> {
        if max_iterations == 0 {
            return Err(Error::parameter("max_iterations", "must be > 0, got 0"));
        }
        check::positive("max_correspondence_distance", max_correspondence_distance)?;
        check::non_negative("relative_fitness", relative_fitness)?;
        check::non_negative("relative_rmse", relative_rmse)?;
        Ok(Criteria {
            max_iterations,
            distance: max_correspondence_distance,
            relative_fitness,
            relative_rmse,
        })
    }

    /// The correspondence distance.
    pub(crate) fn distance(&self) -> f64 {
        self.distance
    }

    /// Whether the step from `before` to `after` changed little enough to stop.
    fn settled<S>(&self, before: &Pass<S>, after: &Pass<S>, source_len: usize) -> bool {
        let close = |old: f64, new: f64, relative: f64, floor: f64| {
            (new - old).abs() <= (relative * old.abs()).max(floor)
        };
        close(
            before.fitness(source_len),
            after.fitness(source_len),
            self.relative_fitness,
            0.0,
        ) && close(
            before.inlier_rmse(),
            after.inlier_rmse(),
            self.relative_rmse,
            RMSE_ROUNDING * self.distance,
        )
    }
}

/// The ICP loop: pass, step, pass again, until `criteria` stop it.
///
/// `step` turns a pass's sums into the motion of the next step (in the
/// working frame centred on the target's centroid), `None` when the sums
/// cannot give one; fewer than `min_pairs` pairs at the start is an error
/// naming `method`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn iterate<S: Sums>(
    method: &'static str,
    target: &Target<'_>,
    source: &PointCloud,
    initial: Motion,
    criteria: &Criteria,
    min_pairs: usize,
    empty: impl Fn() -> S + Sync,
    step: impl Fn(&S) -> Option<Similarity3<f64>>,
) -> Result<Registration> {
    let positions = source.positions();
    if positions.is_empty() {
        return Err(Error::EmptyCloud { operation: method });
    }
    crate::cloud::compaction::check_finite(positions)?;
    let to_frame = Similarity3::from_parts(
        (-target.origin()).into(),
        nalgebra::UnitQuaternion::identity(),
        1.0,
    );
    let from_frame = to_frame.inverse();
    let mut motion = initial;
    let mut current = pass(
        target,
        positions,
        &motion.similarity(),
        criteria.distance,
        &empty,
        None,
    )?;
    if current.count < min_pairs {
        return Err(Error::Registration {
            method,
            reason: format!(
                "{} of {} source points have a target point within max_correspondence_distance {} \
                 at the start; at least {min_pairs} are needed",
                current.count,
                positions.len(),
                criteria.distance
            ),
        });
    }
    let mut iterations = 0;
    let mut converged = false;
    while iterations < criteria.max_iterations {
        let Some(increment) = step(&current.sums) else {
            break;
        };
        let increment = from_frame * increment * to_frame;
        let moved = if increment.scaling() == 1.0 {
            Motion::Rigid(increment.isometry)
        } else {
            Motion::Scaled(increment)
        };
        motion = moved.after(&motion);
        let next = pass(
            target,
            positions,
            &motion.similarity(),
            criteria.distance,
            &empty,
            Some(&current.order),
        )?;
        iterations += 1;
        let settled = criteria.settled(&current, &next, positions.len());
        current = next;
        if settled {
            converged = true;
            break;
        }
        if current.count < min_pairs {
            break;
        }
    }
    Ok(Registration {
        transformation: motion,
        fitness: current.fitness(positions.len()),
        inlier_rmse: current.inlier_rmse(),
        correspondences: current.count,
        iterations,
        converged,
    })
}
