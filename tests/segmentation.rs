//! RANSAC plane segmentation: planted planes, determinism, an exhaustive
//! search for comparison, errors, and the real scans.

mod common;

use common::with_threads;
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vitreous::{Error, Plane, PlaneSegmentation, PointCloud, segment_point_cloud_using_plane};

/// `inliers` points within ±`noise` of the plane `normal · p + offset = 0`
/// over a 100-unit square, then `outliers` uniform points in a 100-unit cube.
fn planted(
    normal: Vector3<f64>,
    offset: f64,
    inliers: usize,
    outliers: usize,
    noise: f64,
    seed: u64,
) -> PointCloud {
    let normal = normal.normalize();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let u = normal.cross(&Vector3::new(0.3, 0.5, 0.7)).normalize();
    let v = normal.cross(&u);
    let origin = -offset * normal;
    let mut positions = Vec::with_capacity(inliers + outliers);
    for _ in 0..inliers {
        let p = origin
            + u * rng.random_range(-50.0..50.0)
            + v * rng.random_range(-50.0..50.0)
            + normal * rng.random_range(-noise..=noise);
        positions.push(Point3::from(p.cast::<f32>()));
    }
    for _ in 0..outliers {
        let p = origin
            + Vector3::new(
                rng.random_range(-50.0..50.0),
                rng.random_range(-50.0..50.0),
                rng.random_range(-50.0..50.0),
            );
        positions.push(Point3::from(p.cast::<f32>()));
    }
    PointCloud::new(positions)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn finds_a_planted_plane_and_faces_the_origin(
        (nx, ny, nz) in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0).prop_filter("non-zero", |(x, y, z)| x * x + y * y + z * z > 0.1),
        offset in -200.0f64..200.0, seed in any::<u64>()
    ) {
        let normal = Vector3::new(nx, ny, nz).normalize();
        let cloud = planted(normal, offset, 3_000, 2_000, 0.05, seed);
        let fit = cloud.segment_plane(&PlaneSegmentation::new(0.2).seed(seed)).unwrap();
        prop_assert!(fit.plane.normal().dot(&normal).abs() > 0.9999, "{:?}", fit.plane);
        prop_assert!(fit.plane.offset() >= 0.0);
        prop_assert!(fit.inliers.len() >= 3_000);
        prop_assert!(fit.inliers.windows(2).all(|w| w[0] < w[1]));
        let plane = fit.plane;
        for &i in &fit.inliers {
            prop_assert!(plane.signed_distance(cloud.positions()[i].cast::<f64>()).abs() <= 0.2 + 1e-9);
        }
    }

    #[test]
    fn same_seed_same_fit_for_one_and_two_threads(seed in any::<u64>(), sample_size in 3usize..7) {
        let cloud = planted(Vector3::new(0.2, -0.4, 0.9), 30.0, 2_000, 3_000, 0.5, seed);
        let params = PlaneSegmentation::new(1.0).seed(seed).sample_size(sample_size).max_iterations(300).confidence(0.99);
        let one = with_threads(1, || cloud.segment_plane(&params).unwrap());
        let two = with_threads(2, || cloud.segment_plane(&params).unwrap());
        prop_assert_eq!(one.inliers, two.inliers);
        prop_assert_eq!(one.plane.coefficients().map(f64::to_bits), two.plane.coefficients().map(f64::to_bits));
        prop_assert_eq!(one.iterations, two.iterations);
    }
}

#[test]
fn matches_an_exhaustive_thousand_hypothesis_search() {
    let cloud = vitreous::synthetic::tabletop_cans(200_000, 12);
    let threshold = 2.0;
    let fit = segment_point_cloud_using_plane(&cloud, threshold, 3, 1000, false).unwrap();
    let positions = cloud.positions();
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let mut best = 0;
    for _ in 0..1000 {
        let [a, b, c] = [0; 3].map(|_| positions[rng.random_range(0..positions.len())].cast::<f64>());
        let Ok(plane) = Plane::from_point_normal(a, (b - a).cross(&(c - a))) else {
            continue;
        };
        let count = positions
            .iter()
            .filter(|p| plane.signed_distance(p.cast::<f64>()).abs() <= threshold)
            .count();
        best = best.max(count);
    }
    let ours = fit.0.len();
    assert!(
        ours as f64 >= 0.999 * best as f64,
        "ours {ours}, exhaustive best {best}"
    );
    let table = Plane::from_coefficients(vitreous::synthetic::TABLE_PLANE).unwrap();
    assert!(
        Plane::from_coefficients(fit.1)
            .unwrap()
            .normal()
            .dot(&table.normal())
            .abs()
            > 0.9999
    );
}

#[test]
fn keep_outliers_returns_the_rest() {
    let cloud = planted(Vector3::z(), -5.0, 1_000, 500, 0.01, 3);
    let (inliers, plane) = segment_point_cloud_using_plane(&cloud, 0.1, 3, 200, false).unwrap();
    let (outliers, same_plane) = segment_point_cloud_using_plane(&cloud, 0.1, 3, 200, true).unwrap();
    assert_eq!(plane, same_plane);
    assert_eq!(inliers.len() + outliers.len(), cloud.len());
    assert!((plane[3] - 5.0).abs() < 0.01 && plane[2] < -0.999, "{plane:?}");
}

#[test]
fn degenerate_clouds_give_no_plane() {
    let line = PointCloud::new(
        (0..100)
            .map(|i| Point3::new(i as f32, 2.0 * i as f32, 3.0))
            .collect(),
    );
    let error = line
        .segment_plane(&PlaneSegmentation::new(1.0).max_iterations(100))
        .unwrap_err();
    assert!(
        matches!(error, Error::NoPlaneFound { iterations: 100 }),
        "{error}"
    );
    let same = PointCloud::new(vec![Point3::new(1.0, 1.0, 1.0); 50]);
    assert!(
        same.segment_plane(&PlaneSegmentation::new(1.0).sample_size(5))
            .is_err()
    );
}

