//! Registration cases with a known answer: a cloud and a copy of it moved
//! by a known rigid motion, then cropped, made noisy and given outliers, as
//! a second scan of the same scene would be.

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use vitreous::PointCloud;

/// A source cloud and the motion that carries it onto the target.
pub struct Case {
    pub target: PointCloud,
    pub source: PointCloud,
    /// Source coordinates into the target's.
    pub truth: Isometry3<f64>,
    /// The target's bounding-box diagonal.
    pub extent: f64,
}

/// How a case is made from a target cloud.
pub struct Distortion {
    /// Rotation angle range, degrees.
    pub degrees: (f64, f64),
    /// Translation length range, fractions of the extent.
    pub shift: (f64, f64),
    /// Noise sigma, fraction of the extent.
    pub noise: f64,
    /// Fraction of the source cropped away (by a random plane).
    pub cropped: f64,
    /// Outliers added, as a fraction of the source kept.
    pub outliers: f64,
}

/// The case of the SDK's registration checks: 5 to 30 degrees, 5 to 20% of
/// the extent, 0.5% noise, 30% cropped, 10% outliers.
pub const STANDARD: Distortion = Distortion {
    degrees: (5.0, 30.0),
    shift: (0.05, 0.2),
    noise: 0.005,
    cropped: 0.3,
    outliers: 0.1,
};

/// A random unit vector.
fn direction(rng: &mut ChaCha8Rng) -> Unit<Vector3<f64>> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        if v.norm() > 0.1 && v.norm() <= 1.0 {
            return Unit::new_normalize(v);
        }
    }
}

/// The bounding box of `cloud` in f64.
pub fn bounds(cloud: &PointCloud) -> (Vector3<f64>, Vector3<f64>) {
    let mut low = Vector3::repeat(f64::INFINITY);
    let mut high = Vector3::repeat(f64::NEG_INFINITY);
    for p in cloud.positions() {
        let p = p.coords.cast::<f64>();
        low = low.inf(&p);
        high = high.sup(&p);
    }
    (low, high)
}

/// A case made from `target` as `distortion` says, from `seed`.
pub fn case(target: &PointCloud, distortion: &Distortion, seed: u64) -> Case {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (low, high) = bounds(target);
    let extent = (high - low).norm();
    let centre = (low + high) / 2.0;
    let angle = rng
        .random_range(distortion.degrees.0..distortion.degrees.1)
        .to_radians();
    let rotation = UnitQuaternion::from_axis_angle(&direction(&mut rng), angle);
    let shift =
        direction(&mut rng).into_inner() * rng.random_range(distortion.shift.0..distortion.shift.1) * extent;
    // Turned about the target's centre, so the shift is what it says.
    let truth = Isometry3::from_parts(Translation3::from(centre + shift - rotation * centre), rotation);
    let cut = direction(&mut rng);
    let mut heights: Vec<f64> = target
        .positions()
        .iter()
        .map(|p| cut.dot(&p.coords.cast::<f64>()))
        .collect();
    heights.sort_by(f64::total_cmp);
    let limit = heights[((1.0 - distortion.cropped) * (heights.len() - 1) as f64) as usize];
    let noise = Normal::new(0.0, distortion.noise * extent).unwrap();
    let back = truth.inverse();
    let mut positions: Vec<Point3<f32>> = target
        .positions()
        .iter()
        .map(|p| p.cast::<f64>())
        .filter(|p| cut.dot(&p.coords) <= limit)
        .map(|p| {
            let jitter = Vector3::from_fn(|_, _| noise.sample(&mut rng));
            (back * p + jitter).cast::<f32>()
        })
        .collect();
    let outliers = (positions.len() as f64 * distortion.outliers) as usize;
    let margin = (high - low) * 0.1;
    for _ in 0..outliers {
        let inside =
            Vector3::from_fn(|axis, _| rng.random_range(low[axis] - margin[axis]..high[axis] + margin[axis]));
        positions.push((back * Point3::from(inside)).cast::<f32>());
    }
    Case {
        target: target.clone(),
        source: PointCloud::new(positions),
        truth,
        extent,
    }
}

/// The rotation error in degrees and the translation error as a fraction of
/// the extent of `found` against the case's truth, the translation measured
/// at the target's centre (where a rotation error moves nothing).
pub fn errors(case: &Case, found: &Isometry3<f64>) -> (f64, f64) {
    let (low, high) = bounds(&case.target);
    let centre = Point3::from((low + high) / 2.0);
    let rotation = (found.rotation * case.truth.rotation.inverse())
        .angle()
        .to_degrees();
    let at_centre = case.truth.inverse() * centre;
    let translation = (found * at_centre - centre).norm() / case.extent;
    (rotation, translation)
}

/// A start near the truth: turned by `degrees` about a random axis and
/// shifted by `shift` of the extent, from `seed`.
pub fn start_near(case: &Case, degrees: f64, shift: f64, seed: u64) -> Isometry3<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    let (low, high) = bounds(&case.target);
    let centre = (low + high) / 2.0;
    let turn = UnitQuaternion::from_axis_angle(&direction(&mut rng), degrees.to_radians());
    let offset = direction(&mut rng).into_inner() * shift * case.extent;
    let nudge = Isometry3::from_parts(Translation3::from(centre + offset - turn * centre), turn);
    nudge * case.truth
}
