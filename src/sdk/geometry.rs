//! Everyday geometry under the SDK's names: transforms, scaling, joining,
//! bounding boxes, box and pass-through crops, uniform downsampling, colour
//! and line segmentation.

use nalgebra::Point3;

use crate::boxes::Aabb;
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::segment::Line;
use crate::transform::AffineTransform;

/// Applies the 4x4 `transformation_matrix` (row-major, as numpy writes it)
/// to every position and normal. See [`PointCloud::transformed`] and
/// [`AffineTransform`] for what is accepted: any finite affine matrix with
/// an invertible linear part (judged relative to its scale), so scaling and
/// shear too, with normals carried by the inverse transpose.
///
/// # Errors
/// `transformation_matrix` not finite, projective (last row not
/// `[0, 0, 0, 1]`) or singular; a non-finite position in `point_cloud`.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{PointCloud, apply_transform_to_point_cloud};
///
/// let cloud = PointCloud::new(vec![Point3::new(1.0, 2.0, 3.0)]);
/// let moved = apply_transform_to_point_cloud(
///     &cloud,
///     [[1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]],
/// )?;
/// assert_eq!(moved.positions()[0], Point3::new(2.0, 2.0, 3.0));
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn apply_transform_to_point_cloud(
    point_cloud: &PointCloud,
    transformation_matrix: [[f64; 4]; 4],
) -> Result<PointCloud> {
    point_cloud.transformed(&AffineTransform::from_rows(transformation_matrix)?)
}

/// Scales every point about `center_point`: `c + s (p - c)`. See
/// [`PointCloud::scaled`].
///
/// # Errors
/// `scale_factor` not finite or `<= 0`, `center_point` not finite, or a
/// non-finite position in `point_cloud`.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{PointCloud, scale_point_cloud};
///
/// let cloud = PointCloud::new(vec![Point3::new(2.0, 0.0, 0.0)]);
/// let half = scale_point_cloud(&cloud, 0.5, [0.0, 0.0, 0.0])?;
/// assert_eq!(half.positions()[0].x, 1.0);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn scale_point_cloud(
    point_cloud: &PointCloud,
    scale_factor: f64,
    center_point: impl Into<Point3<f64>>,
) -> Result<PointCloud> {
    point_cloud.scaled(scale_factor, center_point)
}

/// `point_cloud1`'s points followed by `point_cloud2`'s. An attribute is
/// kept when both clouds have it and dropped otherwise (the SDK does not
/// say); [`PointCloud::concatenated`] also says which were dropped.
///
/// # Errors
/// A non-finite position in either cloud (as the SDK checks both).
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{PointCloud, add_point_clouds};
///
/// let a = PointCloud::new(vec![Point3::origin()]);
/// let b = PointCloud::new(vec![Point3::new(1.0, 1.0, 1.0)]);
/// assert_eq!(add_point_clouds(&a, &b)?.positions()[1], Point3::new(1.0, 1.0, 1.0));
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn add_point_clouds(point_cloud1: &PointCloud, point_cloud2: &PointCloud) -> Result<PointCloud> {
    crate::cloud::compaction::check_finite(point_cloud1.positions())?;
    crate::cloud::compaction::check_finite(point_cloud2.positions()).map_err(|error| match error {
        Error::NonFinitePoint { index, position } => Error::NonFinitePoint {
            index: point_cloud1.len() + index,
            position,
        },
        other => other,
    })?;
    Ok(point_cloud1.concatenated(point_cloud2).0)
}

/// The smallest axis-aligned box holding every point. See
/// [`PointCloud::axis_aligned_bounding_box`]; [`Aabb::to_sdk_box`] gives the
/// SDK's `[min_x, min_y, min_z, width, height, depth]`.
///
/// # Errors
/// An empty cloud, or a non-finite position.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{PointCloud, calculate_axis_aligned_bounding_box};
///
/// let cloud = PointCloud::new(vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 2.0, 3.0)]);
/// assert_eq!(calculate_axis_aligned_bounding_box(&cloud)?.to_sdk_box(), [0.0, 0.0, 0.0, 1.0, 2.0, 3.0]);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn calculate_axis_aligned_bounding_box(point_cloud: &PointCloud) -> Result<Aabb> {
    point_cloud.axis_aligned_bounding_box()
}

