//! Point-to-point ICP from a grid of starts: rotations
//! ([`PointCloud::register_by_rotation_sampling`] with
//! [`RotationSampling`]) or translations
//! ([`PointCloud::register_by_translation_sampling`] with
//! [`TranslationSampling`]), the best fit kept.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::kernel::parallel;
use crate::registration::Registration;
use crate::registration::correspondences::Target;
use crate::registration::icp::{PointToPointIcp, point_to_point_on};
use crate::registration::motion::Motion;

/// Starts run in parallel at a time, then judged in grid order: a fixed
/// number, so the early stop sees the same samples whatever the threads.
const WAVE: usize = 8;

/// Samples along one axis at most: a finer grid is surely a mistaken step.
const MAX_SAMPLES_PER_AXIS: usize = 10_000;

/// One axis of a sampling grid: `min`, `min + step`, ... as far as the
/// bound allows.
#[derive(Debug, Clone, Copy)]
struct Axis {
    min: f64,
    step: f64,
    count: usize,
}

impl Axis {
    /// The samples from `min` up to `max` (`min < max`, `step > 0`,
    /// checked against the SDK names), `max` itself when `inclusive` and
    /// `max - min` is a multiple of the step to `1e-9` of a step.
    fn new(names: [&'static str; 3], [min, max, step]: [f64; 3], inclusive: bool) -> Result<Self> {
        crate::check::positive(names[2], step)?;
        if !(min.is_finite() && max.is_finite() && min < max) {
            return Err(Error::parameter(
                names[0],
                format!("must be finite and below {} ({max}), got {min}", names[1]),
            ));
        }
        let span = (max - min) / step;
        let whole = (span + 1e-9).floor();
        let count = if inclusive || whole < span - 1e-9 {
            whole + 1.0
        } else {
            whole
        };
        if count > MAX_SAMPLES_PER_AXIS as f64 {
            return Err(Error::parameter(
                names[2],
                format!(
                    "gives {count} samples from {min} to {max}; at most {MAX_SAMPLES_PER_AXIS} are allowed"
                ),
            ));
        }
        Ok(Axis {
            min,
            step,
            count: count as usize,
        })
    }

    fn value(&self, at: usize) -> f64 {
        self.min + at as f64 * self.step
    }
}

/// How [`PointCloud::register_by_rotation_sampling`] searches, with the
/// SDK's names and defaults.
///
/// The start rotations are extrinsic X, then Y, then Z rotations (`R =
/// Rz(z) Ry(y) Rx(x)`) about the centroid of the source moved by the ICP's
/// initial motion, each angle from its min (inclusive) to its max
/// (exclusive) in its step, in degrees; grid order is x outermost, z
/// innermost. Point-to-point ICP runs from each start (`icp`'s settings);
/// the first start in grid order whose fitness reaches
/// `early_stop_fitness_score` wins, else the best fitness (ties to the
/// first in grid order). Starts run in parallel, judged in grid order, so
/// the answer is the same for any thread count.
///
/// ```
/// let sampling = vitreous::RotationSampling::new(0.02).z_step_size_deg(45.0).z_max_deg(360.0);
/// assert_eq!((sampling.x_step_size_deg, sampling.x_max_deg), (20.0, 180.0));
/// assert_eq!(sampling.early_stop_fitness_score, 0.5);
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct RotationSampling {
    /// The ICP run from each start; its initial motion is the grid's centre.
    pub icp: PointToPointIcp,
    /// The step of the angle about x, in degrees (finite, `> 0`). Default 20.
    pub x_step_size_deg: f64,
    /// The step of the angle about y, in degrees (finite, `> 0`). Default 20.
    pub y_step_size_deg: f64,
    /// The step of the angle about z, in degrees (finite, `> 0`). Default 20.
    pub z_step_size_deg: f64,
    /// The first angle about x, in degrees (below `x_max_deg`). Default 0.
    pub x_min_deg: f64,
    /// The bound of the angles about x, in degrees, not sampled itself. Default 180.
    pub x_max_deg: f64,
    /// The first angle about y, in degrees (below `y_max_deg`). Default 0.
    pub y_min_deg: f64,
    /// The bound of the angles about y, in degrees, not sampled itself. Default 180.
    pub y_max_deg: f64,
    /// The first angle about z, in degrees (below `z_max_deg`). Default 0.
    pub z_min_deg: f64,
    /// The bound of the angles about z, in degrees, not sampled itself. Default 180.
    pub z_max_deg: f64,
    /// The fitness that ends the search (in `[0, 1]`). Default 0.5.
    pub early_stop_fitness_score: f64,
}

/// How [`PointCloud::register_by_translation_sampling`] searches, with the
/// SDK's names and defaults.
///
/// The start translations are added after the ICP's initial motion, each
/// coordinate from its min to its max in `step_size`, both ends inclusive
/// (the max when the range is a whole number of steps, to `1e-9` of a
/// step); grid order is x outermost, z innermost. The search is that of
/// [`RotationSampling`].
///
/// ```
/// let sampling = vitreous::TranslationSampling::new(0.02);
/// assert_eq!((sampling.step_size, sampling.x_min, sampling.x_max), (0.001, -0.01, 0.01));
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct TranslationSampling {
    /// The ICP run from each start; its initial motion is the grid's centre.
    pub icp: PointToPointIcp,
    /// The step along every axis (finite, `> 0`). Default 0.001.
    pub step_size: f64,
    /// The first shift along x, in the clouds' units (below `x_max`). Default -0.01.
    pub x_min: f64,
    /// The last shift along x, sampled when the range is a whole number of steps. Default 0.01.
    pub x_max: f64,
    /// The first shift along y, in the clouds' units (below `y_max`). Default -0.01.
    pub y_min: f64,
    /// The last shift along y, sampled when the range is a whole number of steps. Default 0.01.
    pub y_max: f64,
    /// The first shift along z, in the clouds' units (below `z_max`). Default -0.01.
    pub z_min: f64,
    /// The last shift along z, sampled when the range is a whole number of steps. Default 0.01.
    pub z_max: f64,
    /// The fitness that ends the search (in `[0, 1]`). Default 0.5.
    pub early_stop_fitness_score: f64,
}

setters!(RotationSampling: icp: PointToPointIcp, x_step_size_deg: f64, y_step_size_deg: f64,
    z_step_size_deg: f64, x_min_deg: f64, x_max_deg: f64, y_min_deg: f64, y_max_deg: f64,
    z_min_deg: f64, z_max_deg: f64, early_stop_fitness_score: f64);
setters!(TranslationSampling: icp: PointToPointIcp, step_size: f64, x_min: f64, x_max: f64,
    y_min: f64, y_max: f64, z_min: f64, z_max: f64, early_stop_fitness_score: f64);

impl RotationSampling {
    /// The SDK's grid (0 to 180 degrees in steps of 20 about each axis)
    /// around point-to-point ICP with pairs at most
    /// `max_correspondence_distance` apart.
    ///
    /// ```
    /// assert_eq!(vitreous::RotationSampling::new(0.02).icp.max_correspondence_distance, 0.02);
    /// ```
    #[must_use]
    pub fn new(max_correspondence_distance: f64) -> Self {
        RotationSampling {
            icp: PointToPointIcp::new(max_correspondence_distance),
            x_step_size_deg: 20.0,
            y_step_size_deg: 20.0,
            z_step_size_deg: 20.0,
            x_min_deg: 0.0,
            x_max_deg: 180.0,
            y_min_deg: 0.0,
            y_max_deg: 180.0,
            z_min_deg: 0.0,
            z_max_deg: 180.0,
            early_stop_fitness_score: 0.5,
        }
    }

