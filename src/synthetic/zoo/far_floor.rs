//! A large floor far from the origin.

use super::ScenePoints;
use crate::cloud::PointCloud;
use crate::synthetic::rng::SceneRng;

/// Where the floor's corner is, in millimetres.
const CORNER: [f64; 3] = [100_000.0, 100_000.0, 100_000.0];

/// The floor's side.
const SIDE: f64 = 20_000.0;

/// The floor's rise along x and along y, per unit.
const SLOPE: [f64; 2] = [0.01, -0.005];

pub(super) fn generate(points: usize, seed: u64) -> PointCloud {
    let mut rng = SceneRng::new(seed);
    let mut scene = ScenePoints::with_capacity(points);
    let length = (1.0 + SLOPE[0] * SLOPE[0] + SLOPE[1] * SLOPE[1]).sqrt();
    let up = [-SLOPE[0] / length, -SLOPE[1] / length, 1.0 / length];
    while scene.len() < points {
        let (u, v) = (rng.uniform(0.0, SIDE), rng.uniform(0.0, SIDE));
        let height = SLOPE[0] * u + SLOPE[1] * v + rng.gauss();
        let position = [CORNER[0] + u, CORNER[1] + v, CORNER[2] + height];
        let shade = rng.uniform(-10.0, 10.0);
        scene.push(position, up, [128.0 + shade, 124.0 + shade, 118.0 + shade]);
    }
    scene.into_cloud()
}
