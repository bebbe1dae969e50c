//! The SDK's registration skills: each returns the 4x4 matrix row by row,
//! with the SDK's identity fallback where its docs state one. The
//! idiomatic methods they call return the [`Registration`] with its fit.

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::registration::Registration;
use crate::registration::icp::PointToPointIcp;
use crate::registration::motion::Motion;
use crate::registration::plane_icp::{PointToPlaneIcp, RobustKernel};
use crate::registration::sampling::{RotationSampling, TranslationSampling};

/// A 4x4 matrix row by row.
pub(super) type Rows = [[f64; 4]; 4];

/// The identity, the SDK's answer when a fit is poor or impossible.
const IDENTITY: Rows = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// `min_fitness_score` must lie in `[0, 1]`, as the SDK checks.
pub(super) fn check_min_fitness(min_fitness_score: f64) -> Result<()> {
    if (0.0..=1.0).contains(&min_fitness_score) {
        Ok(())
    } else {
        Err(Error::parameter(
            "min_fitness_score",
            format!("must be in [0, 1], got {min_fitness_score}"),
        ))
    }
}

/// The matrix of `fit`, or the identity when it is below `min_fitness_score`
/// or no fit was possible: the SDK's fallback.
pub(super) fn or_identity(fit: Result<Registration>, min_fitness_score: f64) -> Result<Rows> {
    match fit {
        Ok(fit) if fit.fitness >= min_fitness_score => Ok(fit.rows()),
        Ok(_) | Err(Error::Registration { .. }) => Ok(IDENTITY),
        Err(error) => Err(error),
    }
}

/// The point-to-point ICP of the SDK's parameters.
fn point_to_point(
    initial_transformation_matrix: Rows,
    max_iterations: usize,
    max_correspondence_distance: f64,
    estimate_scaling: bool,
) -> Result<PointToPointIcp> {
    Ok(PointToPointIcp::new(max_correspondence_distance)
        .initial_transformation_matrix(Motion::from_rows(initial_transformation_matrix)?)
        .max_iterations(max_iterations)
        .estimate_scaling(estimate_scaling))
}

/// The motion `initial_transformation_matrix` followed by the translation
/// taking the moved source centroid onto the target's (f64 centroids): the
/// whole motion, where the SDK leaves unsaid whether the initial matrix is
/// included. See [`PointCloud::centroid_translation_to`].
///
/// # Errors
/// `initial_transformation_matrix` not a rigid motion or a similarity (see
/// [`Motion::from_rows`]); an empty cloud or a non-finite position.
///
/// ```
/// use vitreous::{PointCloud, register_point_clouds_using_centroid_translation};
///
/// let source = PointCloud::from(vec![[0.0f32; 3], [2.0, 0.0, 0.0]]);
/// let target = PointCloud::from(vec![[5.0f32, 0.0, 0.0], [7.0, 0.0, 0.0]]);
/// let eye = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
/// let rows = register_point_clouds_using_centroid_translation(&source, &target, eye)?;
/// assert_eq!(rows[0][3], 5.0);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn register_point_clouds_using_centroid_translation(
    source_point_cloud: &PointCloud,
    target_point_cloud: &PointCloud,
    initial_transformation_matrix: Rows,
) -> Result<Rows> {
    let initial = Motion::from_rows(initial_transformation_matrix)?;
    Ok(source_point_cloud
        .centroid_translation_to(target_point_cloud, initial)?
        .rows())
}

/// Point-to-point ICP from `initial_transformation_matrix` (included in
/// the result), scale estimated too with `estimate_scaling` (which the SDK
/// does not support). As the SDK, the identity when the final fitness is
/// below `min_fitness_score` or no fit is possible. See
/// [`PointCloud::register_point_to_point`] and [`PointToPointIcp`]. SDK
/// defaults: `max_iterations = 50`, `max_correspondence_distance = 20`,
/// `estimate_scaling = false`, `min_fitness_score = 0.5`.
///
/// # Errors
/// A parameter out of range (`min_fitness_score` outside `[0, 1]`, see
/// also [`PointToPointIcp`]); an empty cloud or a non-finite position.
///
/// ```
/// use vitreous::{register_point_clouds_using_point_to_point_icp, synthetic};
///
/// let scene = synthetic::tabletop_cans(5_000, 1);
/// let eye = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
/// let rows = register_point_clouds_using_point_to_point_icp(&scene, &scene, eye, 50, 20.0, false, 0.5)?;
/// assert!((rows[0][0] - 1.0).abs() < 1e-9);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn register_point_clouds_using_point_to_point_icp(
    source_point_cloud: &PointCloud,
    target_point_cloud: &PointCloud,
    initial_transformation_matrix: Rows,
    max_iterations: usize,
    max_correspondence_distance: f64,
    estimate_scaling: bool,
    min_fitness_score: f64,
) -> Result<Rows> {
    check_min_fitness(min_fitness_score)?;
    let icp = point_to_point(
        initial_transformation_matrix,
        max_iterations,
        max_correspondence_distance,
        estimate_scaling,
    )?;
    or_identity(
        source_point_cloud.register_point_to_point(target_point_cloud, &icp),
        min_fitness_score,
    )
}

