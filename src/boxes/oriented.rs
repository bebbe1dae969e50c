//! Oriented boxes: [`Obb`], with the SDK's `OrientedBox3D` layout, and the
//! filter keeping the points inside one.

use nalgebra::{Matrix3, Point3, Rotation3, Vector3};

use crate::cloud::PointCloud;
use crate::cloud::compaction::{self, PointTest};
use crate::error::{Error, Result};

/// How far from orthonormal (entry-wise, of `RᵀR - I`) a box rotation may
/// be: a rotation read from f64 text or rebuilt from Euler angles is
/// orthonormal to about 1e-15, so this accepts those and rejects a matrix
/// that is merely close to a rotation.
const ORTHONORMAL_TOLERANCE: f64 = 1e-9;

/// A box of any orientation: a centre, a right-handed orthonormal rotation
/// whose columns are the box's axes, and the half extent along each axis,
/// all in f64.
///
/// The SDK's `OrientedBox3D` layout `[cx, cy, cz, width, height, depth,
/// roll, pitch, yaw]` ([`Obb::from_sdk_box`], [`Obb::to_sdk_box`]) gives the
/// full extents along the columns and the rotation as Euler angles in
/// degrees, **extrinsic x-y-z** (roll about the fixed x axis, then pitch
/// about the fixed y axis, then yaw about the fixed z axis: `R = Rz(yaw)
/// Ry(pitch) Rx(roll)`, as scipy's `Rotation.from_euler("xyz", ...,
/// degrees=True)`), about the box's centre. The SDK states neither.
///
/// ```
/// use vitreous::Obb;
///
/// let obb = Obb::from_sdk_box([0.0, 0.0, 0.0, 4.0, 2.0, 2.0, 0.0, 0.0, 90.0])?;
/// assert!(obb.contains([0.0, 1.9, 0.0]) && !obb.contains([1.9, 0.0, 0.0]));
/// assert!((obb.volume() - 16.0).abs() < 1e-12);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obb {
    center: Point3<f64>,
    rotation: Matrix3<f64>,
    half_extents: Vector3<f64>,
}

