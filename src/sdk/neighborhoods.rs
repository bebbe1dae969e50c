//! Skills on neighbourhoods under the SDK's names: radius outliers, cloud
//! subtraction, the principal axis around a point, DBSCAN clusters and the
//! density-jump split.

use nalgebra::Vector3;

use crate::cloud::PointCloud;
use crate::cluster::dbscan::Dbscan;
use crate::cluster::density_jump::DensityJump;
use crate::error::Result;
use crate::outliers::RadiusOutlierRemoval;

/// Drops the points with fewer than `num_points` *other* points within
/// `neighborhood_radius` (inclusive). The point itself is not counted, as
/// the SDK's docstring says; Open3D's `remove_radius_outlier` counts it (see
/// [`RadiusOutlierRemoval::query_self`] for its convention). See
/// [`PointCloud::radius_inlier_indices`].
///
/// # Errors
/// `num_points` 0, `neighborhood_radius` not finite and positive, a
/// non-finite position.
///
/// ```
/// use vitreous::{filter_point_cloud_using_radius_outlier_removal, synthetic};
///
/// let scene = synthetic::tabletop_cans(10_000, 3);
/// let kept = filter_point_cloud_using_radius_outlier_removal(&scene, 5, 10.0)?;
/// assert!(kept.len() < scene.len() && kept.len() > scene.len() * 8 / 10);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn filter_point_cloud_using_radius_outlier_removal(
    point_cloud: &PointCloud,
    num_points: usize,
    neighborhood_radius: f64,
) -> Result<PointCloud> {
    point_cloud.remove_radius_outliers(&RadiusOutlierRemoval::new(num_points, neighborhood_radius))
}

/// Removes every point of `point_cloud1` within `distance_threshold`
/// (inclusive, by the f64 distance; the SDK does not say) of some point of
/// `point_cloud2`, keeping the order and every attribute of `point_cloud1`.
/// The SDK's default threshold is `2.0e-4`. See
/// [`PointCloud::indices_away_from`].
///
/// # Errors
/// `distance_threshold` not finite and positive; a non-finite position in
/// either cloud.
///
/// ```
/// use vitreous::{PointCloud, subtract_point_clouds};
///
/// let scene = PointCloud::from(vec![[0.0f32; 3], [1.0, 0.0, 0.0]]);
/// let known = PointCloud::from(vec![[1.0f32, 0.0, 0.0]]);
/// assert_eq!(subtract_point_clouds(&scene, &known, 2.0e-4)?.len(), 1);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn subtract_point_clouds(
    point_cloud1: &PointCloud,
    point_cloud2: &PointCloud,
    distance_threshold: f64,
) -> Result<PointCloud> {
    point_cloud1.subtracted(point_cloud2, distance_threshold)
}

/// The unit direction of largest variance of the points within
/// `neighborhood_radius` of `reference_point` (the SDK's defaults: `1` and
/// the origin), its largest-magnitude component positive (the SDK states no
/// sign). See [`PointCloud::principal_axis_within_radius`].
///
/// # Errors
/// `neighborhood_radius` not finite and positive or holding fewer than 3
/// points (saying how many); `reference_point` not finite; a non-finite
/// position.
///
/// ```
/// use vitreous::{estimate_principal_axis_within_radius, synthetic};
///
/// let scene = synthetic::tabletop_cans(20_000, 3);
/// let centre = vitreous::calculate_point_cloud_centroid(&scene)?;
/// let axis = estimate_principal_axis_within_radius(&scene, 100.0, centre.into())?;
/// assert!((axis.norm() - 1.0).abs() < 1e-12);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn estimate_principal_axis_within_radius(
    point_cloud: &PointCloud,
    neighborhood_radius: f64,
    reference_point: [f64; 3],
) -> Result<Vector3<f64>> {
    point_cloud.principal_axis_within_radius(reference_point, neighborhood_radius)
}

/// The DBSCAN clusters of `point_cloud`, one cloud each (attributes kept,
/// noise dropped), numbered as [`PointCloud::dbscan_labels`] numbers them;
/// a point is core with at least `min_points` points within `max_distance`,
/// itself included. When every point is noise the SDK returns the whole
/// input as its one cluster, and so does this function;
/// [`PointCloud::dbscan_clusters`] returns no clusters then. SDK defaults:
/// `max_distance = 0.5`, `min_points = 10`.
///
/// # Errors
/// `max_distance` not finite and positive, `min_points` 0, an empty cloud,
/// a non-finite position.
///
/// ```
/// use vitreous::{PointCloud, cluster_point_cloud_using_dbscan};
///
/// let sparse = PointCloud::from(vec![[0.0f32; 3], [5.0, 0.0, 0.0], [10.0, 0.0, 0.0]]);
/// let clusters = cluster_point_cloud_using_dbscan(&sparse, 0.5, 2)?;
/// assert_eq!(clusters.len(), 1);
/// assert_eq!(clusters[0].len(), 3, "all noise: the input, whole");
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn cluster_point_cloud_using_dbscan(
    point_cloud: &PointCloud,
    max_distance: f64,
    min_points: usize,
) -> Result<Vec<PointCloud>> {
    let clusters = point_cloud.dbscan_clusters(&Dbscan::new(max_distance, min_points))?;
    if clusters.is_empty() {
        return Ok(vec![point_cloud.clone()]);
    }
    Ok(clusters)
}

/// The two sides of the largest density jump of `point_cloud` along
/// `projection_axis`, smaller projections first (exactly two clouds,
/// attributes kept, either possibly empty). The SDK does not say how the
/// jump is found; [`DensityJump`] states the method (kNN densities within
/// the radius, a step detector on their logarithm ordered along the axis).
/// `is_point_cloud_linear = true`, which fails in the SDK, measures the
/// density along the axis. SDK defaults: `num_nearest_neighbors = 12`,
/// `neighborhood_radius = 0.001`, `is_point_cloud_linear = false`.
///
/// # Errors
/// `projection_axis` zero or not finite, `num_nearest_neighbors` 0,
/// `neighborhood_radius` not finite and positive, fewer than 2 points, a
/// non-finite position.
///
/// ```
/// use vitreous::{PointCloud, cluster_point_cloud_based_on_density_jump};
///
/// // 8 points per unit up to z = 10, then 40 per unit.
/// let stack: Vec<[f32; 3]> = (0..80).map(|i| [0.0, 0.0, i as f32 / 8.0])
///     .chain((0..200).map(|i| [0.0, 0.0, 10.0 + i as f32 / 40.0])).collect();
/// let [low, high] = cluster_point_cloud_based_on_density_jump(&PointCloud::from(stack), [0.0, 0.0, 1.0].into(), 12, 2.0, true)?;
/// assert_eq!((low.len(), high.len()), (80, 200));
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn cluster_point_cloud_based_on_density_jump(
    point_cloud: &PointCloud,
    projection_axis: Vector3<f64>,
    num_nearest_neighbors: usize,
    neighborhood_radius: f64,
    is_point_cloud_linear: bool,
) -> Result<[PointCloud; 2]> {
    point_cloud.split_at_density_jump(
        &DensityJump::new(projection_axis)
            .num_nearest_neighbors(num_nearest_neighbors)
            .neighborhood_radius(neighborhood_radius)
            .is_point_cloud_linear(is_point_cloud_linear),
    )
}