#[test]
fn bad_parameters_name_the_sdk_parameter() {
    let cloud = planted(Vector3::z(), 0.0, 10, 0, 0.0, 1);
    let cases = [
        (
            segment_point_cloud_using_plane(&cloud, 0.0, 3, 10, false),
            "distance_threshold must be finite and > 0, got 0",
        ),
        (
            segment_point_cloud_using_plane(&cloud, 1.0, 2, 10, false),
            "num_initial_points must be >= 3, got 2",
        ),
        (
            segment_point_cloud_using_plane(&cloud, 1.0, 11, 10, false),
            "num_initial_points must be <= the number of points (10), got 11",
        ),
        (
            segment_point_cloud_using_plane(&cloud, 1.0, 3, 0, false),
            "max_iterations must be > 0, got 0",
        ),
    ];
    for (result, message) in cases {
        assert_eq!(result.unwrap_err().to_string(), message);
    }
    let error = cloud
        .segment_plane(&PlaneSegmentation::new(1.0).confidence(1.0))
        .unwrap_err();
    assert!(error.to_string().starts_with("confidence must be in (0, 1)"));
    let nan = PointCloud::new(vec![Point3::new(0.0, 0.0, f32::NAN); 5]);
    assert!(matches!(
        nan.segment_plane(&PlaneSegmentation::new(1.0)),
        Err(Error::NonFinitePoint { index: 0, .. })
    ));
}

/// The reference `table_remove_plane.ply` is the scene less its two
/// dominant planes (the table, then the floor parallel to it, as PCL's
/// cluster-extraction tutorial removes planes): those two planes plus the
/// reference objects account for the scene.
#[test]
fn pcl_table_scene_splits_into_planes_and_objects() {
    let (Some(scene), Some(objects)) = (
        common::shared_data("real/pcl_table/table_voxel_down.ply"),
        common::shared_data("real/pcl_table/table_remove_plane.ply"),
    ) else {
        return;
    };
    let scene = vitreous::io::load_point_cloud(scene).unwrap();
    let objects = vitreous::io::load_point_cloud(objects).unwrap();
    let (table, table_plane) = segment_point_cloud_using_plane(&scene, 0.01, 3, 1000, false).unwrap();
    let (rest, _) = segment_point_cloud_using_plane(&scene, 0.01, 3, 1000, true).unwrap();
    let (floor, floor_plane) = segment_point_cloud_using_plane(&rest, 0.01, 3, 1000, false).unwrap();
    let (remaining, _) = segment_point_cloud_using_plane(&rest, 0.01, 3, 1000, true).unwrap();
    let [table_normal, floor_normal] =
        [table_plane, floor_plane].map(|c| Plane::from_coefficients(c).unwrap().normal());
    assert!(
        table_normal.dot(&floor_normal).abs() > 0.99,
        "the floor is parallel to the table"
    );
    let accounted = (table.len() + floor.len() + objects.len()) as f64 / scene.len() as f64;
    assert!(
        (accounted - 1.0).abs() < TABLE_SCENE_TOLERANCE,
        "table {} + floor {} + objects {} vs scene {}",
        table.len(),
        floor.len(),
        objects.len(),
        scene.len()
    );
    let key = |p: &Point3<f32>| [p.x, p.y, p.z].map(f32::to_bits);
    let object_set: std::collections::HashSet<[u32; 3]> = objects.positions().iter().map(key).collect();
    let shared = remaining
        .positions()
        .iter()
        .filter(|p| object_set.contains(&key(p)))
        .count();
    assert!(
        shared as f64 >= (1.0 - TABLE_SCENE_TOLERANCE) * objects.len() as f64,
        "{shared} of {} object points",
        objects.len()
    );
}

/// Measured here: the two planes plus the objects come to 98.9% of the scene
/// (20312 + 12233 + 8071 of 41049 points); allowed: 2%.
const TABLE_SCENE_TOLERANCE: f64 = 0.02;

#[test]
fn open3d_fragment_is_one_dominant_plane() {
    let Some(path) = common::shared_data("real/open3d/frag_115.ply") else {
        return;
    };
    let cloud = vitreous::io::load_point_cloud(path).unwrap();
    let fit = cloud
        .segment_plane(&PlaneSegmentation::new(0.01).confidence(0.999))
        .unwrap();
    let share = fit.inliers.len() as f64 / cloud.len() as f64;
    assert!(share > 0.97, "{share}");
}

#[test]
fn lidar_ground_is_found() {
    for name in [
        "real/lidar/small_gicp_source.ply",
        "real/lidar/small_gicp_target.ply",
    ] {
        let Some(path) = common::shared_data(name) else {
            return;
        };
        let cloud = vitreous::io::load_point_cloud(path).unwrap();
        // The ground slopes by about 12 degrees and is rough: at 0.2 m a wall
        // (normal ~ -y, 30% of the points) beats it; at 0.5 m the ground
        // holds 38% of the points and wins (measured on both scans).
        let fit = cloud
            .segment_plane(&PlaneSegmentation::new(0.5).confidence(0.999))
            .unwrap();
        let share = fit.inliers.len() as f64 / cloud.len() as f64;
        assert!(fit.plane.normal().z.abs() > 0.95, "{name}: {:?}", fit.plane);
        assert!(share > 0.35, "{name}: {share}");
    }
}
