//! Voxel downsampling and statistical outlier removal against brute force.

mod common;

use std::collections::BTreeMap;

use common::{cloud, cloud_bytes, with_threads};
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use vitreous::{
    Error, OutlierRemoval, Partition, PointCloud, filter_point_cloud_using_statistical_outlier_removal,
    filter_point_cloud_using_voxel_downsampling,
};

/// One voxel by brute force: its first point, point count and the f64 sums
/// of its positions, normals (if any) and colours (if any).
struct ReferenceVoxel {
    first: usize,
    count: usize,
    position: [f64; 3],
    normal: [f64; 3],
    color: [u64; 3],
}

impl ReferenceVoxel {
    /// The mean of the positions, rounded to f32.
    fn centroid(&self) -> [f32; 3] {
        self.position.map(|sum| (sum / self.count as f64) as f32)
    }

    /// The mean colour, rounded to the nearest integer.
    fn mean_color(&self) -> [u8; 3] {
        let count = self.count as u64;
        self.color.map(|sum| ((sum + count / 2) / count) as u8)
    }
}

/// The voxels by brute force: grid from the minimum corner, groups ordered
/// by their first point.
fn reference_voxels(cloud: &PointCloud, size: f64) -> Vec<ReferenceVoxel> {
    let positions = cloud.positions();
    let origin: [f64; 3] = [0, 1, 2].map(|a| {
        positions
            .iter()
            .map(|p| f64::from(p[a]))
            .fold(f64::INFINITY, f64::min)
    });
    let mut groups: BTreeMap<[i64; 3], ReferenceVoxel> = BTreeMap::new();
    for (i, p) in positions.iter().enumerate() {
        let key = [0, 1, 2].map(|a| ((f64::from(p[a]) - origin[a]) / size).floor() as i64);
        let voxel = groups.entry(key).or_insert(ReferenceVoxel {
            first: i,
            count: 0,
            position: [0.0; 3],
            normal: [0.0; 3],
            color: [0; 3],
        });
        voxel.count += 1;
        for a in 0..3 {
            voxel.position[a] += f64::from(p[a]);
            if let Some(normals) = cloud.normals() {
                voxel.normal[a] += f64::from(normals[i][a]);
            }
            if let Some(colors) = cloud.colors() {
                voxel.color[a] += u64::from(colors[i][a]);
            }
        }
    }
    let mut voxels: Vec<_> = groups.into_values().collect();
    voxels.sort_by_key(|v| v.first);
    voxels
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn voxel_centroids_match_brute_force(cloud in cloud(300, 50.0), size in 0.5f64..20.0) {
        let down = cloud.voxel_downsample(size).unwrap();
        let expected = reference_voxels(&cloud, size);
        prop_assert_eq!(down.len(), expected.len());
        prop_assert_eq!(down.normals().is_some(), cloud.normals().is_some());
        prop_assert_eq!(down.colors().is_some(), cloud.colors().is_some());
        for (i, voxel) in expected.iter().enumerate() {
            prop_assert_eq!(down.positions()[i], Point3::from(voxel.centroid()));
            if let Some(colors) = down.colors() {
                prop_assert_eq!(colors[i], voxel.mean_color());
            }
            if let Some(normals) = down.normals() {
                let sum = Vector3::from(voxel.normal);
                let expected = if sum.norm() > 0.0 {
                    (sum / sum.norm()).cast::<f32>()
                } else {
                    cloud.normals().unwrap()[voxel.first]
                };
                prop_assert!((normals[i] - expected).norm() <= 1e-6, "voxel {}: {} against {}", i, normals[i], expected);
            }
        }
    }

    #[test]
    fn outlier_removal_matches_brute_force_knn(cloud in cloud(150, 30.0), k in 1usize..8, ratio in 0.3f64..3.0) {
        prop_assume!(cloud.len() > k + 1);
        let split = Partition::from_kept(cloud.statistical_inlier_indices(&OutlierRemoval::new(k, ratio)).unwrap(), cloud.len());
        let positions = cloud.positions();
        let means: Vec<f64> = positions
            .iter()
            .map(|p| {
                let mut d: Vec<f64> = positions.iter().map(|q| (p.cast::<f64>() - q.cast::<f64>()).norm()).collect();
                d.sort_by(f64::total_cmp);
                d[1..=k].iter().sum::<f64>() / k as f64
            })
            .collect();
        let n = means.len() as f64;
        let mean = means.iter().sum::<f64>() / n;
        let std = (means.iter().map(|m| (m - mean) * (m - mean)).sum::<f64>() / (n - 1.0)).sqrt();
        let limit = mean + ratio * std;
        for (i, m) in means.iter().enumerate() {
            if (m - limit).abs() > 1e-4 * limit.max(1.0) {
                prop_assert_eq!(split.kept.contains(&i), *m <= limit, "point {} mean {} limit {}", i, m, limit);
            }
        }
        prop_assert_eq!(split.kept.len() + split.removed.len(), cloud.len());
    }
}