    fn axes(&self) -> Result<[Axis; 3]> {
        Ok([
            Axis::new(
                ["x_min_deg", "x_max_deg", "x_step_size_deg"],
                [self.x_min_deg, self.x_max_deg, self.x_step_size_deg],
                false,
            )?,
            Axis::new(
                ["y_min_deg", "y_max_deg", "y_step_size_deg"],
                [self.y_min_deg, self.y_max_deg, self.y_step_size_deg],
                false,
            )?,
            Axis::new(
                ["z_min_deg", "z_max_deg", "z_step_size_deg"],
                [self.z_min_deg, self.z_max_deg, self.z_step_size_deg],
                false,
            )?,
        ])
    }
}

impl TranslationSampling {
    /// The SDK's grid (-0.01 to 0.01 in steps of 0.001 along each axis)
    /// around point-to-point ICP with pairs at most
    /// `max_correspondence_distance` apart.
    ///
    /// ```
    /// assert_eq!(vitreous::TranslationSampling::new(0.02).early_stop_fitness_score, 0.5);
    /// ```
    #[must_use]
    pub fn new(max_correspondence_distance: f64) -> Self {
        TranslationSampling {
            icp: PointToPointIcp::new(max_correspondence_distance),
            step_size: 0.001,
            x_min: -0.01,
            x_max: 0.01,
            y_min: -0.01,
            y_max: 0.01,
            z_min: -0.01,
            z_max: 0.01,
            early_stop_fitness_score: 0.5,
        }
    }