/// Keeps the points inside `bbox`, faces included (the SDK does not say),
/// in order with every attribute. See [`PointCloud::filter_by_box`].
///
/// # Errors
/// A non-finite position in `point_cloud`.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{Aabb, PointCloud, filter_point_cloud_using_bounding_box};
///
/// let cloud = PointCloud::new(vec![Point3::new(1.0, 1.0, 1.0), Point3::new(5.0, 1.0, 1.0)]);
/// let bbox = Aabb::from_xyzxyz([0.0, 0.0, 0.0, 2.0, 2.0, 2.0])?;
/// assert_eq!(filter_point_cloud_using_bounding_box(&cloud, &bbox)?.len(), 1);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn filter_point_cloud_using_bounding_box(point_cloud: &PointCloud, bbox: &Aabb) -> Result<PointCloud> {
    point_cloud.filter_by_box(bbox)
}

/// Keeps the points with `x_min <= x <= x_max`, `y_min <= y <= y_max` and
/// `z_min <= z <= z_max`, in order with every attribute. The SDK's defaults
/// are `-100` and `100` on every axis
/// ([`PASS_THROUGH_SDK_DEFAULTS`]).
///
/// # Errors
/// A bound that is not finite, or `min >= max` on an axis (strict, as the
/// SDK checks), naming the pair; a non-finite position in `point_cloud`.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{PointCloud, filter_point_cloud_using_pass_through_filter};
///
/// let cloud = PointCloud::new(vec![Point3::new(0.0, 0.0, 0.0), Point3::new(0.0, 0.0, 150.0)]);
/// let kept = filter_point_cloud_using_pass_through_filter(&cloud, -100.0, 100.0, -100.0, 100.0, -100.0, 100.0)?;
/// assert_eq!(kept.len(), 1);
/// assert!(filter_point_cloud_using_pass_through_filter(&cloud, 1.0, 1.0, -1.0, 1.0, -1.0, 1.0).is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
#[allow(clippy::too_many_arguments)]
pub fn filter_point_cloud_using_pass_through_filter(
    point_cloud: &PointCloud,
    x_min: f64,
    x_max: f64,
    y_min: f64,
    y_max: f64,
    z_min: f64,
    z_max: f64,
) -> Result<PointCloud> {
    for (low_name, low, high_name, high) in [
        ("x_min", x_min, "x_max", x_max),
        ("y_min", y_min, "y_max", y_max),
        ("z_min", z_min, "z_max", z_max),
    ] {
        if !(low.is_finite() && high.is_finite() && low < high) {
            return Err(Error::parameter(
                low_name,
                format!("must be finite and < {high_name}, got {low_name} = {low} and {high_name} = {high}"),
            ));
        }
    }
    point_cloud.filter_by_box(&Aabb::new([x_min, y_min, z_min], [x_max, y_max, z_max])?)
}

/// The SDK's default bounds of
/// [`filter_point_cloud_using_pass_through_filter`]: `[x_min, x_max, y_min,
/// y_max, z_min, z_max]`.
///
/// ```
/// use vitreous::PASS_THROUGH_SDK_DEFAULTS as D;
/// let cloud = vitreous::synthetic::engine_parts(1_000, 1);
/// let kept = vitreous::filter_point_cloud_using_pass_through_filter(&cloud, D[0], D[1], D[2], D[3], D[4], D[5])?;
/// assert!(kept.len() <= cloud.len());
/// # Ok::<(), vitreous::Error>(())
/// ```
pub const PASS_THROUGH_SDK_DEFAULTS: [f64; 6] = [-100.0, 100.0, -100.0, 100.0, -100.0, 100.0];

