//! An object scan with far outliers.

use super::ScenePoints;
use crate::cloud::PointCloud;
use crate::synthetic::engine_parts;
use crate::synthetic::rng::SceneRng;

/// The share of outliers.
const OUTLIERS: f64 = 0.05;

/// The object's centre and the outliers' greatest distance from it.
const CENTRE: [f64; 3] = [0.0, 0.0, 30.0];
const REACH: f64 = 25_000.0;

/// Mixed into the seed of the outliers' draws, which come from a stream of
/// their own so that the object is exactly [`engine_parts`] of the seed.
const OUTLIER_STREAM: u64 = 0x0b1e_c7ed;

/// The object's half size: no outlier is nearer the centre.
const NEAREST: f64 = 250.0;

pub(super) fn generate(points: usize, seed: u64) -> PointCloud {
    let mut rng = SceneRng::new(seed ^ OUTLIER_STREAM);
    let object = engine_parts(points, seed);
    let (positions, normals, colors) = object.into_parts();
    let normals = normals.expect("engine parts have normals");
    let colors = colors.expect("engine parts have colours");
    let mut scene = ScenePoints::with_capacity(points);
    let mut next = 0;
    while scene.len() < points {
        if rng.uniform(0.0, 1.0) < OUTLIERS {
            let direction = rng.unit_sphere();
            let u = rng.uniform(0.0, 1.0);
            let distance = NEAREST + (REACH - NEAREST) * u * u;
            let position = [0, 1, 2].map(|axis| CENTRE[axis] + distance * direction[axis]);
            scene.push(position, rng.unit_sphere(), [90.0; 3]);
        } else {
            scene.push(
                positions[next].coords.map(f64::from).into(),
                normals[next].map(f64::from).into(),
                colors[next].map(f64::from),
            );
            next += 1;
        }
    }
    scene.into_cloud()
}
