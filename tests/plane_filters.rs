//! Plane proximity and splitting filters against an f64 brute force.

mod common;

use common::{cloud, cloud_bytes, plane_coefficients, reference_distance, reference_plane, with_threads};
use nalgebra::Point3;
use proptest::prelude::*;
use vitreous::{
    Error, Plane, PointCloud, filter_point_cloud_using_plane_defined_by_point_normal_proximity,
    filter_point_cloud_using_plane_proximity, filter_point_cloud_using_plane_splitting,
};

/// Whether `value` is within 1e-6 (relative to the point's magnitude) of `boundary`,
/// where f32 inputs may fairly go either way.
fn near_boundary(value: f64, boundary: f64, p: &Point3<f32>, offset: f64) -> bool {
    let magnitude = p
        .iter()
        .map(|v| f64::from(v.abs()))
        .fold(offset.abs(), f64::max)
        .max(1.0);
    (value - boundary).abs() <= 1e-6 * magnitude
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn proximity_keeps_what_brute_force_keeps(
        cloud in cloud(400, 100.0), coefficients in plane_coefficients(100.0), threshold in 0.001f64..50.0
    ) {
        let kept = cloud.plane_distance_indices(&Plane::from_coefficients(coefficients).unwrap(), threshold).unwrap();
        let reference = reference_plane(coefficients);
        let mut expected = kept.iter().copied().peekable();
        for (index, p) in cloud.positions().iter().enumerate() {
            let distance = reference_distance(&reference, p).abs();
            let ours = expected.peek() == Some(&index);
            if ours {
                expected.next();
            }
            if !near_boundary(distance, threshold, p, reference.1) {
                prop_assert_eq!(ours, distance <= threshold, "point {} at distance {}", index, distance);
            }
        }
        let filtered = filter_point_cloud_using_plane_proximity(&cloud, coefficients, threshold).unwrap();
        prop_assert_eq!(filtered, cloud.select(&kept).unwrap());
    }

    #[test]
    fn splitting_keeps_each_side_exactly_once(cloud in cloud(400, 100.0), coefficients in plane_coefficients(100.0)) {
        let plane = Plane::from_coefficients(coefficients).unwrap();
        let positive = cloud.plane_side_indices(&plane, true).unwrap();
        let negative = cloud.plane_side_indices(&plane, false).unwrap();
        let mut all: Vec<usize> = positive.iter().chain(&negative).copied().collect();
        all.sort_unstable();
        prop_assert_eq!(all, (0..cloud.len()).collect::<Vec<_>>());
        let reference = reference_plane(coefficients);
        for &index in &positive {
            let p = &cloud.positions()[index];
            let value = reference_distance(&reference, p);
            prop_assert!(value >= 0.0 || near_boundary(value, 0.0, p, reference.1));
        }
        let split = filter_point_cloud_using_plane_splitting(&cloud, coefficients, true).unwrap();
        prop_assert_eq!(split, cloud.select(&positive).unwrap());
    }

    #[test]
    fn scaling_coefficients_keeps_the_same_points(
        cloud in cloud(300, 100.0), coefficients in plane_coefficients(100.0), threshold in 0.01f64..20.0,
        k in prop_oneof![1e-3f64..1e3, -1e3f64..-1e-3]
    ) {
        let scaled = coefficients.map(|v| v * k);
        let reference = reference_plane(coefficients);
        let plain = Plane::from_coefficients(coefficients).unwrap();
        let other = Plane::from_coefficients(scaled).unwrap();
        let a = cloud.plane_distance_indices(&plain, threshold).unwrap();
        let b = cloud.plane_distance_indices(&other, threshold).unwrap();
        let clear = |i: &usize| {
            let p = &cloud.positions()[*i];
            !near_boundary(reference_distance(&reference, p).abs(), threshold, p, reference.1)
        };
        prop_assert_eq!(a.iter().filter(|i| clear(i)).collect::<Vec<_>>(), b.iter().filter(|i| clear(i)).collect::<Vec<_>>());
        let side = cloud.plane_side_indices(&other, k > 0.0).unwrap();
        let plain_side = cloud.plane_side_indices(&plain, true).unwrap();
        let off_plane = |i: &usize| {
            let p = &cloud.positions()[*i];
            !near_boundary(reference_distance(&reference, p), 0.0, p, reference.1)
        };
        prop_assert_eq!(
            side.iter().filter(|i| off_plane(i)).collect::<Vec<_>>(),
            plain_side.iter().filter(|i| off_plane(i)).collect::<Vec<_>>()
        );
    }

    #[test]
    fn filters_are_identical_for_one_and_two_threads(seed in any::<u64>(), threshold in 1.0f64..60.0) {
        let cloud = vitreous::synthetic::tabletop_cans(60_000, seed);
        let table = vitreous::synthetic::TABLE_PLANE;
        let one = with_threads(1, || filter_point_cloud_using_plane_proximity(&cloud, table, threshold).unwrap());
        let two = with_threads(2, || filter_point_cloud_using_plane_proximity(&cloud, table, threshold).unwrap());
        prop_assert_eq!(cloud_bytes(&one), cloud_bytes(&two));
    }
}

