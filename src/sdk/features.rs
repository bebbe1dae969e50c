//! The SDK's descriptor skills: FPFH features.

use crate::cloud::PointCloud;
use crate::error::Result;
use crate::features::descriptors::Descriptors;
use crate::features::fpfh::Fpfh;

/// One 33-bin FPFH descriptor per point of `point_cloud`, rows in cloud
/// order (the SDK's `(N, 33)` array). Normals the cloud has are used;
/// without them they are estimated from at most `normal_max_neighbors`
/// points within `normal_radius`, facing the origin. See
/// [`PointCloud::fpfh_features`] for the definition (Open3D's). SDK
/// defaults: `normal_radius = 0.02`, `normal_max_neighbors = 20`,
/// `feature_radius = 0.05`, `feature_max_neighbors = 30`.
///
/// # Errors
/// A radius not finite and positive, `normal_max_neighbors` below 3,
/// `feature_max_neighbors` 0, a non-finite position or normal, an empty
/// cloud.
///
/// ```
/// use vitreous::{extract_point_cloud_features_using_fpfh, synthetic};
///
/// let scene = synthetic::tabletop_cans(5_000, 2);
/// let features = extract_point_cloud_features_using_fpfh(&scene, 10.0, 20, 25.0, 30)?;
/// assert_eq!((features.len(), features.dimension()), (scene.len(), 33));
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn extract_point_cloud_features_using_fpfh(
    point_cloud: &PointCloud,
    normal_radius: f64,
    normal_max_neighbors: usize,
    feature_radius: f64,
    feature_max_neighbors: usize,
) -> Result<Descriptors> {
    point_cloud.fpfh_features(
        &Fpfh::new()
            .normal_radius(normal_radius)
            .normal_max_neighbors(normal_max_neighbors)
            .feature_radius(feature_radius)
            .feature_max_neighbors(feature_max_neighbors),
    )
}
