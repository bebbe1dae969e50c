//! DBSCAN against an f64 brute force (core points, noise, clusters and the
//! border rule, label for label), the SDK's all-noise case, errors and
//! thread-count determinism.

mod common;

use common::with_threads;
use nalgebra::Point3;
use proptest::prelude::*;
use vitreous::{Dbscan, Error, PointCloud, cluster_point_cloud_using_dbscan};

/// DBSCAN the slow way: every pair's f64 distance; clusters numbered by
/// their lowest core point, border points to the lowest-numbered cluster
/// they reach.
fn brute_force(points: &[Point3<f32>], radius: f64, min_points: usize) -> Vec<Option<usize>> {
    let near = |a: usize, b: usize| (points[a].cast::<f64>() - points[b].cast::<f64>()).norm() <= radius;
    let n = points.len();
    let core: Vec<bool> = (0..n)
        .map(|i| (0..n).filter(|&j| near(i, j)).count() >= min_points)
        .collect();
    let mut labels = vec![None; n];
    let mut next = 0;
    for start in 0..n {
        if !core[start] || labels[start].is_some() {
            continue;
        }
        labels[start] = Some(next);
        let mut stack = vec![start];
        while let Some(point) = stack.pop() {
            for other in 0..n {
                if core[other] && labels[other].is_none() && near(point, other) {
                    labels[other] = Some(next);
                    stack.push(other);
                }
            }
        }
        next += 1;
    }
    (0..n)
        .map(|i| {
            if core[i] {
                labels[i]
            } else {
                (0..n)
                    .filter(|&j| core[j] && near(i, j))
                    .filter_map(|j| labels[j])
                    .min()
            }
        })
        .collect()
}

/// Whether some pair is so near the radius that f32 and f64 may disagree.
fn near_the_radius(points: &[Point3<f32>], radius: f64) -> bool {
    points.iter().any(|a| {
        points.iter().any(|b| {
            let distance = (a.cast::<f64>() - b.cast::<f64>()).norm();
            (distance - radius).abs() <= 1e-4 * radius
        })
    })
}

/// Blobs of points around a few centres, with some scattered noise.
fn blobs() -> impl Strategy<Value = Vec<Point3<f32>>> {
    (
        prop::collection::vec(prop::array::uniform3(-20.0f32..20.0), 1..5),
        prop::collection::vec((0usize..5, prop::array::uniform3(-2.0f32..2.0)), 5..150),
    )
        .prop_map(|(centres, members)| {
            members
                .into_iter()
                .map(|(which, offset)| {
                    let centre = centres[which % centres.len()];
                    let spread = if which == 4 { 6.0 } else { 1.0 };
                    Point3::new(
                        centre[0] + offset[0] * spread,
                        centre[1] + offset[1] * spread,
                        centre[2] + offset[2] * spread,
                    )
                })
                .collect()
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn labels_are_the_brute_force(points in blobs(), radius in 0.3f64..3.0, min_points in 1usize..8) {
        prop_assume!(!near_the_radius(&points, radius));
        let cloud = PointCloud::new(points.clone());
        let labels = cloud.dbscan_labels(&Dbscan::new(radius, min_points)).unwrap();
        prop_assert_eq!(labels, brute_force(&points, radius, min_points));
    }
}

#[test]
fn clusters_keep_attributes_and_order() {
    let scene = vitreous::synthetic::tabletop_cans(8_000, 3);
    let dbscan = Dbscan::new(12.0, 8);
    let labels = scene.dbscan_labels(&dbscan).unwrap();
    let clusters = scene.dbscan_clusters(&dbscan).unwrap();
    assert!(clusters.len() > 1);
    for (number, cluster) in clusters.iter().enumerate() {
        let members: Vec<usize> = (0..scene.len()).filter(|&i| labels[i] == Some(number)).collect();
        assert_eq!(cluster, &scene.select(&members).unwrap());
    }
}

#[test]
fn all_noise_gives_the_input_under_the_sdk_name_and_nothing_otherwise() {
    let sparse = PointCloud::from(vec![
        [0.0f32; 3],
        [3.0, 0.0, 0.0],
        [6.0, 0.0, 0.0],
        [9.0, 0.0, 0.0],
    ]);
    assert!(sparse.dbscan_clusters(&Dbscan::new(1.0, 2)).unwrap().is_empty());
    let sdk = cluster_point_cloud_using_dbscan(&sparse, 1.0, 2).unwrap();
    assert_eq!(sdk, vec![sparse.clone()]);
    // One point is its own core with min_points 1: every point a cluster.
    assert_eq!(
        cluster_point_cloud_using_dbscan(&sparse, 1.0, 1).unwrap().len(),
        4
    );
}

#[test]
fn a_border_point_between_two_clusters_joins_the_lower_numbered() {
    // Two dense runs with one point between them, within reach of a core
    // point of each but with too few neighbours to be core itself.
    let mut points: Vec<[f32; 3]> = (0..5).map(|i| [i as f32 * 0.1, 0.0, 0.0]).collect();
    points.extend((0..5).map(|i| [1.2 + i as f32 * 0.1, 0.0, 0.0]));
    points.push([0.8, 0.0, 0.0]);
    let cloud = PointCloud::from(points);
    let labels = cloud.dbscan_labels(&Dbscan::new(0.45, 4)).unwrap();
    assert_eq!(labels[10], Some(0));
    assert_eq!(labels[0], Some(0));
    assert_eq!(labels[5], Some(1));
}

#[test]
fn the_same_labels_for_any_thread_count() {
    let scene = vitreous::synthetic::tabletop_cans(60_000, 5);
    let dbscan = Dbscan::new(6.0, 10);
    let one = with_threads(1, || scene.dbscan_labels(&dbscan).unwrap());
    let two = with_threads(2, || scene.dbscan_labels(&dbscan).unwrap());
    assert_eq!(one, two);
}

#[test]
fn bad_parameters_name_themselves() {
    let scene = vitreous::synthetic::tabletop_cans(500, 1);
    let name = |dbscan: Dbscan| match scene.dbscan_labels(&dbscan) {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("expected an error, got {other:?}"),
    };
    assert_eq!(name(Dbscan::new(0.0, 5)), "max_distance");
    assert_eq!(name(Dbscan::new(f64::INFINITY, 5)), "max_distance");
    assert_eq!(name(Dbscan::new(1.0, 0)), "min_points");
    assert!(matches!(
        cluster_point_cloud_using_dbscan(&PointCloud::default(), 1.0, 5),
        Err(Error::EmptyCloud { .. })
    ));
}