impl Obb {
    /// The box of `center`, `rotation` (columns are the axes) and
    /// `half_extents`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `oriented_bbox` when a value is
    /// not finite, a half extent is negative, or the rotation is not
    /// orthonormal (within 1e-9) and right-handed.
    ///
    /// ```
    /// use nalgebra::{Matrix3, Vector3};
    /// let obb = vitreous::Obb::new([1.0, 2.0, 3.0], Matrix3::identity(), Vector3::new(1.0, 1.0, 0.5))?;
    /// assert_eq!(obb.volume(), 4.0);
    /// assert!(vitreous::Obb::new([0.0; 3], -Matrix3::identity(), Vector3::new(1.0, 1.0, 1.0)).is_err());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn new(
        center: impl Into<Point3<f64>>,
        rotation: Matrix3<f64>,
        half_extents: impl Into<Vector3<f64>>,
    ) -> Result<Self> {
        let (center, half_extents) = (center.into(), half_extents.into());
        let finite = center
            .iter()
            .chain(rotation.iter())
            .chain(half_extents.iter())
            .all(|v| v.is_finite());
        if !finite {
            return Err(Error::parameter("oriented_bbox", "must have finite values"));
        }
        if half_extents.iter().any(|&half| half < 0.0) {
            return Err(Error::parameter(
                "oriented_bbox",
                format!(
                    "must have non-negative extents, got {:?}",
                    (half_extents * 2.0).as_slice()
                ),
            ));
        }
        let drift = (rotation.transpose() * rotation - Matrix3::identity())
            .abs()
            .max();
        if drift > ORTHONORMAL_TOLERANCE || rotation.determinant() <= 0.0 {
            return Err(Error::parameter(
                "oriented_bbox",
                format!("must have a right-handed orthonormal rotation, got {rotation:?}"),
            ));
        }
        Ok(Obb {
            center,
            rotation,
            half_extents,
        })
    }

    /// The box of values the fits made valid by construction.
    pub(super) fn trusted(center: Point3<f64>, rotation: Matrix3<f64>, half_extents: Vector3<f64>) -> Self {
        Obb {
            center,
            rotation,
            half_extents,
        }
    }

    /// The box of the SDK's `[cx, cy, cz, width, height, depth, roll,
    /// pitch, yaw]`, angles in degrees, extrinsic x-y-z (see [`Obb`]).
    ///
    /// # Errors
    /// As [`Obb::new`] (a negative width, height or depth, a non-finite value).
    ///
    /// ```
    /// let obb = vitreous::Obb::from_sdk_box([1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 0.0, 0.0])?;
    /// assert_eq!(obb.half_extents(), nalgebra::Vector3::new(1.0, 2.0, 3.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn from_sdk_box([cx, cy, cz, width, height, depth, roll, pitch, yaw]: [f64; 9]) -> Result<Self> {
        let rotation = Rotation3::from_euler_angles(roll.to_radians(), pitch.to_radians(), yaw.to_radians());
        Self::new(
            [cx, cy, cz],
            *rotation.matrix(),
            Vector3::new(width, height, depth) / 2.0,
        )
    }

    /// The SDK's layout `[cx, cy, cz, width, height, depth, roll, pitch,
    /// yaw]`, angles in degrees (roll and yaw in (-180, 180], pitch in
    /// [-90, 90]), extrinsic x-y-z (see [`Obb`]).
    ///
    /// ```
    /// let layout = [1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 10.0, -20.0, 30.0];
    /// let back = vitreous::Obb::from_sdk_box(layout)?.to_sdk_box();
    /// assert!(layout.iter().zip(back).all(|(a, b)| (a - b).abs() < 1e-9));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn to_sdk_box(&self) -> [f64; 9] {
        let (roll, pitch, yaw) = Rotation3::from_matrix_unchecked(self.rotation).euler_angles();
        let size = self.half_extents * 2.0;
        [
            self.center.x,
            self.center.y,
            self.center.z,
            size.x,
            size.y,
            size.z,
            roll.to_degrees(),
            pitch.to_degrees(),
            yaw.to_degrees(),
        ]
    }

    /// The centre.
    ///
    /// ```
    /// let obb = vitreous::Obb::from_sdk_box([1.0, 2.0, 3.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0])?;
    /// assert_eq!(obb.center(), nalgebra::Point3::new(1.0, 2.0, 3.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn center(&self) -> Point3<f64> {
        self.center
    }

    /// The rotation: its columns are the box's axes.
    ///
    /// ```
    /// let obb = vitreous::Obb::from_sdk_box([0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 90.0])?;
    /// assert!((obb.rotation().column(0) - nalgebra::Vector3::y()).norm() < 1e-15);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn rotation(&self) -> Matrix3<f64> {
        self.rotation
    }

    /// Half the box's size along each of its axes.
    ///
    /// ```
    /// let obb = vitreous::Obb::from_sdk_box([0.0, 0.0, 0.0, 2.0, 4.0, 6.0, 0.0, 0.0, 0.0])?;
    /// assert_eq!(obb.half_extents(), nalgebra::Vector3::new(1.0, 2.0, 3.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn half_extents(&self) -> Vector3<f64> {
        self.half_extents
    }

    /// The volume.
    ///
    /// ```
    /// let obb = vitreous::Obb::from_sdk_box([0.0, 0.0, 0.0, 2.0, 4.0, 6.0, 30.0, 40.0, 50.0])?;
    /// assert!((obb.volume() - 48.0).abs() < 1e-12);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn volume(&self) -> f64 {
        8.0 * self.half_extents.product()
    }

    /// Whether `point` is inside the box or on its faces, in f64 box
    /// coordinates `Rᵀ (p - c)`.
    ///
    /// ```
    /// let obb = vitreous::Obb::from_sdk_box([0.0, 0.0, 0.0, 2.0, 2.0, 2.0, 0.0, 0.0, 0.0])?;
    /// assert!(obb.contains([1.0, 1.0, 1.0]) && !obb.contains([1.0, 1.0, 1.5]));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn contains(&self, point: impl Into<Point3<f64>>) -> bool {
        InOrientedBox::new(self).inside(point.into().coords.into())
    }

    /// The eight corners: corner `i` is at `-` or `+` the half extent
    /// along axis `k` as bit `k` of `i` is 0 or 1.
    ///
    /// ```
    /// let obb = vitreous::Obb::from_sdk_box([0.0, 0.0, 0.0, 2.0, 2.0, 2.0, 0.0, 0.0, 0.0])?;
    /// assert_eq!(obb.corners()[7], nalgebra::Point3::new(1.0, 1.0, 1.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn corners(&self) -> [Point3<f64>; 8] {
        std::array::from_fn(|corner| {
            let sign = |axis: usize| if corner >> axis & 1 == 0 { -1.0 } else { 1.0 };
            let local = Vector3::new(
                sign(0) * self.half_extents.x,
                sign(1) * self.half_extents.y,
                sign(2) * self.half_extents.z,
            );
            self.center + self.rotation * local
        })
    }
}