    fn axes(&self) -> Result<[Axis; 3]> {
        Ok([
            Axis::new(
                ["x_min", "x_max", "step_size"],
                [self.x_min, self.x_max, self.step_size],
                true,
            )?,
            Axis::new(
                ["y_min", "y_max", "step_size"],
                [self.y_min, self.y_max, self.step_size],
                true,
            )?,
            Axis::new(
                ["z_min", "z_max", "step_size"],
                [self.z_min, self.z_max, self.step_size],
                true,
            )?,
        ])
    }
}

impl PointCloud {
    /// The best point-to-point ICP fit of this (source) cloud onto
    /// `target` from the grid of start rotations `sampling` describes.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming a parameter out of range (a step
    /// giving more than 10,000 samples along an axis among them);
    /// [`Error::EmptyCloud`] or [`Error::NonFinitePoint`] for either cloud;
    /// [`Error::Registration`] when no start has 3 correspondences.
    ///
    /// ```
    /// use vitreous::{Motion, PointToPointIcp, RotationSampling, synthetic};
    ///
    /// // A scene turned by a radian about the vertical: the centroids
    /// // brought together first, then the turn sampled every 30 degrees.
    /// let target = synthetic::tabletop_cans(3_000, 5);
    /// let turn = nalgebra::Isometry3::rotation([0.0, 0.0, 1.0].into());
    /// let source = target.transformed(&Motion::Rigid(turn.inverse()).affine())?;
    /// let centred = source.centroid_translation_to(&target, Motion::identity())?;
    /// let icp = PointToPointIcp::new(30.0).initial_transformation_matrix(centred);
    /// let sampling = RotationSampling::new(30.0).icp(icp).x_max_deg(1.0).y_max_deg(1.0).z_step_size_deg(30.0);
    /// let fit = source.register_by_rotation_sampling(&target, &sampling.early_stop_fitness_score(0.99))?;
    /// assert!(fit.fitness > 0.99);
    /// assert!((fit.transformation.isometry().inverse() * turn).rotation.angle() < 1e-6);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn register_by_rotation_sampling(
        &self,
        target: &PointCloud,
        sampling: &RotationSampling,
    ) -> Result<Registration> {
        let [x, y, z] = sampling.axes()?;
        let initial = sampling.icp.initial_transformation_matrix;
        let centre = initial.apply(self.centroid()?).coords;
        let start = |at: usize| {
            let angles = grid_point([x, y, z], at).map(f64::to_radians);
            let turn = UnitQuaternion::from_euler_angles(angles[0], angles[1], angles[2]);
            let about_centre = Isometry3::from_parts(Translation3::from(centre - turn * centre), turn);
            Motion::Rigid(about_centre).after(&initial)
        };
        search(
            self,
            target,
            &sampling.icp,
            sampling.early_stop_fitness_score,
            x.count * y.count * z.count,
            start,
        )
    }

