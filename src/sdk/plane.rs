//! The plane family under the SDK's names: projection, plane filters, the
//! plane's normal, the centroid, RANSAC segmentation.

use nalgebra::{Point3, Vector3};

use crate::cloud::Partition;
use crate::cloud::PointCloud;
use crate::error::Result;
use crate::noise::{WhiteNoise, check_standard_deviation};
use crate::plane::PlaneSegmentation;
use crate::plane::{Plane, unit_normal};

/// Projects every point onto the plane through `point` with normal
/// `plane_normal` (any non-zero length). See [`PointCloud::project_onto_plane`].
///
/// With `add_white_noise`, N(0, σ²) noise of σ = `white_noise_standard_deviation`
/// is added to each coordinate, from a fresh seed each call as in the SDK (use
/// [`PointCloud::project_onto_plane`] with a [`WhiteNoise`] to choose the seed).
/// `white_noise_standard_deviation` must be finite and `>= 0` even when noise
/// is off, as the SDK checks it.
///
/// # Errors
/// `point`, `plane_normal` or `white_noise_standard_deviation` out of range,
/// or a non-finite position in `point_cloud`.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{PointCloud, project_point_cloud_to_plane_defined_by_point_normal};
///
/// let cloud = PointCloud::new(vec![Point3::new(3.0, 4.0, 5.0)]);
/// let flat = project_point_cloud_to_plane_defined_by_point_normal(
///     &cloud, [0.0, 0.0, 0.0], [0.0, 0.0, 1.0], false, 0.0)?;
/// assert_eq!(flat.positions()[0], Point3::new(3.0, 4.0, 0.0));
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn project_point_cloud_to_plane_defined_by_point_normal(
    point_cloud: &PointCloud,
    point: impl Into<Point3<f64>>,
    plane_normal: impl Into<Vector3<f64>>,
    add_white_noise: bool,
    white_noise_standard_deviation: f64,
) -> Result<PointCloud> {
    let plane = Plane::from_point_normal(point, plane_normal)?;
    point_cloud.project_onto_plane(
        &plane,
        fresh_noise(add_white_noise, white_noise_standard_deviation)?,
    )
}

/// Projects every point onto the plane `a x + b y + c z + d = 0` given by
/// `plane_coefficients` (normalised first). See [`PointCloud::project_onto_plane`].
///
/// Noise as in [`project_point_cloud_to_plane_defined_by_point_normal`].
///
/// # Errors
/// `plane_coefficients` or `white_noise_standard_deviation` out of range, or a
/// non-finite position in `point_cloud`.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{PointCloud, project_point_cloud_to_plane};
///
/// let cloud = PointCloud::new(vec![Point3::new(3.0, 4.0, 5.0)]);
/// let flat = project_point_cloud_to_plane(&cloud, [0.0, 0.0, 2.0, -2.0], false, 0.0)?;
/// assert_eq!(flat.positions()[0], Point3::new(3.0, 4.0, 1.0));
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn project_point_cloud_to_plane(
    point_cloud: &PointCloud,
    plane_coefficients: [f64; 4],
    add_white_noise: bool,
    white_noise_standard_deviation: f64,
) -> Result<PointCloud> {
    let plane = Plane::from_coefficients(plane_coefficients)?;
    point_cloud.project_onto_plane(
        &plane,
        fresh_noise(add_white_noise, white_noise_standard_deviation)?,
    )
}

/// Keeps the points within `distance_threshold` (inclusive, both sides) of the
/// plane `plane_coefficients`. See [`PointCloud::filter_by_plane_distance`].
///
/// # Errors
/// `plane_coefficients` or `distance_threshold` out of range, or a non-finite
/// position in `point_cloud`.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{PointCloud, filter_point_cloud_using_plane_proximity};
///
/// let cloud = PointCloud::new(vec![Point3::new(0.0, 0.0, 0.5), Point3::new(0.0, 0.0, 0.7)]);
/// let near = filter_point_cloud_using_plane_proximity(&cloud, [0.0, 0.0, 1.0, -0.5], 0.01)?;
/// assert_eq!(near.len(), 1);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn filter_point_cloud_using_plane_proximity(
    point_cloud: &PointCloud,
    plane_coefficients: [f64; 4],
    distance_threshold: f64,
) -> Result<PointCloud> {
    let plane = Plane::from_coefficients(plane_coefficients)?;
    point_cloud.filter_by_plane_distance(&plane, distance_threshold)
}

/// Keeps the points within `distance_threshold` (inclusive, both sides) of the
/// plane through `plane_point` with normal `plane_normal`. See
/// [`PointCloud::filter_by_plane_distance`].
///
/// # Errors
/// `plane_point`, `plane_normal` or `distance_threshold` out of range, or a
/// non-finite position in `point_cloud`.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{PointCloud, filter_point_cloud_using_plane_defined_by_point_normal_proximity};
///
/// let cloud = PointCloud::new(vec![Point3::new(0.0, 0.0, 1.0), Point3::new(5.0, 0.0, 0.0)]);
/// let near = filter_point_cloud_using_plane_defined_by_point_normal_proximity(
///     &cloud, [5.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.5)?;
/// assert_eq!(near.positions()[0].x, 5.0);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn filter_point_cloud_using_plane_defined_by_point_normal_proximity(
    point_cloud: &PointCloud,
    plane_point: impl Into<Point3<f64>>,
    plane_normal: impl Into<Vector3<f64>>,
    distance_threshold: f64,
) -> Result<PointCloud> {
    let plane = Plane::from_named_point_normal(plane_point.into(), "plane_point", plane_normal.into())?;
    point_cloud.filter_by_plane_distance(&plane, distance_threshold)
}