/// Point-to-plane ICP from `initial_transformation_matrix` (included in
/// the result); the target's normals are used, or estimated from at most
/// `normal_max_neighbors` points within `normal_search_radius`. With
/// `use_robust_kernel`, `loss_type` names the kernel (`"tukey_loss"`,
/// `"huber_loss"` or `"cauchy_loss"`, all three working, where the SDK
/// fails on the last two) at the scale `noise_standard_deviation`, which
/// must then be `> 0`. `loss_type` is checked even without the kernel, so a
/// misspelt name never passes unseen. The SDK falls back to the identity
/// below a fitness it does not state: here the identity only when no fit
/// is possible, and the fit's fitness is for the caller to judge through
/// [`PointCloud::register_point_to_plane`]. SDK defaults: `max_iterations
/// = 50`, `max_correspondence_distance = 50`, `normal_max_neighbors = 30`,
/// `normal_search_radius = 0.05`, `use_robust_kernel = false`, `loss_type =
/// "tukey_loss"`, `noise_standard_deviation = 0`.
///
/// # Errors
/// A parameter out of range (see [`PointToPlaneIcp`]), an unknown
/// `loss_type`; an empty cloud, a non-finite position or target normal.
///
/// ```
/// use vitreous::{register_point_clouds_using_point_to_plane_icp, synthetic};
///
/// let scene = synthetic::tabletop_cans(5_000, 1);
/// let eye = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
/// let rows = register_point_clouds_using_point_to_plane_icp(&scene, &scene, eye, 50, 50.0, 30, 20.0, true, "huber_loss", 2.0)?;
/// assert!((rows[2][2] - 1.0).abs() < 1e-9);
/// assert!(register_point_clouds_using_point_to_plane_icp(&scene, &scene, eye, 50, 50.0, 30, 20.0, true, "l2", 2.0).is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
#[allow(clippy::too_many_arguments)]
pub fn register_point_clouds_using_point_to_plane_icp(
    source_point_cloud: &PointCloud,
    target_point_cloud: &PointCloud,
    initial_transformation_matrix: Rows,
    max_iterations: usize,
    max_correspondence_distance: f64,
    normal_max_neighbors: usize,
    normal_search_radius: f64,
    use_robust_kernel: bool,
    loss_type: &str,
    noise_standard_deviation: f64,
) -> Result<Rows> {
    let kernel = RobustKernel::from_name(loss_type)?;
    let icp = PointToPlaneIcp::new(max_correspondence_distance)
        .initial_transformation_matrix(Motion::from_rows(initial_transformation_matrix)?)
        .max_iterations(max_iterations)
        .normal_max_neighbors(normal_max_neighbors)
        .normal_search_radius(normal_search_radius)
        .robust_kernel(use_robust_kernel.then_some(kernel))
        .noise_standard_deviation(noise_standard_deviation);
    or_identity(
        source_point_cloud.register_point_to_plane(target_point_cloud, &icp),
        0.0,
    )
}