/// Voxels against brute force on a cloud of several work units (the output
/// is put together unit by unit), for a dense grid (8 mm: about 300k cells,
/// under 8 a point) and a hashed one (0.7 mm: about 4e8 cells).
#[test]
fn voxels_of_a_large_scene_match_brute_force() {
    let scene = vitreous::synthetic::tabletop_cans(150_000, 9);
    for size in [8.0, 0.7] {
        let down = scene.voxel_downsample(size).unwrap();
        let expected = reference_voxels(&scene, size);
        assert_eq!(down.len(), expected.len(), "voxel {size}");
        for (i, voxel) in expected.iter().enumerate() {
            assert_eq!(
                down.positions()[i],
                Point3::from(voxel.centroid()),
                "voxel {size}, {i}"
            );
            assert_eq!(down.colors().unwrap()[i], voxel.mean_color(), "voxel {size}, {i}");
        }
    }
}

#[test]
fn voxel_attributes_are_averaged() {
    let cloud = PointCloud::from_parts(
        vec![
            Point3::new(0.1, 0.1, 0.1),
            Point3::new(0.2, 0.2, 0.2),
            Point3::new(5.0, 5.0, 5.0),
        ],
        Some(vec![
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(0.0, 0.0, 2.0),
        ]),
        Some(vec![[10, 20, 255], [11, 20, 0], [7, 7, 7]]),
    )
    .unwrap();
    let down = filter_point_cloud_using_voxel_downsampling(&cloud, 1.0).unwrap();
    assert_eq!(down.colors().unwrap(), &[[11, 20, 128], [7, 7, 7]]);
    let s = std::f32::consts::FRAC_1_SQRT_2;
    assert!((down.normals().unwrap()[0] - Vector3::new(s, s, 0.0)).norm() < 1e-6);
    assert!((down.normals().unwrap()[1] - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-6);
}

#[test]
fn voxel_downsampling_is_identical_for_one_and_two_threads() {
    let scene = vitreous::synthetic::engine_parts(300_000, 6);
    // 3 mm: a dense grid of about 7e5 cells; 0.4 mm: a hashed one of 3e8.
    for (size, at_most) in [(3.0, scene.len() / 5), (0.4, scene.len())] {
        let one = with_threads(1, || scene.voxel_downsample(size).unwrap());
        let two = with_threads(2, || scene.voxel_downsample(size).unwrap());
        assert_eq!(cloud_bytes(&one), cloud_bytes(&two), "voxel {size}");
        assert!(one.len() < at_most, "voxel {size}: {} voxels", one.len());
    }
}

#[test]
fn tiny_voxels_on_large_extents_work_or_fail_clearly() {
    let cloud = PointCloud::new(vec![Point3::new(-1.0e6, 0.0, 0.0), Point3::new(1.0e6, 1.0, 1.0)]);
    assert_eq!(
        cloud.voxel_downsample(1e-3).unwrap().len(),
        2,
        "2e9 voxels along x, 1e27 in the grid"
    );
    let error = cloud.voxel_downsample(1e-4).unwrap_err().to_string();
    assert!(
        error.starts_with("voxel_size 0.0001 is too small for the cloud's extent of 2000000 along x"),
        "{error}"
    );
    for bad in [0.0, -1.0, f64::NAN] {
        assert!(
            cloud
                .voxel_downsample(bad)
                .unwrap_err()
                .to_string()
                .starts_with("voxel_size must be finite and > 0")
        );
    }
    assert!(PointCloud::default().voxel_downsample(1.0).unwrap().is_empty());
    let nan = PointCloud::new(vec![Point3::origin(), Point3::new(f32::NAN, 0.0, 0.0)]);
    assert!(matches!(
        nan.voxel_downsample(1.0),
        Err(Error::NonFinitePoint { index: 1, .. })
    ));
}

#[test]
fn outlier_removal_drops_the_outliers_below_the_table() {
    let scene = vitreous::synthetic::tabletop_cans(20_000, 8);
    let table = vitreous::Plane::from_coefficients(vitreous::synthetic::TABLE_PLANE).unwrap();
    let clean = filter_point_cloud_using_statistical_outlier_removal(&scene, 20, 1.0).unwrap();
    let below = |cloud: &PointCloud| {
        cloud
            .positions()
            .iter()
            .filter(|p| table.signed_distance(p.cast::<f64>()) < -50.0)
            .count()
    };
    assert!(
        below(&clean) * 4 < below(&scene),
        "{} of {} outliers left",
        below(&clean),
        below(&scene)
    );
    assert_eq!(clean.colors().unwrap().len(), clean.len());
}

#[test]
fn outlier_removal_is_identical_for_one_and_two_threads() {
    let scene = vitreous::synthetic::tabletop_cans(100_000, 9);
    let params = OutlierRemoval::new(10, 1.5);
    let one = with_threads(1, || scene.statistical_inlier_indices(&params).unwrap());
    let two = with_threads(2, || scene.statistical_inlier_indices(&params).unwrap());
    assert_eq!(one, two);
}

#[test]
fn outlier_parameters_are_checked() {
    let cloud = PointCloud::new(vec![Point3::origin(); 5]);
    let cases = [
        (
            filter_point_cloud_using_statistical_outlier_removal(&cloud, 0, 1.0),
            "num_neighbors must be > 0",
        ),
        (
            filter_point_cloud_using_statistical_outlier_removal(&cloud, 5, 1.0),
            "num_neighbors must be > 0 and below the number of points (5), got 5",
        ),
        (
            filter_point_cloud_using_statistical_outlier_removal(&cloud, 2, 0.0),
            "standard_deviation_ratio must be finite and > 0, got 0",
        ),
    ];
    for (result, message) in cases {
        let error = result.unwrap_err().to_string();
        assert!(error.starts_with(message), "{error}");
    }
}