/// Keeps the points at indices `0, step_size, 2 step_size, ...`. See
/// [`PointCloud::every_nth`].
///
/// # Errors
/// `step_size` 0; a non-finite position in `point_cloud` (as the SDK checks).
///
/// ```
/// let scene = vitreous::synthetic::engine_parts(1_000, 1);
/// assert_eq!(vitreous::filter_point_cloud_using_uniform_downsampling(&scene, 3)?.len(), 334);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn filter_point_cloud_using_uniform_downsampling(
    point_cloud: &PointCloud,
    step_size: usize,
) -> Result<PointCloud> {
    crate::cloud::compaction::check_finite(point_cloud.positions())?;
    point_cloud.every_nth(step_size)
}

/// Keeps the points whose RGB colour lies within `color_distance_threshold`
/// of `target_color` (inclusive): the Euclidean distance over R, G and B in
/// 0-255 units (the SDK does not name its metric). `target_color` has 3 or 4
/// channels, each in `[0, 255]`; a fourth (alpha) is ignored, as the cloud's
/// colours have none. See [`PointCloud::filter_by_color`].
///
/// # Errors
/// A cloud without colours (naming `point_cloud`); `target_color` of another
/// length or with a channel outside `[0, 255]`; `color_distance_threshold`
/// not finite or `<= 0`; a non-finite position.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{PointCloud, segment_point_cloud_using_color};
///
/// let cloud = PointCloud::new(vec![Point3::origin(); 2]).with_colors(vec![[255, 0, 0], [0, 255, 0]])?;
/// assert_eq!(segment_point_cloud_using_color(&cloud, &[250.0, 5.0, 0.0, 255.0], 10.0)?.len(), 1);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn segment_point_cloud_using_color(
    point_cloud: &PointCloud,
    target_color: &[f64],
    color_distance_threshold: f64,
) -> Result<PointCloud> {
    let rgb = match *target_color {
        [r, g, b] => [r, g, b],
        [r, g, b, alpha] if (0.0..=255.0).contains(&alpha) => [r, g, b],
        [.., alpha] if target_color.len() == 4 => {
            return Err(Error::parameter(
                "target_color",
                format!("must have channels in [0, 255], got alpha {alpha}"),
            ));
        }
        _ => {
            return Err(Error::parameter(
                "target_color",
                format!("must have 3 or 4 channels, got {}", target_color.len()),
            ));
        }
    };
    point_cloud.filter_by_color(rgb, color_distance_threshold)
}

/// Keeps the points within `distance_threshold` (inclusive) of the infinite
/// line through `reference_point` along `reference_vector` (any non-zero
/// length: it is normalised, where the SDK asks for a unit vector), or, with
/// `keep_outliers`, the others. See [`PointCloud::filter_by_line_distance`].
///
/// # Errors
/// `reference_point` or `reference_vector` not finite, a zero vector,
/// `distance_threshold` not finite or `<= 0`; a non-finite position.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{PointCloud, segment_point_cloud_using_vector_proximity};
///
/// let cloud = PointCloud::new(vec![Point3::new(0.1, 0.0, 5.0), Point3::new(2.0, 0.0, 0.0)]);
/// let near = segment_point_cloud_using_vector_proximity(&cloud, [0.0; 3], [0.0, 0.0, 3.0], 0.5, false)?;
/// let far = segment_point_cloud_using_vector_proximity(&cloud, [0.0; 3], [0.0, 0.0, 3.0], 0.5, true)?;
/// assert_eq!((near.positions()[0].x, far.positions()[0].x), (0.1, 2.0));
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn segment_point_cloud_using_vector_proximity(
    point_cloud: &PointCloud,
    reference_point: impl Into<Point3<f64>>,
    reference_vector: impl Into<nalgebra::Vector3<f64>>,
    distance_threshold: f64,
    keep_outliers: bool,
) -> Result<PointCloud> {
    let line = Line::new(reference_point, reference_vector)?;
    if keep_outliers {
        let near = point_cloud.line_distance_indices(&line, distance_threshold)?;
        Ok(point_cloud.gather(&crate::cloud::Partition::from_kept(near, point_cloud.len()).removed))
    } else {
        point_cloud.filter_by_line_distance(&line, distance_threshold)
    }
}
