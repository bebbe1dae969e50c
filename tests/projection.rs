//! Projection onto a plane: properties against an f64 reference, noise
//! statistics, determinism across thread counts, and large far-off clouds.

mod common;

use common::{cloud, cloud_bytes, plane_coefficients, reference_distance, reference_plane, with_threads};
use nalgebra::Point3;
use proptest::prelude::*;
use vitreous::{
    Error, Plane, PointCloud, WhiteNoise, project_point_cloud_to_plane,
    project_point_cloud_to_plane_defined_by_point_normal,
};

/// How far an f32 point may sit off the plane after rounding: half an ulp of
/// each coordinate, summed.
fn rounding_slack(p: &Point3<f32>) -> f64 {
    p.iter()
        .map(|v| f64::from(v.abs().max(f32::MIN_POSITIVE)) * f64::from(f32::EPSILON))
        .sum::<f64>()
        + 1e-30
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn projected_points_lie_on_the_plane(cloud in cloud(300, 1e4), coefficients in plane_coefficients(1e4)) {
        let plane = Plane::from_coefficients(coefficients).unwrap();
        let projected = cloud.project_onto_plane(&plane, None).unwrap();
        let reference = reference_plane(coefficients);
        prop_assert_eq!(projected.len(), cloud.len());
        for p in projected.positions() {
            let distance = reference_distance(&reference, p).abs();
            prop_assert!(distance <= rounding_slack(p) * 2.0, "{p:?} is {distance} off the plane");
        }
        prop_assert_eq!(projected.colors(), cloud.colors());
        if let Some(normals) = projected.normals() {
            let n = plane.normal().cast::<f32>();
            prop_assert!(normals.iter().all(|m| *m == n));
        }
    }

    #[test]
    fn each_point_matches_the_rounded_f64_projection(cloud in cloud(200, 1e5), coefficients in plane_coefficients(1e5)) {
        let projected = project_point_cloud_to_plane(&cloud, coefficients, false, 0.0).unwrap();
        let ([a, b, c], d) = reference_plane(coefficients);
        for (input, output) in cloud.positions().iter().zip(projected.positions()) {
            let p = input.cast::<f64>();
            let t = a * p.x + b * p.y + c * p.z + d;
            let expected = [p.x - a * t, p.y - b * t, p.z - c * t];
            for axis in 0..3 {
                let tolerance = f64::from(f32::EPSILON) * expected[axis].abs().max(t.abs() * 1e-7) + 1e-30;
                prop_assert!((f64::from(output[axis]) - expected[axis]).abs() <= tolerance,
                    "axis {axis}: {} vs {}", output[axis], expected[axis]);
            }
        }
    }

    #[test]
    fn vectorised_kernels_give_the_scalar_formulas_bits(cloud in cloud(300, 1e5), coefficients in plane_coefficients(1e5)) {
        let plane = Plane::from_coefficients(coefficients).unwrap();
        let (n, d) = (plane.normal(), plane.coefficients()[3]);
        let expected: Vec<Point3<f32>> = cloud
            .positions()
            .iter()
            .map(|p| {
                let p = p.cast::<f64>();
                let t = n.x * p.x + n.y * p.y + n.z * p.z + d;
                Point3::new((p.x - n.x * t) as f32, (p.y - n.y * t) as f32, (p.z - n.z * t) as f32)
            })
            .collect();
        let fresh = cloud.project_onto_plane(&plane, None).unwrap();
        let in_place = cloud.clone().into_projected_onto_plane(&plane, None).unwrap();
        prop_assert_eq!(fresh.positions(), &expected[..]);
        prop_assert_eq!(in_place.positions(), &expected[..]);
    }

    #[test]
    fn projecting_twice_changes_nothing_beyond_rounding(cloud in cloud(200, 1e4), coefficients in plane_coefficients(1e4)) {
        let plane = Plane::from_coefficients(coefficients).unwrap();
        let once = cloud.project_onto_plane(&plane, None).unwrap();
        let twice = once.project_onto_plane(&plane, None).unwrap();
        for (a, b) in once.positions().iter().zip(twice.positions()) {
            prop_assert!(((a - b).norm() as f64) <= 4.0 * rounding_slack(a), "{a:?} moved to {b:?}");
        }
    }

    #[test]
    fn scaled_coefficients_give_the_same_projection(
        cloud in cloud(200, 1e3), coefficients in plane_coefficients(1e3), k in prop_oneof![1e-3f64..1e3, -1e3f64..-1e-3]
    ) {
        let plain = project_point_cloud_to_plane(&cloud, coefficients, false, 0.0).unwrap();
        let scaled = project_point_cloud_to_plane(&cloud, coefficients.map(|v| v * k), false, 0.0).unwrap();
        for (a, b) in plain.positions().iter().zip(scaled.positions()) {
            prop_assert!(((a - b).norm() as f64) <= 4.0 * rounding_slack(a));
        }
    }

    #[test]
    fn output_is_identical_for_one_and_two_threads(seed in any::<u64>(), coefficients in plane_coefficients(10.0)) {
        let cloud = vitreous::synthetic::engine_parts(40_000, seed);
        let plane = Plane::from_coefficients(coefficients).unwrap();
        let noise = Some(WhiteNoise::new(0.5, seed));
        let one = with_threads(1, || cloud.project_onto_plane(&plane, noise).unwrap());
        let two = with_threads(2, || cloud.project_onto_plane(&plane, noise).unwrap());
        prop_assert_eq!(cloud_bytes(&one), cloud_bytes(&two));
    }
}

