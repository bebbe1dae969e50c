//! The UV sphere.

use std::f64::consts::PI;

use super::{TriangleMesh, assembled, check_resolution, on_circle, quad};
use crate::check;
use crate::error::Result;

impl TriangleMesh {
    /// A sphere of `radius` around the origin, tessellated as Open3D's
    /// `create_sphere`: the two poles on the z axis, `resolution - 1`
    /// rings of latitude between them, each of `2 * resolution` vertices
    /// (so `resolution` is the number of edges along a meridian from pole to
    /// pole), quads between rings split in two and fans at the poles:
    /// `2 + 2 * resolution * (resolution - 1)` vertices. Watertight,
    /// oriented outward.
    ///
    /// # Errors
    /// `radius` not finite and `> 0`; `resolution` below 3.
    ///
    /// ```
    /// let sphere = vitreous::TriangleMesh::sphere(1.0, 20)?;
    /// assert_eq!(sphere.len(), 2 + 2 * 20 * 19);
    /// assert!(sphere.is_watertight());
    /// assert!((sphere.volume()? - 4.0 / 3.0 * std::f64::consts::PI).abs() < 0.05);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn sphere(radius: f64, resolution: usize) -> Result<TriangleMesh> {
        check::positive("radius", radius)?;
        check_resolution("resolution", resolution, 3)?;
        let around = 2 * resolution;
        let mut vertices = vec![[0.0, 0.0, radius], [0.0, 0.0, -radius]];
        for ring in 1..resolution {
            let polar = PI * ring as f64 / resolution as f64;
            for step in 0..around {
                let azimuth = 2.0 * PI * step as f64 / around as f64;
                vertices.push(on_circle(radius * polar.sin(), azimuth, radius * polar.cos()));
            }
        }
        let at = |ring: usize, step: usize| (2 + (ring - 1) * around + step % around) as u32;
        let mut triangles = Vec::with_capacity(2 * around * (resolution - 1));
        for step in 0..around {
            triangles.push([0, at(1, step), at(1, step + 1)]);
            triangles.push([1, at(resolution - 1, step + 1), at(resolution - 1, step)]);
            for ring in 1..resolution - 1 {
                let [upper, lower] = [ring, ring + 1];
                triangles.extend(quad(
                    at(upper, step),
                    at(lower, step),
                    at(lower, step + 1),
                    at(upper, step + 1),
                ));
            }
        }
        assembled(vertices, triangles)
    }
}
