//! Moving clouds: an [`AffineTransform`] applied to positions and normals
//! (fresh or in place), and uniform scaling about a centre. Positions are
//! mapped in f64 from the f32 input and rounded once; colours are kept.

mod affine;

use nalgebra::{Point3, Vector3};

pub use affine::AffineTransform;

use crate::check;
use crate::cloud::{PointCloud, compaction};
use crate::error::{Error, Result};
use crate::kernel::fill::{self, ElementMap};
use crate::kernel::finite::{is_finite, non_finite_error};

impl PointCloud {
    /// The cloud moved by `transform`: every position mapped in f64 and
    /// rounded once, every normal by the inverse transpose of the linear
    /// part and made unit length again (so it stays perpendicular to the
    /// moved surface under scaling and shear), colours kept. Order kept.
    ///
    /// # Errors
    /// [`Error::NonFinitePoint`] for the first NaN or infinite position.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::{AffineTransform, PointCloud};
    ///
    /// let cloud = PointCloud::new(vec![Point3::new(1.0, 0.0, 0.0)]);
    /// let turn = AffineTransform::from_rows([
    ///     [0.0, -1.0, 0.0, 0.0],
    ///     [1.0, 0.0, 0.0, 0.0],
    ///     [0.0, 0.0, 1.0, 5.0],
    ///     [0.0, 0.0, 0.0, 1.0],
    /// ])?;
    /// assert_eq!(cloud.transformed(&turn)?.positions()[0], Point3::new(0.0, 1.0, 5.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn transformed(&self, transform: &AffineTransform) -> Result<PointCloud> {
        let positions = fill::map_into_fresh(self.positions(), &MovePoint(transform))
            .map_err(|index| non_finite_error(self.positions(), index))?;
        let normals = self.normals().map(|normals| {
            fill::map_into_fresh(normals, &MoveNormal(transform)).expect("every normal is valid input")
        });
        PointCloud::from_parts(positions, normals, self.colors().map(<[_]>::to_vec))
    }

    /// [`PointCloud::transformed`] in place: no second cloud, for clouds of
    /// tens of millions of points. The positions are checked first, so on an
    /// error the cloud is unchanged.
    ///
    /// # Errors
    /// As [`PointCloud::transformed`].
    ///
    /// ```
    /// use nalgebra::{Matrix4, Point3};
    /// use vitreous::{AffineTransform, PointCloud};
    ///
    /// let mut cloud = PointCloud::new(vec![Point3::new(1.0, 2.0, 3.0)]);
    /// cloud.transform_in_place(&AffineTransform::from_matrix(Matrix4::new_scaling(2.0))?)?;
    /// assert_eq!(cloud.positions()[0], Point3::new(2.0, 4.0, 6.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn transform_in_place(&mut self, transform: &AffineTransform) -> Result<()> {
        compaction::check_finite(self.positions())?;
        fill::map_in_place(self.positions_mut(), &MovePoint(transform))
            .expect("positions checked finite above");
        if let Some(normals) = self.normals_mut() {
            fill::map_in_place(normals, &MoveNormal(transform)).expect("every normal is valid input");
        }
        Ok(())
    }

    /// The cloud scaled by `scale_factor` about `center_point`: every
    /// position becomes `c + s (p - c)`, computed in that order in f64 and
    /// rounded once. Normals are unchanged (a uniform scale keeps every
    /// direction) and colours kept.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `scale_factor` unless it is finite
    /// and `> 0`, or `center_point` unless it is finite;
    /// [`Error::NonFinitePoint`] for the first NaN or infinite position.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::PointCloud;
    ///
    /// let cloud = PointCloud::new(vec![Point3::new(3.0, 1.0, 1.0)]);
    /// let scaled = cloud.scaled(2.0, [1.0, 1.0, 1.0])?;
    /// assert_eq!(scaled.positions()[0], Point3::new(5.0, 1.0, 1.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn scaled(&self, scale_factor: f64, center_point: impl Into<Point3<f64>>) -> Result<PointCloud> {
        check::positive("scale_factor", scale_factor)?;
        let center = center_point.into();
        if !center.iter().all(|value| value.is_finite()) {
            return Err(Error::parameter(
                "center_point",
                format!("must be finite, got {:?}", center.coords.as_slice()),
            ));
        }
        let positions = fill::map_into_fresh(
            self.positions(),
            &ScalePoint {
                center: center.coords.into(),
                factor: scale_factor,
            },
        )
        .map_err(|index| non_finite_error(self.positions(), index))?;
        PointCloud::from_parts(
            positions,
            self.normals().map(<[_]>::to_vec),
            self.colors().map(<[_]>::to_vec),
        )
    }
}

/// A position moved by a transform, as an [`ElementMap`] for the vectorised
/// kernels.
struct MovePoint<'a>(&'a AffineTransform);

impl ElementMap for MovePoint<'_> {
    type In = Point3<f32>;
    type Out = Point3<f32>;

    #[inline(always)]
    fn map(&self, point: &Point3<f32>) -> Point3<f32> {
        let [x, y, z] = self.0.map([point.x, point.y, point.z].map(f64::from));
        Point3::new(x as f32, y as f32, z as f32)
    }

    #[inline(always)]
    fn is_valid(&self, point: &Point3<f32>) -> bool {
        is_finite(point)
    }
}

/// A normal moved by a transform's inverse transpose and made unit length.
struct MoveNormal<'a>(&'a AffineTransform);

impl ElementMap for MoveNormal<'_> {
    type In = Vector3<f32>;
    type Out = Vector3<f32>;

    #[inline(always)]
    fn map(&self, normal: &Vector3<f32>) -> Vector3<f32> {
        let [x, y, z] = self.0.map_normal([normal.x, normal.y, normal.z].map(f64::from));
        Vector3::new(x as f32, y as f32, z as f32)
    }

    #[inline(always)]
    fn is_valid(&self, _normal: &Vector3<f32>) -> bool {
        true
    }
}

/// `c + s (p - c)` of a position.
struct ScalePoint {
    center: [f64; 3],
    factor: f64,
}

impl ElementMap for ScalePoint {
    type In = Point3<f32>;
    type Out = Point3<f32>;

    #[inline(always)]
    fn map(&self, point: &Point3<f32>) -> Point3<f32> {
        let [x, y, z] = [0, 1, 2].map(|axis| {
            let c = self.center[axis];
            (c + self.factor * (f64::from(point[axis]) - c)) as f32
        });
        Point3::new(x, y, z)
    }

    #[inline(always)]
    fn is_valid(&self, point: &Point3<f32>) -> bool {
        is_finite(point)
    }
}
