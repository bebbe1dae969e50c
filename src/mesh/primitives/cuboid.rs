//! The box, which the SDK's plane mesh is.

use super::{TriangleMesh, assembled, quad};
use crate::check;
use crate::error::Result;

/// The box's faces, each a quad of corners counter-clockwise seen from
/// outside; corner `i` is at `+` along x when bit 0 is set, y bit 1, z bit 2.
const FACES: [[u32; 4]; 6] = [
    [0, 2, 3, 1],
    [4, 5, 7, 6],
    [0, 1, 5, 4],
    [2, 6, 7, 3],
    [0, 4, 6, 2],
    [1, 3, 7, 5],
];

impl TriangleMesh {
    /// A box of the three dimensions centred at the origin: 8 corners, 12
    /// triangles, watertight, oriented outward. The SDK's plane mesh is a
    /// thin one (`z_dimension` small), so that it is closed.
    ///
    /// # Errors
    /// A dimension not finite and `> 0`, named as the SDK names it.
    ///
    /// ```
    /// let slab = vitreous::TriangleMesh::cuboid(1.0, 2.0, 0.01)?;
    /// assert_eq!((slab.len(), slab.triangle_count()), (8, 12));
    /// assert!((slab.volume()? - 0.02).abs() < 1e-7);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn cuboid(x_dimension: f64, y_dimension: f64, z_dimension: f64) -> Result<TriangleMesh> {
        check::positive("x_dimension", x_dimension)?;
        check::positive("y_dimension", y_dimension)?;
        check::positive("z_dimension", z_dimension)?;
        let half = [x_dimension, y_dimension, z_dimension].map(|d| d / 2.0);
        let vertices = (0..8)
            .map(|corner| {
                std::array::from_fn(|axis| {
                    if corner >> axis & 1 == 1 {
                        half[axis]
                    } else {
                        -half[axis]
                    }
                })
            })
            .collect();
        let triangles = FACES.iter().flat_map(|&[a, b, c, d]| quad(a, b, c, d)).collect();
        assembled(vertices, triangles)
    }
}