    /// The best point-to-point ICP fit of this (source) cloud onto
    /// `target` from the grid of start translations `sampling` describes.
    ///
    /// # Errors
    /// As [`PointCloud::register_by_rotation_sampling`].
    ///
    /// ```
    /// use vitreous::{Motion, TranslationSampling, synthetic};
    ///
    /// let target = synthetic::tabletop_cans(3_000, 5);
    /// let shift = nalgebra::Isometry3::translation(40.0, 0.0, 0.0);
    /// let source = target.transformed(&Motion::Rigid(shift.inverse()).affine())?;
    /// let sampling = TranslationSampling::new(5.0).step_size(20.0).x_min(-40.0).x_max(40.0)
    ///     .y_min(-1.0).y_max(1.0).z_min(-1.0).z_max(1.0).early_stop_fitness_score(0.99);
    /// let fit = source.register_by_translation_sampling(&target, &sampling)?;
    /// assert!(fit.fitness > 0.99);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn register_by_translation_sampling(
        &self,
        target: &PointCloud,
        sampling: &TranslationSampling,
    ) -> Result<Registration> {
        let [x, y, z] = sampling.axes()?;
        let initial = sampling.icp.initial_transformation_matrix;
        let start = |at: usize| {
            let shift = Vector3::from(grid_point([x, y, z], at));
            Motion::Rigid(Isometry3::from_parts(
                Translation3::from(shift),
                UnitQuaternion::identity(),
            ))
            .after(&initial)
        };
        search(
            self,
            target,
            &sampling.icp,
            sampling.early_stop_fitness_score,
            x.count * y.count * z.count,
            start,
        )
    }
}

/// The grid point at `at` in grid order: x outermost, z innermost.
fn grid_point([x, y, z]: [Axis; 3], at: usize) -> [f64; 3] {
    [
        x.value(at / (y.count * z.count)),
        y.value(at / z.count % y.count),
        z.value(at % z.count),
    ]
}

/// ICP from `start(0)`, ..., `start(count - 1)` in waves of [`WAVE`]: the
/// first whose fitness reaches `early_stop` in that order, else the best
/// (the first among equals). A start with too few correspondences is
/// passed over.
fn search(
    source: &PointCloud,
    target: &PointCloud,
    icp: &PointToPointIcp,
    early_stop: f64,
    count: usize,
    start: impl Fn(usize) -> Motion + Sync,
) -> Result<Registration> {
    if !(0.0..=1.0).contains(&early_stop) {
        return Err(Error::parameter(
            "early_stop_fitness_score",
            format!("must be in [0, 1], got {early_stop}"),
        ));
    }
    let criteria = icp.criteria()?;
    let indexed = Target::new(target)?;
    if source.is_empty() {
        return Err(Error::EmptyCloud {
            operation: "sampled ICP",
        });
    }
    let mut best: Option<Registration> = None;
    for first in (0..count).step_by(WAVE) {
        let wave: Vec<usize> = (first..count.min(first + WAVE)).collect();
        let fits = parallel::map_parts(wave, |_, at: usize| {
            let from_start = icp.clone().initial_transformation_matrix(start(at));
            match point_to_point_on(&indexed, source, &from_start, &criteria) {
                Err(Error::Registration { .. }) => Ok(None),
                other => other.map(Some),
            }
        });
        for fit in fits {
            let Some(fit) = fit? else { continue };
            if fit.fitness >= early_stop {
                return Ok(fit);
            }
            if best.is_none_or(|best| fit.fitness > best.fitness) {
                best = Some(fit);
            }
        }
    }
    best.ok_or_else(|| Error::Registration {
        method: "sampled ICP",
        reason: format!(
            "none of the {count} starts has 3 source points within max_correspondence_distance {} of the target",
            criteria.distance()
        ),
    })
}
