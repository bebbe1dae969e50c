//! Engine parts on a floor patch, with normals.

use nalgebra::{Point3, Vector3};

use crate::cloud::PointCloud;
use crate::synthetic::rng::SceneRng;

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
