//! Voxel downsampling and statistical outlier removal under the SDK's names.

use crate::cloud::PointCloud;
use crate::error::Result;
use crate::outliers::OutlierRemoval;

/// One point per occupied voxel of edge `voxel_size`, at the centroid of its
/// points. See [`PointCloud::voxel_downsample`].
///
/// # Errors
/// `voxel_size` not finite, `<= 0`, or too small for the cloud's extent; a
/// non-finite position.
///
/// ```
/// use vitreous::{filter_point_cloud_using_voxel_downsampling, synthetic};
///
/// let scene = synthetic::engine_parts(20_000, 2);
/// let down = filter_point_cloud_using_voxel_downsampling(&scene, 10.0)?;
/// assert!(down.len() < scene.len() / 4);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn filter_point_cloud_using_voxel_downsampling(
    point_cloud: &PointCloud,
    voxel_size: f64,
) -> Result<PointCloud> {
    point_cloud.voxel_downsample(voxel_size)
}

/// Drops the points whose mean distance to their `num_neighbors` nearest
/// neighbours exceeds the global mean by more than `standard_deviation_ratio`
/// (sample) standard deviations. See [`PointCloud::statistical_inlier_indices`].
///
/// # Errors
/// `num_neighbors` 0 or not below the point count, `standard_deviation_ratio`
/// not finite or `<= 0`, or a non-finite position.
///
/// ```
/// use vitreous::{filter_point_cloud_using_statistical_outlier_removal, synthetic};
///
/// let scene = synthetic::tabletop_cans(5_000, 3);
/// let clean = filter_point_cloud_using_statistical_outlier_removal(&scene, 20, 2.0)?;
/// assert!(clean.len() < scene.len() && clean.len() > scene.len() * 9 / 10);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn filter_point_cloud_using_statistical_outlier_removal(
    point_cloud: &PointCloud,
    num_neighbors: usize,
    standard_deviation_ratio: f64,
) -> Result<PointCloud> {
    point_cloud.remove_statistical_outliers(&OutlierRemoval::new(num_neighbors, standard_deviation_ratio))
}
