//! Depth images and masks under the SDK's names.

use crate::camera::{DepthImage, ImageMask, PinholeIntrinsics};
use crate::cloud::PointCloud;
use crate::error::Result;

/// The cloud of a depth image: pinhole back-projection
/// `X = (u - cx) Z / fx`, `Y = (v - cy) Z / fy` of every pixel with a
/// measurement (zero, negative and non-finite depths give no point: the
/// SDK does not say), in row-major pixel order, with the image's colours.
/// `intrinsic_matrix` is `[[fx, 0, cx], [0, fy, cy], [0, 0, 1]]` (a skew in
/// the first row is honoured). Lens distortion is not modelled (the SDK
/// takes only the matrix): undistort the image first. See
/// [`DepthImage::to_point_cloud_with_pixels`] for each point's pixel.
///
/// # Errors
/// `intrinsic_matrix` not of that shape, not finite, or with a focal length
/// that is not positive.
///
/// ```
/// use vitreous::{DepthImage, convert_depth_image_to_point_cloud};
///
/// let depth_image = DepthImage::from_raw(4, 2, &[0, 1000, 1000, 0, 1000, 1000, 1000, 1000], 0.001)?;
/// let cloud = convert_depth_image_to_point_cloud(&depth_image, [[500.0, 0.0, 1.5], [0.0, 500.0, 0.5], [0.0, 0.0, 1.0]])?;
/// assert_eq!(cloud.len(), 6);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn convert_depth_image_to_point_cloud(
    depth_image: &DepthImage,
    intrinsic_matrix: [[f64; 3]; 3],
) -> Result<PointCloud> {
    Ok(depth_image.to_point_cloud(&PinholeIntrinsics::from_matrix(intrinsic_matrix)?))
}

/// Keeps the points of an organised cloud (row-major, one a pixel) whose
/// mask pixel is non-zero, in order with every attribute; non-finite points
/// and points at the origin are dropped (see [`PointCloud::mask_indices`]
/// for why, and where this differs from the SDK).
///
/// # Errors
/// A cloud whose length is not the mask's `width * height`, naming both.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{ImageMask, PointCloud, filter_point_cloud_using_mask};
///
/// let cloud = PointCloud::new(vec![Point3::new(0.0, 0.0, 1.0); 6]);
/// let mask = ImageMask::from_values(3, 2, &[1u8, 0, 0, 0, 0, 1])?;
/// assert_eq!(filter_point_cloud_using_mask(&cloud, &mask)?.len(), 2);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn filter_point_cloud_using_mask(point_cloud: &PointCloud, mask: &ImageMask) -> Result<PointCloud> {
    point_cloud.filter_by_mask(mask)
}

/// Keeps the points visible from `viewpoint`: hidden-point removal (Katz,
/// Tal and Basri 2007) with `visibility_radius` as the flip radius; points
/// farther than it from the viewpoint are removed, as the SDK says. In order
/// with every attribute. See [`PointCloud::visible_indices`].
///
/// # Errors
/// `viewpoint` not finite; `visibility_radius` not finite and positive; a
/// non-finite position.
///
/// ```
/// use vitreous::{filter_point_cloud_using_viewpoint_visibility, synthetic};
///
/// let scan = synthetic::tabletop_cans(5_000, 1);
/// let seen = filter_point_cloud_using_viewpoint_visibility(&scan, [0.0, 0.0, 0.0], 100000.0)?;
/// assert!(!seen.is_empty() && seen.len() < scan.len());
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn filter_point_cloud_using_viewpoint_visibility(
    point_cloud: &PointCloud,
    viewpoint: [f64; 3],
    visibility_radius: f64,
) -> Result<PointCloud> {
    point_cloud.filter_by_visibility(viewpoint, visibility_radius)
}
