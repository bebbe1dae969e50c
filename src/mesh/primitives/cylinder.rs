//! The cylinder, open or capped.

use std::f64::consts::PI;

use super::{TriangleMesh, assembled, check_resolution, on_circle, quad};
use crate::check;
use crate::error::Result;

impl TriangleMesh {
    /// A cylinder of `radius` along +z, centred at the origin and spanning
    /// `[-height / 2, height / 2]` (as Open3D's `create_cylinder`):
    /// `height_resolution + 1` rings of `radial_resolution` vertices,
    /// bottom to top, quads between them split in two; with `capped`, a
    /// centre vertex at each end (after the rings, bottom then top) and a
    /// fan closing each end, so the mesh is watertight. Oriented outward.
    ///
    /// # Errors
    /// `radius` or `height` not finite and `> 0`; `radial_resolution`
    /// below 3; `height_resolution` of 0.
    ///
    /// ```
    /// let can = vitreous::TriangleMesh::cylinder(1.0, 2.0, 20, 4, true)?;
    /// assert_eq!(can.len(), 5 * 20 + 2);
    /// assert!(can.is_watertight());
    /// assert!(!vitreous::TriangleMesh::cylinder(1.0, 2.0, 20, 4, false)?.is_watertight());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn cylinder(
        radius: f64,
        height: f64,
        radial_resolution: usize,
        height_resolution: usize,
        capped: bool,
    ) -> Result<TriangleMesh> {
        check::positive("radius", radius)?;
        check::positive("height", height)?;
        check_resolution("radial_resolution", radial_resolution, 3)?;
        check_resolution("height_resolution", height_resolution, 1)?;
        let mut vertices = Vec::with_capacity((height_resolution + 1) * radial_resolution + 2);
        for ring in 0..=height_resolution {
            let z = -height / 2.0 + height * ring as f64 / height_resolution as f64;
            for step in 0..radial_resolution {
                let angle = 2.0 * PI * step as f64 / radial_resolution as f64;
                vertices.push(on_circle(radius, angle, z));
            }
        }
        let at = |ring: usize, step: usize| (ring * radial_resolution + step % radial_resolution) as u32;
        let mut triangles = Vec::new();
        for ring in 0..height_resolution {
            for step in 0..radial_resolution {
                triangles.extend(quad(
                    at(ring, step),
                    at(ring, step + 1),
                    at(ring + 1, step + 1),
                    at(ring + 1, step),
                ));
            }
        }
        if capped {
            let bottom = vertices.len() as u32;
            vertices.push([0.0, 0.0, -height / 2.0]);
            vertices.push([0.0, 0.0, height / 2.0]);
            for step in 0..radial_resolution {
                triangles.push([bottom, at(0, step + 1), at(0, step)]);
                triangles.push([
                    bottom + 1,
                    at(height_resolution, step),
                    at(height_resolution, step + 1),
                ]);
            }
        }
        assembled(vertices, triangles)
    }
}