#[test]
fn threshold_is_inclusive_on_both_sides() {
    let cloud = PointCloud::new(vec![
        Point3::new(0.0, 0.0, 0.25),
        Point3::new(0.0, 0.0, -0.25),
        Point3::new(0.0, 0.0, 0.250_000_03),
    ]);
    let kept = filter_point_cloud_using_plane_proximity(&cloud, [0.0, 0.0, 1.0, 0.0], 0.25).unwrap();
    assert_eq!(kept.len(), 2);
}

#[test]
fn plane_points_go_to_the_positive_side() {
    let cloud = PointCloud::new(vec![Point3::new(1.0, 2.0, 0.0)]);
    assert_eq!(
        filter_point_cloud_using_plane_splitting(&cloud, [0.0, 0.0, 1.0, 0.0], true)
            .unwrap()
            .len(),
        1
    );
    assert_eq!(
        filter_point_cloud_using_plane_splitting(&cloud, [0.0, 0.0, 1.0, 0.0], false)
            .unwrap()
            .len(),
        0
    );
}

#[test]
fn filters_carry_normals_and_colours() {
    let cloud = vitreous::synthetic::engine_parts(5_000, 3);
    let floor = filter_point_cloud_using_plane_defined_by_point_normal_proximity(
        &cloud,
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 10.0],
        2.0,
    )
    .unwrap();
    assert!(floor.len() > 2_000 && floor.len() < cloud.len());
    let plane = Plane::from_point_normal([0.0; 3], [0.0, 0.0, 1.0]).unwrap();
    let kept = cloud.plane_distance_indices(&plane, 2.0).unwrap();
    assert_eq!(
        floor.normals().unwrap(),
        cloud.select(&kept).unwrap().normals().unwrap()
    );
    assert_eq!(
        floor.colors().unwrap(),
        cloud.select(&kept).unwrap().colors().unwrap()
    );
}

#[test]
fn the_docs_thresholds_behave_as_the_docs_say() {
    let scene = vitreous::synthetic::tabletop_cans(50_000, 11);
    let table = Plane::from_coefficients(vitreous::synthetic::TABLE_PLANE).unwrap();
    let tight =
        filter_point_cloud_using_plane_proximity(&scene, vitreous::synthetic::TABLE_PLANE, 4.0).unwrap();
    let loose =
        filter_point_cloud_using_plane_proximity(&scene, vitreous::synthetic::TABLE_PLANE, 50.0).unwrap();
    let height = |p: &Point3<f32>| table.signed_distance(p.cast::<f64>());
    assert!(tight.positions().iter().all(|p| height(p).abs() <= 4.0));
    assert!(
        loose.positions().iter().any(|p| height(p) > 40.0),
        "the cans' lower halves remain"
    );
    assert!(
        loose.positions().iter().all(|p| height(p) > -50.0),
        "the outliers below are gone"
    );
    assert!(scene.positions().iter().any(|p| height(p) < -60.0));
}

