//! Meshes of simple solids, centred at the origin, oriented outward: the
//! SDK's cylinder, plane (a thin box), sphere and torus. Vertices are
//! computed in f64 and rounded once to f32.

mod cuboid;
mod cylinder;
mod sphere;
mod torus;

use nalgebra::Point3;

use super::TriangleMesh;
use crate::error::{Error, Result};

/// `resolution` must be at least `least`.
fn check_resolution(name: &'static str, resolution: usize, least: usize) -> Result<()> {
    if resolution < least {
        return Err(Error::parameter(
            name,
            format!("must be at least {least} for a valid mesh, got {resolution}"),
        ));
    }
    Ok(())
}

/// A mesh of f64 `vertices` (rounded to f32) and `triangles`, which are
/// valid by construction.
fn assembled(vertices: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>) -> Result<TriangleMesh> {
    let vertices = vertices
        .into_iter()
        .map(|v| Point3::from(v).cast::<f32>())
        .collect();
    TriangleMesh::new(vertices, triangles)
}

/// The point at `angle` (radians) on the circle of `radius` around the z
/// axis at height `z`.
fn on_circle(radius: f64, angle: f64, z: f64) -> [f64; 3] {
    let (sin, cos) = angle.sin_cos();
    [radius * cos, radius * sin, z]
}

/// The two triangles of the quad `a, b, c, d` (counter-clockwise seen from
/// outside).
fn quad(a: u32, b: u32, c: u32, d: u32) -> [[u32; 3]; 2] {
    [[a, b, c], [a, c, d]]
}
