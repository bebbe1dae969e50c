//! A mesh's triangles in world coordinates (f64) for the grasp sampler:
//! points drawn by area, rays cast against every triangle, and the normal
//! of a square contact patch.

use nalgebra::{Point3, Vector3};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use crate::mesh::TriangleMesh;
use crate::plane::in_plane_axes;
use crate::transform::AffineTransform;

/// The posed triangles with their centroids, unit outward normals and
/// running areas.
pub(super) struct WorldSurface {
    corners: Vec<[Point3<f64>; 3]>,
    centroids: Vec<Point3<f64>>,
    normals: Vec<Vector3<f64>>,
    areas: Vec<f64>,
    running: Vec<f64>,
    /// Hits closer than this to a ray's origin are the origin's own surface.
    pub(super) epsilon: f64,
}

/// A point on the surface, its triangle and the triangle's normal.
#[derive(Clone, Copy)]
pub(super) struct SurfacePoint {
    pub(super) point: Point3<f64>,
    pub(super) triangle: usize,
    pub(super) normal: Vector3<f64>,
}

impl WorldSurface {
    /// The triangles of `mesh` moved by `pose` (a mirror keeps the normals
    /// outward); `None` when no triangle has area.
    pub(super) fn new(mesh: &TriangleMesh, pose: &AffineTransform) -> Option<WorldSurface> {
        let mirrors = pose.matrix().fixed_view::<3, 3>(0, 0).determinant() < 0.0;
        let sign = if mirrors { -1.0 } else { 1.0 };
        let mut surface = WorldSurface {
            corners: Vec::new(),
            centroids: Vec::new(),
            normals: Vec::new(),
            areas: Vec::new(),
            running: Vec::new(),
            epsilon: 0.0,
        };
        let mut total = 0.0;
        let (mut low, mut high) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
        for triangle in mesh.triangles() {
            let corners = triangle.map(|c| pose.apply(mesh.vertices()[c as usize].cast::<f64>()));
            let doubled = (corners[1] - corners[0]).cross(&(corners[2] - corners[0])) * sign;
            let area = 0.5 * doubled.norm();
            for corner in &corners {
                low = low.inf(&corner.coords);
                high = high.sup(&corner.coords);
            }
            total += area;
            surface.centroids.push(Point3::from(
                (corners[0].coords + corners[1].coords + corners[2].coords) / 3.0,
            ));
            surface.corners.push(corners);
            surface
                .normals
                .push(doubled.try_normalize(0.0).unwrap_or_default());
            surface.areas.push(area);
            surface.running.push(total);
        }
        surface.epsilon = 1e-9 * (high - low).norm();
        (total > 0.0).then_some(surface)
    }

    /// A point uniform by area: a triangle by its area, then a point
    /// uniform on it (the square-root warp).
    pub(super) fn sample(&self, rng: &mut ChaCha8Rng) -> SurfacePoint {
        let total = *self.running.last().expect("a surface has a triangle");
        let target = rng.random::<f64>() * total;
        let triangle = self
            .running
            .partition_point(|&sum| sum <= target)
            .min(self.running.len() - 1);
        let [a, b, c] = self.corners[triangle];
        let (root, r) = (rng.random::<f64>().sqrt(), rng.random::<f64>());
        let point =
            Point3::from(a.coords * (1.0 - root) + b.coords * (root * (1.0 - r)) + c.coords * (root * r));
        SurfacePoint {
            point,
            triangle,
            normal: self.normals[triangle],
        }
    }

    /// The nearest crossing of the ray from `origin` along `direction`
    /// (unit) with a triangle other than `skip`, farther than `epsilon`
    /// (Möller and Trumbore; ties to the lower triangle index).
    pub(super) fn cast(
        &self,
        origin: &Point3<f64>,
        direction: &Vector3<f64>,
        skip: usize,
    ) -> Option<(f64, SurfacePoint)> {
        let mut best: Option<(f64, usize)> = None;
        for (index, [a, b, c]) in self.corners.iter().enumerate() {
            if index == skip || self.areas[index] == 0.0 {
                continue;
            }
            let (edge1, edge2) = (b - a, c - a);
            let p = direction.cross(&edge2);
            let determinant = edge1.dot(&p);
            if determinant == 0.0 {
                continue;
            }
            let to_origin = origin - a;
            let u = to_origin.dot(&p) / determinant;
            if !(0.0..=1.0).contains(&u) {
                continue;
            }
            let q = to_origin.cross(&edge1);
            let v = direction.dot(&q) / determinant;
            if v < 0.0 || u + v > 1.0 {
                continue;
            }
            let t = edge2.dot(&q) / determinant;
            if t > self.epsilon && best.is_none_or(|(nearest, _)| t < nearest) {
                best = Some((t, index));
            }
        }
        best.map(|(t, triangle)| {
            let point = origin + direction * t;
            (
                t,
                SurfacePoint {
                    point,
                    triangle,
                    normal: self.normals[triangle],
                },
            )
        })
    }

    /// The contact normal over a square patch of side `size` centred on
    /// the contact, square to its triangle's normal: the area-weighted mean
    /// of the unit normals of the triangles whose centroids lie within the
    /// patch's box (half a side deep), the contact's own always. Its length
    /// before normalising, over the areas, is the contact's quality: 1 on a
    /// flat patch, less where it curves or is rough. `size` 0 gives the
    /// triangle's normal and quality 1.
    pub(super) fn patch_normal(&self, contact: &SurfacePoint, size: f64) -> (Vector3<f64>, f64) {
        if size == 0.0 {
            return (contact.normal, 1.0);
        }
        let normal = contact.normal;
        let [first, second] = in_plane_axes(&normal);
        let half = 0.5 * size;
        let (mut sum, mut area) = (Vector3::zeros(), 0.0);
        for (index, centroid) in self.centroids.iter().enumerate() {
            let offset = centroid - contact.point;
            let inside = [first, second, normal]
                .iter()
                .all(|axis| offset.dot(axis).abs() <= half);
            if inside || index == contact.triangle {
                sum += self.normals[index] * self.areas[index];
                area += self.areas[index];
            }
        }
        let length = sum.norm();
        if length == 0.0 || area == 0.0 {
            return (normal, 0.0);
        }
        (sum / length, length / area)
    }
}