impl PointCloud {
    /// The points inside `obb` (faces included), in input order with all
    /// attributes, tested in f64 box coordinates in one vectorised pass.
    ///
    /// # Errors
    /// [`Error::NonFinitePoint`] for the first NaN or infinite position.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// let cloud = vitreous::PointCloud::new(vec![Point3::new(0.0, 1.5, 0.0), Point3::new(1.5, 0.0, 0.0)]);
    /// let obb = vitreous::Obb::from_sdk_box([0.0, 0.0, 0.0, 4.0, 1.0, 1.0, 0.0, 0.0, 90.0])?;
    /// assert_eq!(cloud.filter_by_oriented_box(&obb)?.positions(), &[Point3::new(0.0, 1.5, 0.0)]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn filter_by_oriented_box(&self, obb: &Obb) -> Result<PointCloud> {
        compaction::kept_cloud(self, &InOrientedBox::new(obb))
    }

    /// The ascending indices of the points inside `obb`. See
    /// [`PointCloud::filter_by_oriented_box`].
    ///
    /// # Errors
    /// As [`PointCloud::filter_by_oriented_box`].
    ///
    /// ```
    /// use nalgebra::Point3;
    /// let cloud = vitreous::PointCloud::new(vec![Point3::new(1.5, 0.0, 0.0), Point3::new(0.0, 1.5, 0.0)]);
    /// let obb = vitreous::Obb::from_sdk_box([0.0, 0.0, 0.0, 4.0, 1.0, 1.0, 0.0, 0.0, 90.0])?;
    /// assert_eq!(cloud.oriented_box_indices(&obb)?, vec![1]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn oriented_box_indices(&self, obb: &Obb) -> Result<Vec<usize>> {
        compaction::kept_indices(self.positions(), &InOrientedBox::new(obb))
    }
}

/// Keeps the points inside an oriented box: `|Rᵀ (p - c)| <= h` per axis,
/// in f64 without a branch.
pub(super) struct InOrientedBox {
    center: [f64; 3],
    /// The box's axes as rows (the rotation's columns).
    axes: [[f64; 3]; 3],
    half_extents: [f64; 3],
}

impl InOrientedBox {
    pub(super) fn new(obb: &Obb) -> Self {
        InOrientedBox {
            center: obb.center.coords.into(),
            axes: std::array::from_fn(|axis| obb.rotation.column(axis).into()),
            half_extents: obb.half_extents.into(),
        }
    }

    /// The box coordinates of `point`: its offset from the centre along
    /// each axis. The fits measure their extents with this same arithmetic,
    /// so each point they were given passes [`Obb::contains`].
    #[inline(always)]
    pub(super) fn local(&self, [x, y, z]: [f64; 3]) -> [f64; 3] {
        let offset = [x - self.center[0], y - self.center[1], z - self.center[2]];
        self.axes
            .map(|axis| (axis[0] * offset[0] + axis[1] * offset[1]) + axis[2] * offset[2])
    }

    #[inline(always)]
    fn inside(&self, point: [f64; 3]) -> bool {
        let [u, v, w] = self.local(point);
        (u.abs() <= self.half_extents[0])
            & (v.abs() <= self.half_extents[1])
            & (w.abs() <= self.half_extents[2])
    }
}

impl PointTest for InOrientedBox {
    #[inline(always)]
    fn keep(&self, point: &Point3<f32>) -> bool {
        self.inside([point.x, point.y, point.z].map(f64::from))
    }
}
