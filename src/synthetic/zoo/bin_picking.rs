//! Small parts scattered through a bin, mostly empty space.

use super::ScenePoints;
use crate::cloud::PointCloud;
use crate::synthetic::rng::SceneRng;

/// Parts in the bin, whatever the point count.
const PARTS: usize = 400;

/// The bin's inner size, millimetres.
const BIN: [f64; 3] = [600.0, 400.0, 300.0];

pub(super) fn generate(points: usize, seed: u64) -> PointCloud {
    let mut rng = SceneRng::new(seed);
    let mut scene = ScenePoints::with_capacity(points);
    for part in 0..PARTS {
        let centre = BIN.map(|side| rng.uniform(0.0, side));
        let radius = rng.uniform(6.0, 15.0);
        let color = [0; 3].map(|_| rng.uniform(40.0, 230.0));
        let count = points * (part + 1) / PARTS - points * part / PARTS;
        for _ in 0..count {
            let normal = rng.unit_sphere();
            let r = radius + 0.2 * rng.gauss();
            let position = [0, 1, 2].map(|axis| centre[axis] + r * normal[axis]);
            scene.push(position, normal, color);
        }
    }
    scene.into_cloud()
}
