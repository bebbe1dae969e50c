//! Which side of a triangle's plane a point lies on, exactly, with a fast
//! filter in front of Shewchuk's adaptive `orient3d`.
//!
//! The hull asks this question for every point against several faces, and
//! `orient3d` rebuilds the face's differences and products on every call.
//! The filter keeps them per face: the f64 normal `n = (b - a) x (c - a)`
//! and its permanent (the same sum with every product made absolute), so a
//! point costs one difference and two dot products. The f64 value of
//! `n . (d - a)` carries at most eight roundings, each relative to the
//! permanent `P = sum |d - a|_i (|e1_j e2_k| + |e1_k e2_j|)` (Higham's
//! gamma-8 bound for a product of three rounded differences); the filter
//! trusts the sign only when `|n . (d - a)|` exceeds sixteen units of
//! roundoff of `P`, twice that bound, and asks `orient3d` otherwise. The
//! bound holds while no product overflows or becomes subnormal: the hull's
//! inputs are f32 positions widened to f64, or flips of them of similar
//! range (hidden-point removal), far from both ends of f64.

use nalgebra::{Point3, Vector3};
use robust::{Coord3D, orient3d};

/// Sixteen units of roundoff in f64: twice the error bound of the filter.
const FILTER_BOUND: f64 = 16.0 * f64::EPSILON / 2.0;

/// A face's plane, ready for side tests. Laid out with what the filter
/// reads first, so that most tests touch one or two cache lines.
#[derive(Clone, Copy)]
#[repr(C)]
pub(crate) struct FacePlane {
    origin: Vector3<f64>,
    normal: Vector3<f64>,
    permanent: Vector3<f64>,
    corners: [Point3<f64>; 3],
}

impl FacePlane {
    /// The plane of the triangle `a, b, c`, its normal pointing to the side
    /// from which they turn counter-clockwise.
    pub(crate) fn new(a: Point3<f64>, b: Point3<f64>, c: Point3<f64>) -> Self {
        let origin = a.coords;
        let e1 = b.coords - origin;
        let e2 = c.coords - origin;
        let normal = e1.cross(&e2);
        let permanent = Vector3::new(
            (e1.y * e2.z).abs() + (e1.z * e2.y).abs(),
            (e1.z * e2.x).abs() + (e1.x * e2.z).abs(),
            (e1.x * e2.y).abs() + (e1.y * e2.x).abs(),
        );
        FacePlane {
            corners: [a, b, c],
            origin,
            normal,
            permanent,
        }
    }

    /// How far `point` is above the plane: positive exactly when it is on
    /// the normal's side, zero exactly when on the plane. The magnitude is
    /// proportional to the distance (twice the triangle's area times it),
    /// up to rounding.
    #[inline]
    pub(crate) fn height(&self, point: Point3<f64>) -> f64 {
        let offset = point.coords - self.origin;
        let height = self.normal.dot(&offset);
        let bound = FILTER_BOUND * offset.abs().dot(&self.permanent);
        if height.abs() > bound {
            return height;
        }
        let coord = |p: Point3<f64>| Coord3D {
            x: p.x,
            y: p.y,
            z: p.z,
        };
        let [a, b, c] = self.corners.map(coord);
        -orient3d(a, b, c, coord(point))
    }
}

impl FacePlane {
    /// Whether `direction` from the plane's first corner points clearly to
    /// the negative side: below it by a relative margin of `1e-9` of the
    /// normal's size (the computed normal's own error included), far above
    /// the rounding of the test. For planes through a cone's apex, whose
    /// first corner is the apex.
    pub(crate) fn clearly_below_apex(&self, direction: Vector3<f64>) -> bool {
        let margin = 1e-9 * direction.norm() * (self.normal.norm() + self.permanent.norm());
        self.normal.dot(&direction) < -margin
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_filter_agrees_with_orient3d_on_nearly_coplanar_points() {
        let a = Point3::new(0.1f64, 0.2, 0.3);
        let b = Point3::new(1.7f64, -0.4, 0.9);
        let c = Point3::new(-0.6f64, 2.3, 1.1);
        let plane = FacePlane::new(a, b, c);
        let coord = |p: Point3<f64>| Coord3D {
            x: p.x,
            y: p.y,
            z: p.z,
        };
        for i in 0..2000 {
            let t = i as f64 / 2000.0;
            let on = a + (b - a) * t + (c - a) * (1.0 - t) * 0.5;
            for nudge in [-1, 0, 1] {
                let point = Point3::new(on.x, on.y, f64::from_bits((on.z.to_bits() as i64 + nudge) as u64));
                let exact = -orient3d(coord(a), coord(b), coord(c), coord(point));
                let height = plane.height(point);
                assert_eq!(
                    (height > 0.0, height < 0.0),
                    (exact > 0.0, exact < 0.0),
                    "{point:?}"
                );
            }
        }
    }
}