/// Point-to-point ICP from each start of a grid of rotations about the
/// moved source centroid (extrinsic X, Y, Z; each angle from its min,
/// inclusive, to its max, exclusive, in degrees), the first reaching
/// `early_stop_fitness_score` in grid order or else the best. As the SDK,
/// the identity when the best fitness is below `min_fitness_score` or no
/// start gives a fit. See [`RotationSampling`]. SDK defaults: steps 20,
/// ranges 0 to 180, `early_stop_fitness_score = 0.5`, `min_fitness_score =
/// 0.9`, `max_iterations = 50`, `max_correspondence_distance = 0.02`,
/// `estimate_scaling = false`.
///
/// # Errors
/// A parameter out of range (see [`RotationSampling`]; `min_fitness_score`
/// outside `[0, 1]`); an empty cloud or a non-finite position.
///
/// ```
/// use vitreous::{register_point_clouds_using_rotation_sampler_icp, synthetic};
///
/// let scene = synthetic::tabletop_cans(2_000, 1);
/// let eye = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
/// let rows = register_point_clouds_using_rotation_sampler_icp(
///     &scene, &scene, eye, 20.0, 20.0, 20.0, 0.0, 180.0, 0.0, 180.0, 0.0, 180.0, 0.5, 0.9, 50, 20.0, false,
/// )?;
/// assert!((rows[1][1] - 1.0).abs() < 1e-9);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[allow(clippy::too_many_arguments)]
pub fn register_point_clouds_using_rotation_sampler_icp(
    source_point_cloud: &PointCloud,
    target_point_cloud: &PointCloud,
    initial_transformation_matrix: Rows,
    x_step_size_deg: f64,
    y_step_size_deg: f64,
    z_step_size_deg: f64,
    x_min_deg: f64,
    x_max_deg: f64,
    y_min_deg: f64,
    y_max_deg: f64,
    z_min_deg: f64,
    z_max_deg: f64,
    early_stop_fitness_score: f64,
    min_fitness_score: f64,
    max_iterations: usize,
    max_correspondence_distance: f64,
    estimate_scaling: bool,
) -> Result<Rows> {
    check_min_fitness(min_fitness_score)?;
    let icp = point_to_point(
        initial_transformation_matrix,
        max_iterations,
        max_correspondence_distance,
        estimate_scaling,
    )?;
    let sampling = RotationSampling::new(max_correspondence_distance)
        .icp(icp)
        .x_step_size_deg(x_step_size_deg)
        .y_step_size_deg(y_step_size_deg)
        .z_step_size_deg(z_step_size_deg)
        .x_min_deg(x_min_deg)
        .x_max_deg(x_max_deg)
        .y_min_deg(y_min_deg)
        .y_max_deg(y_max_deg)
        .z_min_deg(z_min_deg)
        .z_max_deg(z_max_deg)
        .early_stop_fitness_score(early_stop_fitness_score);
    or_identity(
        source_point_cloud.register_by_rotation_sampling(target_point_cloud, &sampling),
        min_fitness_score,
    )
}

/// Point-to-point ICP from each start of a grid of translations added
/// after `initial_transformation_matrix` (each coordinate from its min to
/// its max in `step_size`, both ends inclusive), the first reaching
/// `early_stop_fitness_score` in grid order or else the best. As the SDK,
/// the identity when the best fitness is below `min_fitness_score` or no
/// start gives a fit. See [`TranslationSampling`]. SDK defaults:
/// `step_size = 0.001`, ranges -0.01 to 0.01, `early_stop_fitness_score =
/// 0.5`, `min_fitness_score = 0.9`, `max_iterations = 50`,
/// `max_correspondence_distance = 0.02`, `estimate_scaling = false`.
///
/// # Errors
/// As [`register_point_clouds_using_rotation_sampler_icp`], with the
/// parameters of [`TranslationSampling`].
///
/// ```
/// use vitreous::{register_point_clouds_using_cuboid_translation_sampler_icp, synthetic};
///
/// let scene = synthetic::tabletop_cans(2_000, 1);
/// let eye = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
/// let rows = register_point_clouds_using_cuboid_translation_sampler_icp(
///     &scene, &scene, eye, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, 0.5, 0.9, 50, 20.0, false,
/// )?;
/// assert!(rows[0][3].abs() < 1e-6);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[allow(clippy::too_many_arguments)]
pub fn register_point_clouds_using_cuboid_translation_sampler_icp(
    source_point_cloud: &PointCloud,
    target_point_cloud: &PointCloud,
    initial_transformation_matrix: Rows,
    step_size: f64,
    x_min: f64,
    x_max: f64,
    y_min: f64,
    y_max: f64,
    z_min: f64,
    z_max: f64,
    early_stop_fitness_score: f64,
    min_fitness_score: f64,
    max_iterations: usize,
    max_correspondence_distance: f64,
    estimate_scaling: bool,
) -> Result<Rows> {
    check_min_fitness(min_fitness_score)?;
    let icp = point_to_point(
        initial_transformation_matrix,
        max_iterations,
        max_correspondence_distance,
        estimate_scaling,
    )?;
    let sampling = TranslationSampling::new(max_correspondence_distance)
        .icp(icp)
        .step_size(step_size)
        .x_min(x_min)
        .x_max(x_max)
        .y_min(y_min)
        .y_max(y_max)
        .z_min(z_min)
        .z_max(z_max)
        .early_stop_fitness_score(early_stop_fitness_score);
    or_identity(
        source_point_cloud.register_by_translation_sampling(target_point_cloud, &sampling),
        min_fitness_score,
    )
}
