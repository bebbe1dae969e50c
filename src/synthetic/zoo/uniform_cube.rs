//! Points uniform in a cube of 1 m.

use super::ScenePoints;
use crate::cloud::PointCloud;
use crate::synthetic::rng::SceneRng;

pub(super) fn generate(points: usize, seed: u64) -> PointCloud {
    let mut rng = SceneRng::new(seed);
    let mut scene = ScenePoints::with_capacity(points);
    while scene.len() < points {
        let position = [0; 3].map(|_| rng.uniform(0.0, 1000.0));
        let normal = rng.unit_sphere();
        let color = [0; 3].map(|_| rng.uniform(0.0, 255.0));
        scene.push(position, normal, color);
    }
    scene.into_cloud()
}
