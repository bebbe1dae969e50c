//! The tabletop of the SDK's can example: cans on a tilted table.

use nalgebra::{Point3, Vector3};

use crate::cloud::PointCloud;
use crate::synthetic::rng::SceneRng;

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
