//! A depth camera's view of the tabletop, with ray noise and flying pixels.

use super::ScenePoints;
use crate::cloud::PointCloud;
use crate::synthetic::TABLE_PLANE;
use crate::synthetic::rng::SceneRng;

/// The tangent of half the horizontal field of view.
const HALF_FIELD: f64 = 0.45;

/// The noise's standard deviation along the ray per squared millimetre of
/// depth: about 1.4 mm at the table's 680 mm, as structured-light sensors.
const NOISE_PER_SQUARED_DEPTH: f64 = 3e-6;

/// The share of flying pixels, and how far along their ray they may fall,
/// as fractions of the surface's depth.
const FLYING: f64 = 0.03;
const FLYING_NEAR: f64 = 0.4;
const FLYING_FAR: f64 = 1.3;

/// The cans, as in [`crate::synthetic::tabletop_cans`]: centre on the table
/// (across, along) and colour; their radius and height.
const CANS: [([f64; 2], [f64; 3]); 3] = [
    ([-120.0, -40.0], [200.0, 30.0, 30.0]),
    ([40.0, 60.0], [30.0, 60.0, 200.0]),
    ([160.0, -70.0], [180.0, 180.0, 190.0]),
];
const CAN_RADIUS: f64 = 33.0;
const CAN_HEIGHT: f64 = 122.0;

/// The table's colour.
const WOOD: [f64; 3] = [150.0, 111.0, 80.0];

pub(super) fn generate(points: usize, seed: u64) -> PointCloud {
    let mut rng = SceneRng::new(seed);
    let table = TableFrame::new();
    let width = ((points as f64 * 4.0 / 3.0).sqrt().ceil() as usize).max(1);
    let height = points.div_ceil(width);
    let focal = width as f64 / (2.0 * HALF_FIELD);
    let mut scene = ScenePoints::with_capacity(points);
    'rows: for row in 0..height {
        for column in 0..width {
            if scene.len() == points {
                break 'rows;
            }
            let ray = [
                (column as f64 + 0.5 - width as f64 / 2.0) / focal,
                (row as f64 + 0.5 - height as f64 / 2.0) / focal,
                1.0,
            ];
            let (depth, normal, color) = table.hit(ray);
            let depth = if rng.uniform(0.0, 1.0) < FLYING {
                depth * rng.uniform(FLYING_NEAR, FLYING_FAR)
            } else {
                depth + NOISE_PER_SQUARED_DEPTH * depth * depth * rng.gauss()
            };
            let shade = rng.uniform(-8.0, 8.0);
            scene.push(ray.map(|v| v * depth), normal, color.map(|c| c + shade));
        }
    }
    scene.into_cloud()
}

/// The table's frame: the sensor (the origin) is `height` above it along `up`.
struct TableFrame {
    across: [f64; 3],
    along: [f64; 3],
    up: [f64; 3],
    height: f64,
}

impl TableFrame {
    fn new() -> Self {
        let [a, b, c, height] = TABLE_PLANE;
        let up = [a, b, c];
        let across = normalize(cross(up, [1.0, 0.0, 0.0]));
        let along = cross(up, across);
        TableFrame {
            across,
            along,
            up,
            height,
        }
    }

    /// Where `ray` (from the sensor, with z = 1) first meets a can or the
    /// table: its depth (z), the surface's normal and colour.
    fn hit(&self, ray: [f64; 3]) -> (f64, [f64; 3], [f64; 3]) {
        let [du, dv, dh] = [self.across, self.along, self.up].map(|axis| dot(ray, axis));
        let mut nearest = (-self.height / dh.min(-1e-9), self.up, WOOD);
        for ([cu, cv], color) in CANS {
            let top = (CAN_HEIGHT - self.height) / dh.min(-1e-9);
            let (tu, tv) = (top * du - cu, top * dv - cv);
            if tu * tu + tv * tv < CAN_RADIUS * CAN_RADIUS && top < nearest.0 {
                nearest = (top, self.up, color);
            }
            let a = du * du + dv * dv;
            let b = -2.0 * (du * cu + dv * cv);
            let c = cu * cu + cv * cv - CAN_RADIUS * CAN_RADIUS;
            let discriminant = b * b - 4.0 * a * c;
            if discriminant > 0.0 {
                let side = (-b - discriminant.sqrt()) / (2.0 * a);
                let rise = self.height + side * dh;
                if side > 0.0 && side < nearest.0 && (0.0..=CAN_HEIGHT).contains(&rise) {
                    let (nu, nv) = ((side * du - cu) / CAN_RADIUS, (side * dv - cv) / CAN_RADIUS);
                    let normal = [0, 1, 2].map(|i| self.across[i] * nu + self.along[i] * nv);
                    nearest = (side, normal, color);
                }
            }
        }
        nearest
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn normalize(v: [f64; 3]) -> [f64; 3] {
    let length = dot(v, v).sqrt();
    v.map(|c| c / length)
}
