//! Line-distance and colour segmentation against an f64 brute force, with
//! their errors and thread-count determinism.

mod common;

use common::{cloud, cloud_bytes, with_threads};
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use vitreous::{
    Error, Line, PointCloud, segment_point_cloud_using_color, segment_point_cloud_using_vector_proximity,
};

fn parameter_name(error: Error) -> &'static str {
    match error {
        Error::InvalidParameter { name, .. } => name,
        other => panic!("expected a parameter error, got {other:?}"),
    }
}

/// The squared distance to the line through `a` along `v`, in f64, as the
/// cross product of the offset with the unit direction.
fn reference_squared(a: [f64; 3], v: [f64; 3], p: &Point3<f32>) -> f64 {
    let u = Vector3::from(v).normalize();
    let d = p.cast::<f64>().coords - Vector3::from(a);
    let c = [
        d.y * u.z - d.z * u.y,
        d.z * u.x - d.x * u.z,
        d.x * u.y - d.y * u.x,
    ];
    (c[0] * c[0] + c[1] * c[1]) + c[2] * c[2]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn line_segmentation_is_the_brute_force(
        cloud in cloud(300, 100.0),
        a in prop::array::uniform3(-100.0f64..100.0),
        v in prop::array::uniform3(-1.0f64..1.0),
        threshold in 0.01f64..80.0,
        keep_outliers in any::<bool>(),
    ) {
        prop_assume!(Vector3::from(v).norm() > 1e-3);
        let near: Vec<usize> = (0..cloud.len())
            .filter(|&i| reference_squared(a, v, &cloud.positions()[i]) <= threshold * threshold)
            .collect();
        let line = Line::new(a, v).unwrap();
        prop_assert_eq!(cloud.line_distance_indices(&line, threshold).unwrap(), near.clone());
        let expected: Vec<usize> = if keep_outliers {
            (0..cloud.len()).filter(|i| !near.contains(i)).collect()
        } else {
            near
        };
        let got = segment_point_cloud_using_vector_proximity(&cloud, a, v, threshold, keep_outliers).unwrap();
        prop_assert_eq!(got, cloud.select(&expected).unwrap());
    }

    #[test]
    fn color_segmentation_is_the_brute_force(
        colors in prop::collection::vec(prop::array::uniform3(any::<u8>()), 1..300),
        target in prop::array::uniform3(0.0f64..=255.0),
        threshold in 0.5f64..200.0,
    ) {
        let cloud = PointCloud::new((0..colors.len()).map(|i| Point3::new(i as f32, 0.0, 0.0)).collect())
            .with_colors(colors.clone())
            .unwrap();
        let expected: Vec<usize> = (0..colors.len())
            .filter(|&i| {
                let d: f64 = (0..3).map(|c| (f64::from(colors[i][c]) - target[c]).powi(2)).sum();
                d <= threshold * threshold
            })
            .collect();
        prop_assert_eq!(cloud.color_indices(target, threshold).unwrap(), expected.clone());
        prop_assert_eq!(segment_point_cloud_using_color(&cloud, &target, threshold).unwrap(), cloud.select(&expected).unwrap());
    }
}

#[test]
fn a_point_at_exactly_the_threshold_is_kept() {
    let cloud = PointCloud::new(vec![Point3::new(3.0, 4.0, 7.0), Point3::new(3.0, 4.0001, 0.0)])
        .with_colors(vec![[3, 4, 0], [3, 5, 0]])
        .unwrap();
    let axis = Line::new([0.0; 3], [0.0, 0.0, 1.0]).unwrap();
    assert_eq!(cloud.line_distance_indices(&axis, 5.0).unwrap(), vec![0]);
    assert_eq!(cloud.color_indices([0.0; 3], 5.0).unwrap(), vec![0]);
}

#[test]
fn parameters_are_checked_and_named() {
    let cloud = vitreous::synthetic::tabletop_cans(200, 1);
    assert_eq!(
        parameter_name(Line::new([0.0; 3], [0.0; 3]).unwrap_err()),
        "reference_vector"
    );
    assert_eq!(
        parameter_name(Line::new([f64::NAN, 0.0, 0.0], [1.0, 0.0, 0.0]).unwrap_err()),
        "reference_point"
    );
    assert_eq!(
        parameter_name(
            segment_point_cloud_using_vector_proximity(&cloud, [0.0; 3], [1.0, 0.0, 0.0], 0.0, false)
                .unwrap_err()
        ),
        "distance_threshold"
    );
    let color = |target: &[f64], threshold: f64| {
        segment_point_cloud_using_color(&cloud, target, threshold).unwrap_err()
    };
    assert_eq!(parameter_name(color(&[1.0, 2.0], 10.0)), "target_color");
    assert_eq!(parameter_name(color(&[1.0, 2.0, 300.0], 10.0)), "target_color");
    assert_eq!(
        parameter_name(color(&[1.0, 2.0, 3.0, -1.0], 10.0)),
        "target_color"
    );
    assert_eq!(
        parameter_name(color(&[1.0, 2.0, 3.0], f64::NAN)),
        "color_distance_threshold"
    );
    let plain = PointCloud::new(cloud.positions().to_vec());
    assert_eq!(
        parameter_name(plain.color_indices([0.0; 3], 10.0).unwrap_err()),
        "point_cloud"
    );
    let bad = PointCloud::new(vec![Point3::new(f32::NAN, 0.0, 0.0)])
        .with_colors(vec![[0, 0, 0]])
        .unwrap();
    assert!(matches!(
        bad.color_indices([0.0; 3], 1.0),
        Err(Error::NonFinitePoint { index: 0, .. })
    ));
}

#[test]
fn results_are_the_same_bytes_for_any_thread_count() {
    let scene = vitreous::synthetic::tabletop_cans(300_000, 5);
    let line = Line::new([0.0, 300.0, 500.0], [0.2, 1.0, -0.3]).unwrap();
    let run = || {
        [
            cloud_bytes(&scene.filter_by_line_distance(&line, 60.0).unwrap()),
            cloud_bytes(&scene.filter_by_color([180.0, 60.0, 50.0], 90.0).unwrap()),
        ]
    };
    assert_eq!(with_threads(1, run), with_threads(2, run));
}