#[test]
fn seeded_noise_is_reproducible_and_gaussian() {
    let n = 200_000;
    let cloud = PointCloud::new(vec![Point3::new(0.0, 0.0, 0.0); n]);
    let plane = Plane::from_coefficients([0.0, 0.0, 1.0, 0.0]).unwrap();
    let sigma = 0.25;
    let noise = Some(WhiteNoise::new(sigma, 99));
    let a = cloud.project_onto_plane(&plane, noise).unwrap();
    let b = cloud.project_onto_plane(&plane, noise).unwrap();
    assert_eq!(a, b);
    let other = cloud
        .project_onto_plane(&plane, Some(WhiteNoise::new(sigma, 100)))
        .unwrap();
    assert_ne!(a, other);
    let samples: Vec<f64> = a
        .positions()
        .iter()
        .flat_map(|p| p.iter().map(|v| f64::from(*v)))
        .collect();
    let count = samples.len() as f64;
    let mean = samples.iter().sum::<f64>() / count;
    let std = (samples.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (count - 1.0)).sqrt();
    // Five standard errors: the mean's is sigma / sqrt(n), the std's sigma / sqrt(2n).
    assert!(mean.abs() < 5.0 * sigma / count.sqrt(), "mean {mean}");
    assert!(
        (std - sigma).abs() < 5.0 * sigma / (2.0 * count).sqrt(),
        "std {std}"
    );
    let within_one = samples.iter().filter(|v| v.abs() <= sigma).count() as f64 / count;
    assert!(
        (within_one - 0.6827).abs() < 0.005,
        "fraction within one sigma {within_one}"
    );
}

#[test]
fn noise_stream_is_pinned() {
    let cloud = PointCloud::new(vec![Point3::new(0.0, 0.0, 0.0); 2]);
    let plane = Plane::from_coefficients([0.0, 0.0, 1.0, 0.0]).unwrap();
    let noisy = cloud
        .project_onto_plane(&plane, Some(WhiteNoise::new(1.0, 42)))
        .unwrap();
    let bits: Vec<u32> = noisy
        .positions()
        .iter()
        .flat_map(|p| p.iter().map(|v| v.to_bits()))
        .collect();
    assert_eq!(bits, GOLDEN_NOISE_BITS, "values {:?}", noisy.positions());
}

/// The first six N(0, 1) draws of seed 42, as f32 bits. A change here means
/// every seeded result users stored has changed: do not update lightly.
const GOLDEN_NOISE_BITS: [u32; 6] = [
    1056225781, 1068155603, 3193433456, 1056170942, 3204651103, 3211729206,
];

