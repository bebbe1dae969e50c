//! Sweeps of a spinning lidar over a street.

use super::ScenePoints;
use crate::cloud::PointCloud;
use crate::synthetic::rng::SceneRng;

/// The rings' count and the slopes (rise per unit of horizontal range) of
/// the lowest and highest.
const RINGS: usize = 64;
const LOWEST_SLOPE: f64 = -0.42;
const HIGHEST_SLOPE: f64 = 0.12;

/// The sensor's height and how far it moves along x between sweeps.
const SENSOR_HEIGHT: f64 = 1800.0;
const SWEEP_STEP: f64 = 700.0;

/// The farthest return off a surface, the range noise's standard deviation
/// and, for rays that meet nothing, the chance and reach of a far return
/// (foliage, dust).
const MAX_RANGE: f64 = 120_000.0;
const RANGE_NOISE: f64 = 20.0;
const FAR_RETURN: f64 = 0.03;
const FAR_REACH: f64 = 250_000.0;

/// Buildings, cars and a pole: axis-aligned boxes standing on the ground,
/// `[x0, x1, y0, y1, height]` in millimetres.
const BOXES: [[f64; 5]; 7] = [
    [12_000.0, 40_000.0, -30_000.0, -18_000.0, 9_000.0],
    [-60_000.0, -35_000.0, -20_000.0, 25_000.0, 15_000.0],
    [15_000.0, 22_000.0, 20_000.0, 30_000.0, 6_000.0],
    [5_000.0, 9_500.0, -4_500.0, -2_700.0, 1_500.0],
    [-12_000.0, -7_500.0, 3_000.0, 4_800.0, 1_500.0],
    [30_000.0, 34_500.0, 5_000.0, 6_800.0, 1_600.0],
    [3_000.0, 3_300.0, 6_000.0, 6_300.0, 6_000.0],
];

pub(super) fn generate(points: usize, seed: u64) -> PointCloud {
    let mut rng = SceneRng::new(seed);
    let mut scene = ScenePoints::with_capacity(points);
    let steps = (points / RINGS).max(8);
    // A rotation by about 2 pi / steps, from the tangent of its half angle,
    // so that only IEEE-exact operations turn the beam.
    let half = std::f64::consts::PI / steps as f64;
    let turn = (
        (1.0 - half * half) / (1.0 + half * half),
        2.0 * half / (1.0 + half * half),
    );
    let mut sweep = 0;
    while scene.len() < points {
        let sensor = [SWEEP_STEP * f64::from(sweep), 0.0, SENSOR_HEIGHT];
        let (mut cos, mut sin) = (1.0f64, 0.0f64);
        for _ in 0..steps {
            for ring in 0..RINGS {
                if scene.len() == points {
                    break;
                }
                let slope = LOWEST_SLOPE + (HIGHEST_SLOPE - LOWEST_SLOPE) * ring as f64 / (RINGS - 1) as f64;
                let ray = [cos, sin, slope];
                let ray_length = (1.0 + slope * slope).sqrt();
                let (range, normal, shade) = match first_hit(sensor, ray) {
                    Some((range, normal)) => (range, normal, 200.0 - range / 1000.0),
                    None if rng.uniform(0.0, 1.0) < FAR_RETURN => {
                        (rng.uniform(MAX_RANGE, FAR_REACH), [-cos, -sin, 0.0], 40.0)
                    }
                    None => continue,
                };
                let range = range + RANGE_NOISE * rng.gauss() / ray_length;
                let position = [0, 1, 2].map(|axis| sensor[axis] + range * ray[axis]);
                scene.push(position, normal, [shade; 3]);
            }
            let turned = (cos * turn.0 - sin * turn.1, sin * turn.0 + cos * turn.1);
            let length = (turned.0 * turned.0 + turned.1 * turned.1).sqrt();
            (cos, sin) = (turned.0 / length, turned.1 / length);
        }
        sweep += 1;
    }
    scene.into_cloud()
}

/// The horizontal range at which `ray` (unit horizontal part) from `sensor`
/// first meets the ground or a box within [`MAX_RANGE`], with the surface's
/// normal.
fn first_hit(sensor: [f64; 3], ray: [f64; 3]) -> Option<(f64, [f64; 3])> {
    let mut nearest = (ray[2] < 0.0)
        .then(|| (-sensor[2] / ray[2], [0.0, 0.0, 1.0]))
        .filter(|(range, _)| *range <= MAX_RANGE);
    for [x0, x1, y0, y1, height] in BOXES {
        if let Some((range, normal)) = box_entry(sensor, ray, [[x0, x1], [y0, y1], [0.0, height]])
            && nearest.is_none_or(|(best, _)| range < best)
            && range <= MAX_RANGE
        {
            nearest = Some((range, normal));
        }
    }
    nearest
}

/// Where `ray` from `sensor` (outside the box) enters the box `slabs`, by
/// the slab method: the ray parameter and the entered face's normal.
fn box_entry(sensor: [f64; 3], ray: [f64; 3], slabs: [[f64; 2]; 3]) -> Option<(f64, [f64; 3])> {
    let (mut enter, mut leave, mut face) = (0.0f64, f64::INFINITY, None);
    for axis in 0..3 {
        if ray[axis] == 0.0 {
            if sensor[axis] < slabs[axis][0] || sensor[axis] > slabs[axis][1] {
                return None;
            }
            continue;
        }
        let [near, far] = if ray[axis] > 0.0 {
            [slabs[axis][0], slabs[axis][1]]
        } else {
            [slabs[axis][1], slabs[axis][0]]
        };
        let (t_near, t_far) = (
            (near - sensor[axis]) / ray[axis],
            (far - sensor[axis]) / ray[axis],
        );
        if t_near > enter {
            enter = t_near;
            let mut normal = [0.0; 3];
            normal[axis] = -ray[axis].signum();
            face = Some(normal);
        }
        leave = leave.min(t_far);
    }
    face.filter(|_| enter <= leave).map(|normal| (enter, normal))
}
