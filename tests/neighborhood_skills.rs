//! Radius outlier removal (both self-counting conventions), cloud
//! subtraction and the principal axis within a radius, against f64 brute
//! force; their errors and thread-count determinism.

mod common;

use common::{cloud, with_threads};
use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};
use proptest::prelude::*;
use vitreous::{
    Error, PointCloud, QuerySelf, RadiusOutlierRemoval, estimate_principal_axis_within_radius,
    filter_point_cloud_using_radius_outlier_removal, subtract_point_clouds,
};

fn distance_squared(a: &Point3<f32>, b: &Point3<f32>) -> f64 {
    (a.cast::<f64>() - b.cast::<f64>()).norm_squared()
}

/// Whether some pair of points is so near the radius that f32 and f64
/// distances may disagree about it.
fn near_the_radius(cloud: &PointCloud, radius: f64) -> bool {
    let points = cloud.positions();
    points.iter().any(|a| {
        points
            .iter()
            .any(|b| (distance_squared(a, b).sqrt() - radius).abs() <= 1e-4 * radius.max(1.0))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn radius_outliers_are_the_brute_force(
        cloud in cloud(200, 10.0),
        num_points in 1usize..6,
        radius in 0.2f64..6.0,
        included in any::<bool>(),
    ) {
        prop_assume!(!near_the_radius(&cloud, radius));
        let query_self = if included { QuerySelf::Included } else { QuerySelf::Excluded };
        let points = cloud.positions();
        let expected: Vec<usize> = (0..points.len())
            .filter(|&i| {
                let within = (0..points.len())
                    .filter(|&j| (included || j != i) && distance_squared(&points[i], &points[j]) <= radius * radius)
                    .count();
                within >= num_points
            })
            .collect();
        let params = RadiusOutlierRemoval::new(num_points, radius).query_self(query_self);
        prop_assert_eq!(cloud.radius_inlier_indices(&params).unwrap(), expected.clone());
        if !included {
            let kept = filter_point_cloud_using_radius_outlier_removal(&cloud, num_points, radius).unwrap();
            prop_assert_eq!(kept, cloud.select(&expected).unwrap());
        }
    }

    #[test]
    fn subtraction_is_the_brute_force(
        first in cloud(200, 10.0),
        second in cloud(100, 10.0),
        threshold in 0.01f64..4.0,
    ) {
        let expected: Vec<usize> = (0..first.len())
            .filter(|&i| second.positions().iter().all(|q| distance_squared(&first.positions()[i], q) > threshold * threshold))
            .collect();
        prop_assert_eq!(first.indices_away_from(&second, threshold).unwrap(), expected.clone());
        prop_assert_eq!(subtract_point_clouds(&first, &second, threshold).unwrap(), first.select(&expected).unwrap());
    }

    #[test]
    fn the_principal_axis_within_a_radius_is_the_f64_eigenvector(
        cloud in cloud(300, 10.0),
        reference in prop::array::uniform3(-5.0f64..5.0),
        radius in 1.0f64..15.0,
    ) {
        let reference = Point3::from(reference);
        let near: Vec<Vector3<f64>> = cloud
            .positions()
            .iter()
            .map(|p| p.cast::<f64>())
            .filter(|p| (p - reference).norm_squared() <= radius * radius)
            .map(|p| p.coords)
            .collect();
        let result = estimate_principal_axis_within_radius(&cloud, radius, reference.into());
        if near.len() < 3 {
            let named = matches!(result, Err(Error::InvalidParameter { name: "neighborhood_radius", .. }));
            prop_assert!(named, "{:?}", result);
            return Ok(());
        }
        let mean = near.iter().sum::<Vector3<f64>>() / near.len() as f64;
        let covariance = near.iter().map(|p| (p - mean) * (p - mean).transpose()).sum::<Matrix3<f64>>() / near.len() as f64;
        let eigen = SymmetricEigen::new(covariance);
        let mut values: Vec<f64> = eigen.eigenvalues.iter().copied().collect();
        values.sort_by(|a, b| b.total_cmp(a));
        prop_assume!(values[0] - values[1] > 1e-6 * values[0]);
        let axis = result.unwrap();
        prop_assert!((axis.norm() - 1.0).abs() < 1e-12);
        prop_assert!((covariance * axis - axis * values[0]).norm() < 1e-6 * values[0]);
        let largest = (0..3).max_by(|&a, &b| axis[a].abs().total_cmp(&axis[b].abs())).unwrap();
        prop_assert!(axis[largest] > 0.0);
    }
}

#[test]
fn the_threshold_and_radius_are_inclusive() {
    let pair = PointCloud::from(vec![[0.0f32; 3], [0.5, 0.0, 0.0]]);
    assert_eq!(
        pair.radius_inlier_indices(&RadiusOutlierRemoval::new(1, 0.5))
            .unwrap(),
        vec![0, 1]
    );
    assert!(
        pair.radius_inlier_indices(&RadiusOutlierRemoval::new(2, 0.5))
            .unwrap()
            .is_empty()
    );
    assert_eq!(
        pair.radius_inlier_indices(&RadiusOutlierRemoval::new(2, 0.5).query_self(QuerySelf::Included))
            .unwrap(),
        vec![0, 1]
    );
    let other = PointCloud::from(vec![[0.5f32, 0.0, 0.0]]);
    assert_eq!(pair.indices_away_from(&other, 0.5).unwrap(), Vec::<usize>::new());
    assert_eq!(pair.indices_away_from(&other, 0.4999).unwrap(), vec![0]);
    assert_eq!(
        pair.indices_away_from(&PointCloud::default(), 1.0).unwrap(),
        vec![0, 1]
    );
}

#[test]
fn bad_parameters_are_named() {
    let scene = vitreous::synthetic::tabletop_cans(500, 2);
    let name = |error: Error| match error {
        Error::InvalidParameter { name, .. } => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        name(filter_point_cloud_using_radius_outlier_removal(&scene, 0, 1.0).unwrap_err()),
        "num_points"
    );
    assert_eq!(
        name(filter_point_cloud_using_radius_outlier_removal(&scene, 3, f64::NAN).unwrap_err()),
        "neighborhood_radius"
    );
    assert_eq!(
        name(subtract_point_clouds(&scene, &scene, 0.0).unwrap_err()),
        "distance_threshold"
    );
    assert_eq!(
        name(estimate_principal_axis_within_radius(&scene, -1.0, [0.0; 3]).unwrap_err()),
        "neighborhood_radius"
    );
    assert_eq!(
        name(estimate_principal_axis_within_radius(&scene, 1.0, [f64::INFINITY, 0.0, 0.0]).unwrap_err()),
        "reference_point"
    );
    let err = estimate_principal_axis_within_radius(&scene, 1e-6, [1e6, 0.0, 0.0]).unwrap_err();
    assert!(err.to_string().contains("0 found"), "{err}");
    let nan = PointCloud::from(vec![[0.0f32, f32::NAN, 0.0], [1.0, 1.0, 1.0]]);
    assert!(matches!(
        subtract_point_clouds(&nan, &scene, 1.0),
        Err(Error::NonFinitePoint { index: 0, .. })
    ));
    assert!(matches!(
        subtract_point_clouds(&scene, &nan, 1.0),
        Err(Error::NonFinitePoint { .. })
    ));
}

#[test]
fn the_skills_are_the_same_for_any_thread_count() {
    let scene = vitreous::synthetic::tabletop_cans(150_000, 4);
    let other = vitreous::synthetic::tabletop_cans(50_000, 5);
    let run = || {
        (
            scene
                .radius_inlier_indices(&RadiusOutlierRemoval::new(6, 6.0))
                .unwrap(),
            scene.indices_away_from(&other, 3.0).unwrap(),
            scene
                .principal_axis_within_radius([0.0, 300.0, 550.0], 150.0)
                .unwrap(),
        )
    };
    assert_eq!(with_threads(1, run), with_threads(2, run));
}
