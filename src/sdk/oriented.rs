//! Oriented boxes and principal axes under the SDK's names.

use nalgebra::Matrix3;

use crate::boxes::{Obb, OrientedBoxFit, PrincipalAxesMethod};
use crate::cloud::PointCloud;
use crate::error::Result;

/// The oriented box holding every point. The SDK returns an axis-aligned
/// `Box3D` here (a defect); this returns the oriented [`Obb`], whose
/// [`Obb::to_sdk_box`] gives the SDK's `OrientedBox3D` layout. See
/// [`PointCloud::oriented_bounding_box`] for the fits: by default the PCA
/// box of the convex hull's vertices; with `minimize_bbox_volume` the
/// smallest box over the hull's face directions; with `use_robust_fitting`
/// a flat box for a flat cloud.
///
/// # Errors
/// An empty cloud, a non-finite position, a flat cloud without
/// `use_robust_fitting`, fewer than 4 distinct points with
/// `minimize_bbox_volume`.
///
/// ```
/// use vitreous::{calculate_oriented_bounding_box, synthetic};
///
/// let scan = synthetic::engine_parts(20_000, 7);
/// let default = calculate_oriented_bounding_box(&scan, false, false)?;
/// let minimal = calculate_oriented_bounding_box(&scan, true, false)?;
/// assert!(minimal.volume() <= default.volume());
/// assert!(scan.positions().iter().all(|p| minimal.contains(p.cast::<f64>())));
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn calculate_oriented_bounding_box(
    point_cloud: &PointCloud,
    minimize_bbox_volume: bool,
    use_robust_fitting: bool,
) -> Result<Obb> {
    let fit = OrientedBoxFit::new()
        .minimize_bbox_volume(minimize_bbox_volume)
        .use_robust_fitting(use_robust_fitting);
    point_cloud.oriented_bounding_box(&fit)
}

/// The principal axes as the columns of a 3x3 rotation, in descending
/// variance, unit, orthogonal and right-handed, with the sign rule of
/// [`PointCloud::principal_axes`]. `method` is `"obb"` (the SDK's default:
/// the default oriented box's axes) or `"pca"` (the covariance of all
/// points, in f64 about the f64 centroid).
///
/// # Errors
/// `method` other than `"obb"` or `"pca"`, naming both; fewer than 3
/// points; a non-finite position.
///
/// ```
/// use vitreous::{estimate_principal_axes, synthetic};
///
/// let axes = estimate_principal_axes(&synthetic::tabletop_cans(10_000, 2), "pca")?;
/// assert!((axes.transpose() * axes - nalgebra::Matrix3::identity()).norm() < 1e-12);
/// assert!(estimate_principal_axes(&synthetic::tabletop_cans(100, 2), "svd").is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn estimate_principal_axes(point_cloud: &PointCloud, method: &str) -> Result<Matrix3<f64>> {
    point_cloud.principal_axes(method.parse::<PrincipalAxesMethod>()?)
}

/// Keeps the points inside `oriented_bbox` (faces included; the SDK does
/// not say), in order with every attribute. Build the box from the SDK's
/// layout with [`Obb::from_sdk_box`] (Euler angles in degrees, extrinsic
/// x-y-z about the centre). See [`PointCloud::filter_by_oriented_box`].
///
/// # Errors
/// A non-finite position in `point_cloud`.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{Obb, PointCloud, filter_point_cloud_using_oriented_bounding_box};
///
/// let cloud = PointCloud::new(vec![Point3::new(0.0, 1.5, 0.0), Point3::new(1.5, 0.0, 0.0)]);
/// let oriented_bbox = Obb::from_sdk_box([0.0, 0.0, 0.0, 4.0, 1.0, 1.0, 0.0, 0.0, 90.0])?;
/// assert_eq!(filter_point_cloud_using_oriented_bounding_box(&cloud, &oriented_bbox)?.len(), 1);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn filter_point_cloud_using_oriented_bounding_box(
    point_cloud: &PointCloud,
    oriented_bbox: &Obb,
) -> Result<PointCloud> {
    point_cloud.filter_by_oriented_box(oriented_bbox)
}