/// Keeps one side of the plane `plane_coefficients`: `a x + b y + c z + d >= 0`
/// (plane included) with `keep_positive_side`, `< 0` otherwise, on the
/// normalised plane. See [`PointCloud::filter_by_plane_side`].
///
/// # Errors
/// `plane_coefficients` out of range, or a non-finite position in `point_cloud`.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{PointCloud, filter_point_cloud_using_plane_splitting};
///
/// let cloud = PointCloud::new(vec![Point3::new(0.0, 0.0, 1.0), Point3::new(0.0, 0.0, -1.0)]);
/// let above = filter_point_cloud_using_plane_splitting(&cloud, [0.0, 0.0, 1.0, 0.0], true)?;
/// assert_eq!(above.positions()[0].z, 1.0);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn filter_point_cloud_using_plane_splitting(
    point_cloud: &PointCloud,
    plane_coefficients: [f64; 4],
    keep_positive_side: bool,
) -> Result<PointCloud> {
    let plane = Plane::from_coefficients(plane_coefficients)?;
    point_cloud.filter_by_plane_side(&plane, keep_positive_side)
}

/// The unit normal `[a, b, c] / |[a, b, c]|` of `plane_coefficients`.
///
/// # Errors
/// A zero, near-zero or non-finite `[a, b, c]` (the value `d` is not used and
/// may be anything finite or not).
///
/// ```
/// use vitreous::calculate_plane_normal;
///
/// let normal = calculate_plane_normal([0.0, 0.0, -2.0, 5.0])?;
/// assert_eq!(normal, nalgebra::Vector3::new(0.0, 0.0, -1.0));
/// assert!(calculate_plane_normal([0.0, 0.0, 0.0, 1.0]).is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn calculate_plane_normal(plane_coefficients: [f64; 4]) -> Result<Vector3<f64>> {
    let [a, b, c, _] = plane_coefficients;
    unit_normal(Vector3::new(a, b, c), "plane_coefficients")
}

/// The mean position of `point_cloud`. See [`PointCloud::centroid`].
///
/// # Errors
/// An empty cloud, or a non-finite position.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{PointCloud, calculate_point_cloud_centroid};
///
/// let cloud = PointCloud::new(vec![Point3::new(1.0, 1.0, 1.0), Point3::new(3.0, 3.0, 3.0)]);
/// assert_eq!(calculate_point_cloud_centroid(&cloud)?, Point3::new(2.0, 2.0, 2.0));
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn calculate_point_cloud_centroid(point_cloud: &PointCloud) -> Result<Point3<f64>> {
    point_cloud.centroid()
}

/// Finds the largest plane by RANSAC and returns its inliers (or, with
/// `keep_outliers`, every other point) and its coefficients `[a, b, c, d]`
/// (unit normal, `d >= 0`: facing the origin). See [`PointCloud::segment_plane`].
///
/// Uses the fixed seed [`PlaneSegmentation::SDK_SEED`] and stops
/// early at confidence [`PlaneSegmentation::SDK_CONFIDENCE`]
/// (at most `max_iterations` hypotheses), so the same call gives the same
/// plane every time. `num_initial_points > 3` fits each sample by least squares.
///
/// # Errors
/// `distance_threshold` not finite or `<= 0`, `num_initial_points` below 3
/// or above the point count, `max_iterations` 0, a non-finite position, or
/// no non-degenerate sample.
///
/// ```
/// use vitreous::{segment_point_cloud_using_plane, synthetic};
///
/// let scene = synthetic::engine_parts(10_000, 4);
/// let (floor, [a, b, c, d]) = segment_point_cloud_using_plane(&scene, 2.0, 3, 1000, false)?;
/// assert!(c.abs() > 0.999 && d.abs() < 2.0);
/// assert!(floor.len() > 4_000);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn segment_point_cloud_using_plane(
    point_cloud: &PointCloud,
    distance_threshold: f64,
    num_initial_points: usize,
    max_iterations: usize,
    keep_outliers: bool,
) -> Result<(PointCloud, [f64; 4])> {
    let params = PlaneSegmentation::new(distance_threshold)
        .sample_size(num_initial_points)
        .max_iterations(max_iterations)
        .seed(PlaneSegmentation::SDK_SEED)
        .confidence(PlaneSegmentation::SDK_CONFIDENCE);
    let fit = point_cloud.segment_plane(&params)?;
    let points = if keep_outliers {
        Partition::from_kept(fit.inliers, point_cloud.len()).removed
    } else {
        fit.inliers
    };
    Ok((point_cloud.select(&points)?, fit.plane.coefficients()))
}

/// The noise the SDK-named projections add: checked always, drawn from a
/// fresh seed when asked for.
fn fresh_noise(add_white_noise: bool, white_noise_standard_deviation: f64) -> Result<Option<WhiteNoise>> {
    check_standard_deviation(white_noise_standard_deviation)?;
    if !add_white_noise {
        return Ok(None);
    }
    let seed = rand::RngExt::random(&mut rand::rng());
    Ok(Some(WhiteNoise::new(white_noise_standard_deviation, seed)))
}