#[test]
fn sdk_noise_draws_a_fresh_seed_each_call() {
    let cloud = PointCloud::new(vec![Point3::new(1.0, 2.0, 3.0); 8]);
    let a =
        project_point_cloud_to_plane_defined_by_point_normal(&cloud, [0.0; 3], [0.0, 0.0, 1.0], true, 0.1)
            .unwrap();
    let b =
        project_point_cloud_to_plane_defined_by_point_normal(&cloud, [0.0; 3], [0.0, 0.0, 1.0], true, 0.1)
            .unwrap();
    assert_ne!(a, b);
}

#[test]
fn sdk_parameters_are_checked_even_without_noise() {
    let cloud = PointCloud::new(vec![Point3::origin()]);
    for sigma in [-1.0, f64::NAN, f64::INFINITY] {
        let error = project_point_cloud_to_plane(&cloud, [0.0, 0.0, 1.0, 0.0], false, sigma).unwrap_err();
        assert!(
            error
                .to_string()
                .starts_with("white_noise_standard_deviation must be finite and >= 0")
        );
    }
    let error = project_point_cloud_to_plane_defined_by_point_normal(&cloud, [0.0; 3], [0.0; 3], false, 0.0)
        .unwrap_err();
    assert!(error.to_string().starts_with("plane_normal"), "{error}");
    let error = project_point_cloud_to_plane(&cloud, [0.0, 0.0, 0.0, 1.0], false, 0.0).unwrap_err();
    assert!(error.to_string().starts_with("plane_coefficients"), "{error}");
}

#[test]
fn non_finite_positions_are_named_by_index() {
    let mut positions = vec![Point3::new(1.0f32, 1.0, 1.0); 40_000];
    positions[20_001].y = f32::INFINITY;
    positions[30_000].x = f32::NAN;
    let cloud = PointCloud::new(positions);
    let plane = Plane::from_coefficients([0.0, 0.0, 1.0, 0.0]).unwrap();
    let error = cloud.project_onto_plane(&plane, None).unwrap_err();
    assert!(
        matches!(error, Error::NonFinitePoint { index: 20_001, .. }),
        "{error}"
    );
    assert!(error.to_string().contains("index 20001"));
}

#[test]
fn empty_cloud_projects_to_empty_cloud() {
    let projected =
        project_point_cloud_to_plane(&PointCloud::default(), [0.0, 0.0, 1.0, 0.0], true, 1.0).unwrap();
    assert!(projected.is_empty());
}

#[test]
fn ten_million_points_far_from_the_origin_match_the_f64_reference() {
    let n = 10_000_000;
    let positions: Vec<Point3<f32>> = (0..n)
        .map(|i| {
            let i = i as f32;
            Point3::new(
                1.0e5 + (i * 0.618).fract() * 500.0,
                -2.0e5 + (i * 0.377).fract() * 500.0,
                3.0e5 + (i * 0.141).fract(),
            )
        })
        .collect();
    let cloud = PointCloud::new(positions);
    let coefficients = [0.3, -0.4, 0.866, -1.2e5];
    let projected = project_point_cloud_to_plane(&cloud, coefficients, false, 0.0).unwrap();
    let reference = reference_plane(coefficients);
    let ([a, b, c], _) = reference;
    let mut worst = 0.0f64;
    for (input, output) in cloud.positions().iter().zip(projected.positions()) {
        let t = reference_distance(&reference, input);
        let expected = [
            f64::from(input.x) - a * t,
            f64::from(input.y) - b * t,
            f64::from(input.z) - c * t,
        ];
        for axis in 0..3 {
            let ulp = f64::from(f32::EPSILON) * expected[axis].abs();
            worst = worst.max((f64::from(output[axis]) - expected[axis]).abs() / ulp);
        }
    }
    assert!(
        worst <= 0.5 + 1e-6,
        "worst error {worst} f32 ulps (want correct rounding)"
    );
}
