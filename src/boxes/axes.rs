//! Principal axes: the covariance of a cloud in f64 about its f64
//! centroid, its eigenvectors in descending variance, and the sign rule
//! that makes them the same on every run; the SDK's `estimate_principal_axes`.

use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};

use crate::cloud::PointCloud;
use crate::cloud::mean_of;
use crate::error::{Error, Result};
use crate::kernel::finite::{first_non_finite, is_finite};
use crate::kernel::parallel;

/// How [`PointCloud::principal_axes`] finds the axes (the SDK's `method`).
///
/// ```
/// use vitreous::PrincipalAxesMethod;
/// assert_eq!("pca".parse::<PrincipalAxesMethod>()?, PrincipalAxesMethod::Pca);
/// assert!("svd".parse::<PrincipalAxesMethod>().is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PrincipalAxesMethod {
    /// The axes of the default oriented bounding box (the PCA of the convex
    /// hull's vertices), ordered by the cloud's variance along each: less
    /// swayed by a dense patch than the PCA of all points. The SDK's default.
    #[default]
    Obb,
    /// The eigenvectors of the covariance of all points.
    Pca,
}

impl std::str::FromStr for PrincipalAxesMethod {
    type Err = Error;

    fn from_str(method: &str) -> Result<Self> {
        match method {
            "obb" => Ok(PrincipalAxesMethod::Obb),
            "pca" => Ok(PrincipalAxesMethod::Pca),
            other => Err(Error::parameter(
                "method",
                format!("must be \"obb\" or \"pca\", got {other:?}"),
            )),
        }
    }
}

impl PointCloud {
    /// The three principal axes as the columns of a rotation: in descending
    /// variance of the points along them, unit, orthogonal and right-handed.
    ///
    /// Signs follow one rule so that results are stable: in the first two
    /// columns the component of largest magnitude is positive (the first
    /// such on a tie), and the third is their cross product. Axes of equal
    /// variance (a sphere, a cube) are any orthonormal pair of that
    /// eigenspace, the same pair on every run.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `point_cloud` for fewer than 3
    /// points (as the SDK); [`Error::NonFinitePoint`] for the first
    /// non-finite position; for [`PrincipalAxesMethod::Obb`], the errors of
    /// [`PointCloud::oriented_bounding_box`] on a flat cloud.
    ///
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// use vitreous::PrincipalAxesMethod;
    ///
    /// let rod: Vec<Point3<f32>> = (0..100).map(|i| Point3::new(i as f32, 0.1 * (i % 3) as f32, 0.01 * (i % 2) as f32)).collect();
    /// let axes = vitreous::PointCloud::new(rod).principal_axes(PrincipalAxesMethod::Pca)?;
    /// assert!((axes.column(0) - Vector3::x()).norm() < 1e-3);
    /// assert!((axes.determinant() - 1.0).abs() < 1e-12);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn principal_axes(&self, method: PrincipalAxesMethod) -> Result<Matrix3<f64>> {
        if self.len() < 3 {
            return Err(Error::parameter(
                "point_cloud",
                format!(
                    "must have at least 3 points for its principal axes, got {}",
                    self.len()
                ),
            ));
        }
        // The centroid checks every position is finite in its own pass.
        let centroid = self.centroid()?;
        let covariance = covariance_about(self.positions(), centroid);
        match method {
            PrincipalAxesMethod::Pca => Ok(descending_axes(&covariance)),
            PrincipalAxesMethod::Obb => {
                let rotation = self
                    .oriented_bounding_box(&super::OrientedBoxFit::new().use_robust_fitting(true))?
                    .rotation();
                let variance = |axis: usize| {
                    let column = rotation.column(axis);
                    column.dot(&(covariance * column))
                };
                let mut order = [0, 1, 2];
                order.sort_by(|&a, &b| variance(b).total_cmp(&variance(a)));
                Ok(conventional(
                    rotation.column(order[0]).into(),
                    rotation.column(order[1]).into(),
                ))
            }
        }
    }
}

/// The f64 centroid of `positions` (not empty) and their covariance about
/// it (divided by the count), each summed per work unit in a fixed order.
pub(crate) fn covariance(positions: &[Point3<f32>]) -> (Point3<f64>, Matrix3<f64>) {
    let centroid = Point3::from(mean_of(positions, |point| point.coords.cast::<f64>()));
    (centroid, covariance_about(positions, centroid))
}

