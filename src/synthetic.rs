//! Seeded synthetic scenes in millimetres, like the SDK documentation's
//! samples: the shipped `data/` files are made by these functions (see
//! `examples/make_sample_data.rs`), and benches use them at any size.
//!
//! Generation is serial and uses only IEEE-exact arithmetic (`+ - * /`,
//! `sqrt`) on a ChaCha8 stream: no `sin`, `exp` or `ln`, whose last bits vary
//! between platform maths libraries, so a seed gives the same bytes anywhere.

use nalgebra::{Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::cloud::PointCloud;

/// The table plane of the SDK's `can_vertical_3_downsampled.ply` example,
/// `[a, b, c, d]` with unit `(a, b, c)`; the sensor (the origin) is on its
/// positive side.
///
/// ```
/// let [a, b, c, d] = vitreous::synthetic::TABLE_PLANE;
/// assert!((a * a + b * b + c * c - 1.0).abs() < 1e-12 && d > 0.0);
/// ```
pub const TABLE_PLANE: [f64; 4] = [
    0.028344755192329624,
    -0.5747207168510667,
    -0.8178585895344518,
    555.4890362620131,
];

/// Cans standing on a tilted table ([`TABLE_PLANE`]) seen from a sensor at the
/// origin: about 55% table points with 0.8 mm sensor noise, 40% on three cans
/// (radius 33 mm, height 122 mm) and 5% outliers 60 to 250 mm below the table.
/// Positions and colours, `points` in all.
///
/// ```
/// use vitreous::{Plane, synthetic};
///
/// let scene = synthetic::tabletop_cans(10_000, 7);
/// let table = Plane::from_coefficients(synthetic::TABLE_PLANE)?;
/// let on_table = scene.filter_by_plane_distance(&table, 4.0)?;
/// assert!(on_table.len() > 5_000 && on_table.len() < 6_000);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[must_use]
pub fn tabletop_cans(points: usize, seed: u64) -> PointCloud {
    let [a, b, c, d] = TABLE_PLANE;
    let up = Vector3::new(a, b, c);
    let origin = Point3::from(-d * up);
    let across = up.cross(&Vector3::x()).normalize();
    let along = up.cross(&across);
    let frame = |u: f64, v: f64, h: f64| origin + across * u + along * v + up * h;
    let cans = [
        (-120.0, -40.0, [200, 30, 30]),
        (40.0, 60.0, [30, 60, 200]),
        (160.0, -70.0, [180, 180, 190]),
    ];
    let (radius, height) = (33.0, 122.0);
    let mut rng = SceneRng::new(seed);
    let mut positions = Vec::with_capacity(points);
    let mut colors = Vec::with_capacity(points);
    while positions.len() < points {
        let pick = rng.uniform(0.0, 1.0);
        let (point, color) = if pick < 0.55 {
            let (u, v) = (rng.uniform(-300.0, 300.0), rng.uniform(-200.0, 200.0));
            if cans
                .iter()
                .any(|(cu, cv, _)| (u - cu) * (u - cu) + (v - cv) * (v - cv) < radius * radius)
            {
                continue;
            }
            let shade = rng.uniform(-12.0, 12.0);
            (
                frame(u, v, 0.8 * rng.gauss()),
                [150.0 + shade, 111.0 + shade, 80.0 + shade],
            )
        } else if pick < 0.95 {
            let (cu, cv, color) = cans[((pick - 0.55) / 0.4 * 3.0) as usize % 3];
            let (cos, sin) = rng.unit_circle();
            let point = if rng.uniform(0.0, 1.0) < 0.8 {
                let r = radius + 0.8 * rng.gauss();
                frame(cu + r * cos, cv + r * sin, rng.uniform(0.0, height))
            } else {
                let r = radius * rng.uniform(0.0, 1.0).sqrt();
                frame(cu + r * cos, cv + r * sin, height + 0.8 * rng.gauss())
            };
            (point, color.map(f64::from))
        } else {
            let (u, v) = (rng.uniform(-300.0, 300.0), rng.uniform(-200.0, 200.0));
            (frame(u, v, -rng.uniform(60.0, 250.0)), [90.0; 3])
        };
        positions.push(point.cast::<f32>());
        colors.push(color.map(|channel| channel.round().clamp(0.0, 255.0) as u8));
    }
    PointCloud::new(positions)
        .with_colors(colors)
        .expect("one colour per position")
}

/// Engine parts resting on the `z = 0` plane (a floor patch of 500 x 400 mm
/// with 0.5 mm noise, two blocks, a standing piston and a flange ring), with
/// outward normals and metal colours, `points` in all. About half the points
/// are floor.
///
/// ```
/// let scene = vitreous::synthetic::engine_parts(5_000, 1);
/// assert_eq!(scene.len(), 5_000);
/// assert!(scene.positions().iter().all(|p| p.z > -3.0));
/// assert!(scene.normals().is_some());
/// ```
#[must_use]
pub fn engine_parts(points: usize, seed: u64) -> PointCloud {
    let mut rng = SceneRng::new(seed);
    let mut positions = Vec::with_capacity(points);
    let mut normals = Vec::with_capacity(points);
    let mut colors = Vec::with_capacity(points);
    let blocks = [
        ([-180.0, 20.0], [120.0, 80.0, 60.0]),
        ([-170.0, -150.0], [50.0, 50.0, 25.0]),
    ];
    let piston = ([100.0, -60.0], 40.0, 90.0);
    let flange = ([130.0, 110.0], 30.0, 70.0, 15.0);
    let inside_part = |x: f64, y: f64| {
        blocks
            .iter()
            .any(|([bx, by], [w, l, _])| x >= *bx && x <= bx + w && y >= *by && y <= by + l)
            || (x - piston.0[0]) * (x - piston.0[0]) + (y - piston.0[1]) * (y - piston.0[1])
                < piston.1 * piston.1
            || (x - flange.0[0]) * (x - flange.0[0]) + (y - flange.0[1]) * (y - flange.0[1])
                < flange.2 * flange.2
    };
    while positions.len() < points {
        let pick = rng.uniform(0.0, 1.0);
        let (point, normal, color) = if pick < 0.5 {
            let (x, y) = (rng.uniform(-250.0, 250.0), rng.uniform(-200.0, 200.0));
            if inside_part(x, y) {
                continue;
            }
            let shade = rng.uniform(-6.0, 6.0);
            ([x, y, 0.5 * rng.gauss()], [0.0, 0.0, 1.0], [70.0 + shade; 3])
        } else if pick < 0.75 {
            let ([bx, by], [w, l, h]) = blocks[usize::from(pick >= 0.68)];
            let (point, normal) = box_surface(&mut rng, [bx, by], [w, l, h]);
            (point, normal, [150.0, 155.0, 160.0])
        } else if pick < 0.9 {
            let ([cx, cy], r, h) = piston;
            let (cos, sin) = rng.unit_circle();
            if rng.uniform(0.0, 1.0) < 0.7 {
                (
                    [cx + r * cos, cy + r * sin, rng.uniform(0.0, h)],
                    [cos, sin, 0.0],
                    [190.0, 185.0, 170.0],
                )
            } else {
                let s = r * rng.uniform(0.0, 1.0).sqrt();
                (
                    [cx + s * cos, cy + s * sin, h],
                    [0.0, 0.0, 1.0],
                    [200.0, 195.0, 180.0],
                )
            }
        } else {
            let ([cx, cy], inner, outer, h) = flange;
            let (cos, sin) = rng.unit_circle();
            let choice = rng.uniform(0.0, 1.0);
            if choice < 0.6 {
                let s = (inner * inner + (outer * outer - inner * inner) * rng.uniform(0.0, 1.0)).sqrt();
                (
                    [cx + s * cos, cy + s * sin, h],
                    [0.0, 0.0, 1.0],
                    [120.0, 100.0, 60.0],
                )
            } else {
                let (r, sign) = if choice < 0.85 {
                    (outer, 1.0)
                } else {
                    (inner, -1.0)
                };
                let z = rng.uniform(0.0, h);
                (
                    [cx + r * cos, cy + r * sin, z],
                    [sign * cos, sign * sin, 0.0],
                    [110.0, 90.0, 55.0],
                )
            }
        };
        positions.push(Point3::from(point.map(|v| v as f32)));
        normals.push(Vector3::from(normal.map(|v| v as f32)));
        colors.push(color.map(|channel: f64| channel.round().clamp(0.0, 255.0) as u8));
    }
    PointCloud::from_parts(positions, Some(normals), Some(colors)).expect("one attribute per position")
}

/// A point on the top or the four sides of an axis-aligned box standing on `z = 0`.
fn box_surface(rng: &mut SceneRng, corner: [f64; 2], size: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let [x0, y0] = corner;
    let [w, l, h] = size;
    let areas = [w * l, w * h, w * h, l * h, l * h];
    let mut pick = rng.uniform(0.0, areas.iter().sum());
    let face = areas
        .iter()
        .position(|area| {
            pick -= area;
            pick < 0.0
        })
        .unwrap_or(4);
    let (s, t) = (rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0));
    match face {
        0 => ([x0 + s * w, y0 + t * l, h], [0.0, 0.0, 1.0]),
        1 => ([x0 + s * w, y0, t * h], [0.0, -1.0, 0.0]),
        2 => ([x0 + s * w, y0 + l, t * h], [0.0, 1.0, 0.0]),
        3 => ([x0, y0 + s * l, t * h], [-1.0, 0.0, 0.0]),
        _ => ([x0 + w, y0 + s * l, t * h], [1.0, 0.0, 0.0]),
    }
}

/// The scenes' random numbers, from IEEE-exact operations only.
struct SceneRng(ChaCha8Rng);

impl SceneRng {
    fn new(seed: u64) -> Self {
        SceneRng(ChaCha8Rng::seed_from_u64(seed))
    }

    fn uniform(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.0.random::<f64>()
    }

    /// Approximately standard normal: the Irwin–Hall sum of twelve uniforms, less six.
    fn gauss(&mut self) -> f64 {
        (0..12).map(|_| self.0.random::<f64>()).sum::<f64>() - 6.0
    }

    /// A uniformly distributed unit vector in the plane, by rejection.
    fn unit_circle(&mut self) -> (f64, f64) {
        loop {
            let (x, y) = (self.uniform(-1.0, 1.0), self.uniform(-1.0, 1.0));
            let r2 = x * x + y * y;
            if r2 > 1e-6 && r2 <= 1.0 {
                let r = r2.sqrt();
                return (x / r, y / r);
            }
        }
    }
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
