//! The SDK's global registration skills, which need no start near the
//! answer: each returns the 4x4 matrix row by row. The idiomatic methods
//! they call return the fit as well.

use crate::cloud::PointCloud;
use crate::error::Result;
use crate::registration::fgr::FastGlobalRegistration;
use crate::registration::motion::Motion;
use crate::registration::teaser::TeaserPlusPlus;
use crate::sdk::registration::{Rows, check_min_fitness, or_identity};

/// Fast Global Registration (Zhou, Park and Koltun 2016) on FPFH
/// correspondences, from `initial_transformation_matrix` (included in the
/// result). `max_correspondence_distance` is the final scale of FGR's
/// penalty in the clouds' units, and the distance of the fitness (see
/// [`FastGlobalRegistration`] for why, where the SDK's wording is
/// confused). As the SDK, the identity when the fitness is below
/// `min_fitness_score`, a cloud has fewer than 3 points or the features
/// give fewer than 3 correspondences; `min_fitness_score` is checked to lie
/// in `[0, 1]`, as the SDK's ICP skills check it (the SDK does not check it
/// here). See [`PointCloud::register_fast_global`]. SDK defaults:
/// `normal_radius = 0.02`, `normal_max_neighbors = 20`, `feature_radius =
/// 0.05`, `feature_max_neighbors = 30`, `min_fitness_score = 0.3`,
/// `max_correspondence_distance = 0.015`.
///
/// # Errors
/// A parameter out of range (see [`FastGlobalRegistration`] and
/// [`crate::Fpfh`]); an empty cloud or a non-finite position or normal.
///
/// ```
/// use vitreous::{register_point_clouds_using_fast_global_registration, synthetic};
///
/// let scene = synthetic::tabletop_cans(10_000, 1);
/// let eye = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
/// let rows = register_point_clouds_using_fast_global_registration(&scene, &scene, eye, 20.0, 20, 40.0, 30, 0.3, 2.0)?;
/// assert!((rows[0][0] - 1.0).abs() < 1e-6 && rows[0][3].abs() < 0.1);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[allow(clippy::too_many_arguments)]
pub fn register_point_clouds_using_fast_global_registration(
    source_point_cloud: &PointCloud,
    target_point_cloud: &PointCloud,
    initial_transformation_matrix: Rows,
    normal_radius: f64,
    normal_max_neighbors: usize,
    feature_radius: f64,
    feature_max_neighbors: usize,
    min_fitness_score: f64,
    max_correspondence_distance: f64,
) -> Result<Rows> {
    check_min_fitness(min_fitness_score)?;
    let fgr = FastGlobalRegistration::new(max_correspondence_distance)
        .initial_transformation_matrix(Motion::from_rows(initial_transformation_matrix)?)
        .normal_radius(normal_radius)
        .normal_max_neighbors(normal_max_neighbors)
        .feature_radius(feature_radius)
        .feature_max_neighbors(feature_max_neighbors);
    or_identity(
        source_point_cloud.register_fast_global(target_point_cloud, &fgr),
        min_fitness_score,
    )
}

/// TEASER++ (Yang, Shi and Carlone 2020) on FPFH correspondences, from
/// `initial_transformation_matrix` (included in the result): the 4x4
/// matrix, which is what the SDK's code returns (its annotation says a
/// tuple with the correspondences, fitness and RMSE, its docstring a
/// matrix "found by FGR"; [`PointCloud::register_teaser`] returns all of
/// them). The SDK states no identity fallback, and there is none: too few
/// consistent correspondences is an error. `noise_bound` is in the clouds'
/// units; see [`TeaserPlusPlus`] for every step and for
/// `use_absolute_scale`, which changes nothing. SDK defaults:
/// `normal_radius = 0.02`, `normal_max_neighbors = 20`, `feature_radius =
/// 0.05`, `feature_max_neighbors = 30`, `use_absolute_scale = false`,
/// `use_crosscheck = true`, `use_tuple_test = true`, `tuple_scale = 0.95`,
/// `max_correspondences = 1000`, `noise_bound = 0.01`, `cbar2 = 1`,
/// `estimate_scaling = false`, `rotation_gnc_factor = 1.4`,
/// `rotation_max_iterations = 100`, `rotation_cost_threshold = 1e-12`.
///
/// # Errors
/// A parameter out of range (see [`TeaserPlusPlus`] and [`crate::Fpfh`]);
/// an empty cloud or a non-finite position or normal;
/// [`crate::Error::Registration`] when a cloud has fewer than 3 points or
/// fewer than 3 correspondences are consistent.
///
/// ```
/// use vitreous::{register_point_clouds_using_teaserplusplus, synthetic};
///
/// let scene = synthetic::tabletop_cans(10_000, 1);
/// let eye = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
/// let rows = register_point_clouds_using_teaserplusplus(
///     &scene, &scene, eye, 20.0, 20, 40.0, 30, false, true, true, 0.95, 1000, 2.0, 1.0, false, 1.4, 100, 1e-12,
/// )?;
/// assert!((rows[1][1] - 1.0).abs() < 1e-6 && rows[1][3].abs() < 0.1);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[allow(clippy::too_many_arguments)]
pub fn register_point_clouds_using_teaserplusplus(
    source_point_cloud: &PointCloud,
    target_point_cloud: &PointCloud,
    initial_transformation_matrix: Rows,
    normal_radius: f64,
    normal_max_neighbors: usize,
    feature_radius: f64,
    feature_max_neighbors: usize,
    use_absolute_scale: bool,
    use_crosscheck: bool,
    use_tuple_test: bool,
    tuple_scale: f64,
    max_correspondences: usize,
    noise_bound: f64,
    cbar2: f64,
    estimate_scaling: bool,
    rotation_gnc_factor: f64,
    rotation_max_iterations: usize,
    rotation_cost_threshold: f64,
) -> Result<Rows> {
    let teaser = TeaserPlusPlus::new(noise_bound)
        .initial_transformation_matrix(Motion::from_rows(initial_transformation_matrix)?)
        .normal_radius(normal_radius)
        .normal_max_neighbors(normal_max_neighbors)
        .feature_radius(feature_radius)
        .feature_max_neighbors(feature_max_neighbors)
        .use_absolute_scale(use_absolute_scale)
        .use_crosscheck(use_crosscheck)
        .use_tuple_test(use_tuple_test)
        .tuple_scale(tuple_scale)
        .max_correspondences(max_correspondences)
        .cbar2(cbar2)
        .estimate_scaling(estimate_scaling)
        .rotation_gnc_factor(rotation_gnc_factor)
        .rotation_max_iterations(rotation_max_iterations)
        .rotation_cost_threshold(rotation_cost_threshold);
    Ok(source_point_cloud
        .register_teaser(target_point_cloud, &teaser)?
        .registration
        .rows())
}
