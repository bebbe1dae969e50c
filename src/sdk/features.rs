//! The SDK's descriptor skills: FPFH features and their matching.

use nalgebra::Point3;

use crate::cloud::PointCloud;
use crate::error::Result;
use crate::features::descriptors::Descriptors;
use crate::features::fpfh::Fpfh;
use crate::features::matching::{FeatureMatching, check_points};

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

/// The `(source_index, target_index)` correspondences of the nearest
/// descriptors (exact, any dimension), in ascending source index: mutual
/// ones with `cross_check`, those of consistent triples with `tuple_test`
/// (which needs both point sets, one point per descriptor), at most
/// `max_correspondences` (the nearest descriptors kept). See
/// [`FeatureMatching`] for every choice the SDK leaves open; the tuple
/// test draws from the default seed. SDK defaults: `cross_check = true`,
/// `tuple_test = false`, `tuple_scale = 0.95`, `max_correspondences =
/// 1000`.
///
/// # Errors
/// Empty descriptors or of different dimensions, `tuple_scale` outside
/// `(0, 1]`, `max_correspondences` 0, the tuple test without both point
/// sets, points given whose count differs from their descriptors' or which
/// are not finite.
///
/// ```
/// use vitreous::{Descriptors, match_features_using_kdtree};
///
/// let source = Descriptors::from_rows(&[[0.0f32, 1.0], [4.0, 4.0]])?;
/// let target = Descriptors::from_rows(&[[4.0f32, 3.9], [0.1, 1.0]])?;
/// let pairs = match_features_using_kdtree(&source, &target, None, None, true, false, 0.95, 1000)?;
/// assert_eq!(pairs, [(0, 1), (1, 0)]);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[allow(clippy::too_many_arguments)]
pub fn match_features_using_kdtree(
    source_features: &Descriptors,
    target_features: &Descriptors,
    source_points: Option<&[Point3<f32>]>,
    target_points: Option<&[Point3<f32>]>,
    cross_check: bool,
    tuple_test: bool,
    tuple_scale: f64,
    max_correspondences: usize,
) -> Result<Vec<(usize, usize)>> {
    let matching = FeatureMatching::new()
        .cross_check(cross_check)
        .tuple_test(tuple_test)
        .tuple_scale(tuple_scale)
        .max_correspondences(max_correspondences);
    // A lone point set is still checked, as the SDK checks it; a pair is
    // checked by the matching.
    match (source_points, target_points) {
        (Some(points), None) => check_points("source_points", points, source_features.len())?,
        (None, Some(points)) => check_points("target_points", points, target_features.len())?,
        _ => {}
    }
    matching.matches(source_features, target_features, source_points.zip(target_points))
}