#[test]
fn bad_parameters_name_the_sdk_parameter() {
    let cloud = PointCloud::new(vec![Point3::origin()]);
    for threshold in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let error =
            filter_point_cloud_using_plane_proximity(&cloud, [0.0, 0.0, 1.0, 0.0], threshold).unwrap_err();
        assert!(
            error
                .to_string()
                .starts_with("distance_threshold must be finite and > 0, got"),
            "{error}"
        );
    }
    let error = filter_point_cloud_using_plane_proximity(&cloud, [0.0, 0.0, 1.0, 0.0], -1.0).unwrap_err();
    assert_eq!(
        error.to_string(),
        "distance_threshold must be finite and > 0, got -1"
    );
    let error = filter_point_cloud_using_plane_defined_by_point_normal_proximity(
        &cloud,
        [f64::NAN, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        1.0,
    )
    .unwrap_err();
    assert!(
        error.to_string().starts_with("plane_point must be finite"),
        "{error}"
    );
    let error = filter_point_cloud_using_plane_splitting(&cloud, [0.0, 0.0, 0.0, 0.0], true).unwrap_err();
    assert!(matches!(
        error,
        Error::InvalidParameter {
            name: "plane_coefficients",
            ..
        }
    ));
}

#[test]
fn non_finite_positions_are_rejected_by_every_filter() {
    let cloud = PointCloud::new(vec![Point3::origin(), Point3::new(0.0, f32::NAN, 0.0)]);
    let plane = [0.0, 0.0, 1.0, 0.0];
    let errors = [
        filter_point_cloud_using_plane_proximity(&cloud, plane, 1.0).unwrap_err(),
        filter_point_cloud_using_plane_splitting(&cloud, plane, true).unwrap_err(),
        vitreous::calculate_point_cloud_centroid(&cloud).unwrap_err(),
    ];
    for error in errors {
        assert!(matches!(error, Error::NonFinitePoint { index: 1, .. }), "{error}");
    }
}

#[test]
fn empty_cloud_filters_to_empty_cloud() {
    let empty = PointCloud::default();
    assert!(
        filter_point_cloud_using_plane_proximity(&empty, [0.0, 0.0, 1.0, 0.0], 1.0)
            .unwrap()
            .is_empty()
    );
    assert!(
        filter_point_cloud_using_plane_splitting(&empty, [0.0, 0.0, 1.0, 0.0], false)
            .unwrap()
            .is_empty()
    );
}

#[test]
fn ten_million_points_far_from_the_origin_filter_like_brute_force() {
    let n = 10_000_000;
    let positions: Vec<Point3<f32>> = (0..n)
        .map(|i| {
            let i = i as f32;
            Point3::new(
                1.0e5 + (i * 0.618).fract() * 100.0,
                2.0e5 + (i * 0.377).fract() * 100.0,
                1.0e5 + (i * 0.141).fract() * 4.0,
            )
        })
        .collect();
    let cloud = PointCloud::new(positions);
    let coefficients = [0.01, -0.005, 1.0, -100_002.0];
    let kept = cloud
        .plane_distance_indices(&Plane::from_coefficients(coefficients).unwrap(), 1.0)
        .unwrap();
    let reference = reference_plane(coefficients);
    let expected: Vec<usize> = cloud
        .positions()
        .iter()
        .enumerate()
        .filter(|(_, p)| reference_distance(&reference, p).abs() <= 1.0)
        .map(|(i, _)| i)
        .collect();
    assert!(kept.len() > n / 10 && kept.len() < n, "kept {}", kept.len());
    let ours: std::collections::HashSet<usize> = kept.iter().copied().collect();
    let theirs: std::collections::HashSet<usize> = expected.iter().copied().collect();
    for &index in ours.symmetric_difference(&theirs) {
        let p = &cloud.positions()[index];
        let distance = reference_distance(&reference, p).abs();
        assert!(
            near_boundary(distance, 1.0, p, reference.1),
            "point {index} at {distance} differs"
        );
    }
}
