//! Seeded synthetic scenes in millimetres, like the SDK documentation's
//! samples: the shipped `data/` files are made by these functions (see
//! `examples/make_sample_data.rs`), and benches use them at any size.
//!
//! Generation is serial and uses only IEEE-exact arithmetic (`+ - * /`,
//! `sqrt`) on a ChaCha8 stream: no `sin`, `exp` or `ln`, whose last bits vary
//! between platform maths libraries, so a seed gives the same bytes anywhere.

mod engine;
mod rng;
mod tabletop;
mod zoo;

pub use engine::engine_parts;
pub use tabletop::{TABLE_PLANE, tabletop_cans};
pub use zoo::Scene;

use crate::cloud::PointCloud;
use crate::mesh::TriangleMesh;

/// The sample mesh shipped in the crate's `data/` folder, by file name, as
/// `examples/make_sample_data.rs` writes it (binary little-endian PLY): a
/// capped can 30 mm across and 100 mm tall, in metres as the SDK's grasp
/// skills take meshes, along +z and centred at the origin, 40 sides and 4
/// rings, with vertex normals. Built with `sin` and `cos`, so its last bits
/// may differ between platforms' maths libraries (the sample test compares
/// it to within 1e-6).
///
/// ```
/// let (name, can) = vitreous::synthetic::sample_mesh();
/// assert_eq!(name, "can_mesh.ply");
/// assert!(can.is_watertight());
/// ```
#[must_use]
pub fn sample_mesh() -> (&'static str, TriangleMesh) {
    let mut can = TriangleMesh::cylinder(0.015, 0.1, 40, 4, true).expect("valid can dimensions");
    can.compute_vertex_normals();
    ("can_mesh.ply", can)
}

/// The sample files shipped in the crate's `data/` folder, by file name, as
/// `examples/make_sample_data.rs` writes them (binary little-endian PLY).
///
/// ```
/// let scenes = vitreous::synthetic::sample_scenes();
/// assert_eq!(scenes[0].0, "can_vertical_3_downsampled.ply");
/// ```
#[must_use]
pub fn sample_scenes() -> Vec<(&'static str, PointCloud)> {
    vec![
        ("can_vertical_3_downsampled.ply", tabletop_cans(60_000, 3)),
        ("engine_parts_0.ply", engine_parts(50_000, 0)),
    ]
}
