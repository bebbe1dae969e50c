//! The torus.

use std::f64::consts::PI;

use super::{TriangleMesh, assembled, check_resolution, on_circle, quad};
use crate::check;
use crate::error::{Error, Result};

impl TriangleMesh {
    /// A torus around the z axis, centred at the origin, its tube's centre
    /// `torus_radius` from the axis and the tube `tube_radius` thick (as
    /// Open3D's `create_torus`): `radial_resolution` cross-sections around
    /// the axis, each of `tubular_resolution` vertices around the tube,
    /// quads between them split in two. Watertight, oriented outward.
    ///
    /// # Errors
    /// Either radius not finite and `> 0`, or `tube_radius >=
    /// torus_radius` (the tube would cross the axis); either resolution
    /// below 3.
    ///
    /// ```
    /// use std::f64::consts::PI;
    ///
    /// let ring = vitreous::TriangleMesh::torus(2.0, 0.5, 40, 20)?;
    /// assert_eq!(ring.len(), 40 * 20);
    /// assert!(ring.is_watertight() && ring.is_orientable());
    /// assert!((ring.volume()? / (2.0 * PI * PI * 2.0 * 0.25) - 1.0).abs() < 0.03);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn torus(
        torus_radius: f64,
        tube_radius: f64,
        radial_resolution: usize,
        tubular_resolution: usize,
    ) -> Result<TriangleMesh> {
        check::positive("torus_radius", torus_radius)?;
        check::positive("tube_radius", tube_radius)?;
        if tube_radius >= torus_radius {
            return Err(Error::parameter(
                "tube_radius",
                format!("must be below torus_radius ({torus_radius}), got {tube_radius}"),
            ));
        }
        check_resolution("radial_resolution", radial_resolution, 3)?;
        check_resolution("tubular_resolution", tubular_resolution, 3)?;
        let mut vertices = Vec::with_capacity(radial_resolution * tubular_resolution);
        for section in 0..radial_resolution {
            let around_axis = 2.0 * PI * section as f64 / radial_resolution as f64;
            for step in 0..tubular_resolution {
                let around_tube = 2.0 * PI * step as f64 / tubular_resolution as f64;
                let (sin, cos) = around_tube.sin_cos();
                vertices.push(on_circle(
                    torus_radius + tube_radius * cos,
                    around_axis,
                    tube_radius * sin,
                ));
            }
        }
        let at = |section: usize, step: usize| {
            ((section % radial_resolution) * tubular_resolution + step % tubular_resolution) as u32
        };
        let mut triangles = Vec::with_capacity(2 * radial_resolution * tubular_resolution);
        for section in 0..radial_resolution {
            for step in 0..tubular_resolution {
                triangles.extend(quad(
                    at(section, step),
                    at(section + 1, step),
                    at(section + 1, step + 1),
                    at(section, step + 1),
                ));
            }
        }
        assembled(vertices, triangles)
    }
}