/// The covariance of `positions` (not empty) about `centroid`, divided by
/// the count, summed per work unit and then across units in order.
fn covariance_about(positions: &[Point3<f32>], centroid: Point3<f64>) -> Matrix3<f64> {
    // Four interleaved sets of sums, so that the additions do not wait on
    // each other (f64 sums are not reordered by the compiler); combined in
    // a fixed order, so the same whatever the thread count.
    let moments = parallel::map_chunks(positions, |_, chunk| {
        let mut lanes = [[0.0f64; 6]; 4];
        let groups = chunk.chunks_exact(4);
        let rest = groups.remainder();
        for group in groups {
            for (sums, point) in lanes.iter_mut().zip(group) {
                add_moments(sums, point.cast::<f64>() - centroid);
            }
        }
        for point in rest {
            add_moments(&mut lanes[0], point.cast::<f64>() - centroid);
        }
        let mut sums = [0.0f64; 6];
        for lane in lanes {
            for (sum, part) in sums.iter_mut().zip(lane) {
                *sum += part;
            }
        }
        sums
    });
    let mut total = [0.0f64; 6];
    for sums in moments {
        for (sum, part) in total.iter_mut().zip(sums) {
            *sum += part;
        }
    }
    let [xx, xy, xz, yy, yz, zz] = total.map(|sum| sum / positions.len() as f64);
    Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
}

/// Adds the second moments of the offset `d` to `sums` (xx, xy, xz, yy,
/// yz, zz).
#[inline(always)]
fn add_moments(sums: &mut [f64; 6], d: Vector3<f64>) {
    sums[0] += d.x * d.x;
    sums[1] += d.x * d.y;
    sums[2] += d.x * d.z;
    sums[3] += d.y * d.y;
    sums[4] += d.y * d.z;
    sums[5] += d.z * d.z;
}

/// The eigenvectors of the symmetric `covariance` as the columns of a
/// rotation, in descending eigenvalue, signed by [`conventional`].
pub(crate) fn descending_axes(covariance: &Matrix3<f64>) -> Matrix3<f64> {
    let eigen = SymmetricEigen::new(*covariance);
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eigen.eigenvalues[b].total_cmp(&eigen.eigenvalues[a]));
    conventional(
        eigen.eigenvectors.column(order[0]).into(),
        eigen.eigenvectors.column(order[1]).into(),
    )
}

/// The right-handed rotation whose first two columns are `first` and
/// `second` (orthogonal) normalised and signed so that their largest-
/// magnitude component is positive, and whose third is their cross product.
pub(crate) fn conventional(first: Vector3<f64>, second: Vector3<f64>) -> Matrix3<f64> {
    let signed = |axis: Vector3<f64>| {
        let axis = axis.normalize();
        let largest = (0..3).fold(
            0,
            |best, i| if axis[i].abs() > axis[best].abs() { i } else { best },
        );
        if axis[largest] < 0.0 { -axis } else { axis }
    };
    let first = signed(first);
    let second = signed(second - first * first.dot(&second));
    Matrix3::from_columns(&[first, second, first.cross(&second)])
}

impl PointCloud {
    /// The direction of largest variance of the points within
    /// `neighborhood_radius` of `reference_point` (inclusive, by the f64
    /// distance): the top eigenvector of their covariance in f64 about
    /// their f64 centroid, unit, its largest-magnitude component positive.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `neighborhood_radius` (not finite
    /// and positive, or fewer than 3 points within it, saying how many) or
    /// `reference_point` (not finite); [`Error::NonFinitePoint`].
    ///
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// let rod: Vec<Point3<f32>> = (0..50).map(|i| Point3::new(0.1 * (i % 2) as f32, i as f32, 0.0)).collect();
    /// let cloud = vitreous::PointCloud::new(rod);
    /// let axis = cloud.principal_axis_within_radius([0.0, 10.0, 0.0], 5.0)?;
    /// assert!((axis - Vector3::y()).norm() < 1e-3);
    /// assert!(cloud.principal_axis_within_radius([100.0, 0.0, 0.0], 5.0).is_err());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn principal_axis_within_radius(
        &self,
        reference_point: impl Into<Point3<f64>>,
        neighborhood_radius: f64,
    ) -> Result<Vector3<f64>> {
        crate::check::positive("neighborhood_radius", neighborhood_radius)?;
        let reference = reference_point.into();
        if !reference.iter().all(|value| value.is_finite()) {
            return Err(Error::parameter(
                "reference_point",
                format!("must be finite, got {:?}", reference.coords.as_slice()),
            ));
        }
        let squared = neighborhood_radius * neighborhood_radius;
        // One pass: the points within the radius, chunk by chunk, and the
        // first non-finite position.
        let chunks = parallel::map_chunks(self.positions(), |chunk_index, chunk| {
            let mut near = Vec::new();
            for (offset, point) in chunk.iter().enumerate() {
                if !is_finite(point) {
                    return Err(chunk_index * parallel::CHUNK_LEN + offset);
                }
                if (point.cast::<f64>() - reference).norm_squared() <= squared {
                    near.push(*point);
                }
            }
            Ok(near)
        });
        let near = first_non_finite(self.positions(), chunks)?.concat();
        if near.len() < 3 {
            return Err(Error::parameter(
                "neighborhood_radius",
                format!(
                    "must hold at least 3 points around the reference point, {} found within {neighborhood_radius}",
                    near.len()
                ),
            ));
        }
        let (_, covariance) = covariance(&near);
        Ok(descending_axes(&covariance).column(0).into_owned())
    }
}
