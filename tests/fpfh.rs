//! FPFH descriptors: the definition recomputed in f64 from the index's
//! neighbourhoods (the search itself is checked against brute force in
//! `neighbor_index.rs`), Open3D's values on two real scans (golden files
//! made with `tests/scripts/open3d_fpfh_golden.py`), what does not depend
//! on the frame, the normals reused or estimated, thread counts, errors.

mod common;

use common::with_threads;
use nalgebra::{Point3, Rotation3, Vector3};
use proptest::prelude::*;
use vitreous::io::LoadOptions;
use vitreous::{Error, Fpfh, NeighborIndex, NormalEstimation, PointCloud, QuerySelf};

/// FPFH by its definition in f64, from the index's hybrid neighbourhoods.
fn reference_fpfh(cloud: &PointCloud, radius: f64, max_nn: usize) -> Vec<[f64; 33]> {
    let positions: Vec<Vector3<f64>> = cloud.positions().iter().map(|p| p.coords.cast()).collect();
    let normals: Vec<Vector3<f64>> = cloud.normals().unwrap().iter().map(|n| n.cast()).collect();
    let lists = NeighborIndex::new(cloud)
        .unwrap()
        .within_radius_of_each(radius, Some(max_nn - 1), QuerySelf::Excluded)
        .unwrap();
    let lists: Vec<Vec<usize>> = (0..cloud.len())
        .map(|i| lists.of(i).iter().map(|n| n.index as usize).collect())
        .collect();
    common::fpfh_definition::fpfh_of_lists(&positions, &normals, &lists)
}

/// The largest difference of any bin, relative to the reference's sum.
fn worst_relative(ours: &[f32], reference: &[f64]) -> f64 {
    let sum: f64 = reference.iter().sum::<f64>().max(1.0);
    ours.iter()
        .zip(reference)
        .map(|(&a, &b)| (f64::from(a) - b).abs() / sum)
        .fold(0.0, f64::max)
}

/// Clouds with unit normals: a noisy wavy sheet (most features in few
/// bins), a blob of random directions, and either far from the origin.
fn oriented_cloud() -> impl Strategy<Value = PointCloud> {
    let sheet = prop::collection::vec((0.0f32..1.0, 0.0f32..1.0, -0.01f32..0.01), 20..300)
        .prop_map(|points| {
            points
                .into_iter()
                .map(|(x, y, noise)| {
                    let z = 0.2 * (6.0 * x).sin() * (4.0 * y).cos() + noise;
                    let normal = Vector3::new(
                        -1.2 * (6.0 * x).cos() * (4.0 * y).cos(),
                        0.8 * (6.0 * x).sin() * (4.0 * y).sin(),
                        1.0,
                    );
                    (Point3::new(x, y, z), normal.normalize())
                })
                .collect::<Vec<_>>()
        })
        .boxed();
    let blob = prop::collection::vec(
        (
            prop::array::uniform3(-1.0f32..1.0),
            prop::array::uniform3(-1.0f32..1.0),
        ),
        10..200,
    )
    .prop_filter_map("normals far from zero", |points| {
        points
            .into_iter()
            .map(|(p, n)| {
                let n = Vector3::from(n);
                (n.norm() > 0.1).then(|| (Point3::from(p), n.normalize()))
            })
            .collect::<Option<Vec<_>>>()
    })
    .boxed();
    (prop_oneof![sheet, blob], any::<bool>()).prop_map(|(points, far)| {
        let offset = if far {
            Vector3::new(3e3f32, -2e3, 1e3)
        } else {
            Vector3::zeros()
        };
        let (positions, normals): (Vec<_>, Vec<_>) = points.into_iter().map(|(p, n)| (p + offset, n)).unzip();
        PointCloud::from_parts(positions, Some(normals), None).unwrap()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn descriptors_are_the_definition_in_f64(
        cloud in oriented_cloud(),
        radius in 0.05f64..0.6,
        max_nn in 1usize..40,
    ) {
        let ours = cloud.fpfh_features(&Fpfh::new().feature_radius(radius).feature_max_neighbors(max_nn)).unwrap();
        prop_assert_eq!((ours.len(), ours.dimension()), (cloud.len(), 33));
        if max_nn == 1 {
            prop_assert!(ours.as_slice().iter().all(|&v| v == 0.0));
            return Ok(());
        }
        let reference = reference_fpfh(&cloud, radius, max_nn);
        for (i, expected) in reference.iter().enumerate() {
            let worst = worst_relative(ours.row(i), expected);
            prop_assert!(worst <= 1e-5, "point {}: {:?} against {:?}", i, ours.row(i), expected);
        }
    }

    #[test]
    fn sub_histograms_sum_to_200_or_nothing(cloud in oriented_cloud(), radius in 0.05f64..0.6) {
        let ours = cloud.fpfh_features(&Fpfh::new().feature_radius(radius)).unwrap();
        for row in ours.rows() {
            for part in row.chunks(11) {
                let sum: f32 = part.iter().sum();
                prop_assert!(sum == 0.0 || (sum - 200.0).abs() < 1e-3, "{:?}", row);
            }
        }
    }
}

/// Rows of a golden file: index, doubt, 33 values.
fn golden(name: &str) -> Vec<(usize, bool, Vec<f64>)> {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name);
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|line| !line.starts_with('#'))
        .map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            let values = fields[2..].iter().map(|v| v.parse().unwrap()).collect();
            (fields[0].parse().unwrap(), fields[1] == "1", values)
        })
        .collect()
}

fn assert_as_open3d(scan: &str, golden_file: &str) {
    let Some(path) = common::shared_data(scan) else {
        return;
    };
    let everything = LoadOptions::new().remove_duplicated_points(false);
    let cloud = vitreous::io::load_point_cloud_with_options(path, &everything).unwrap();
    assert!(cloud.normals().is_some(), "{scan} has normals");
    let ours = cloud
        .fpfh_features(&Fpfh::new().feature_radius(0.05).feature_max_neighbors(30))
        .unwrap();
    let rows = golden(golden_file);
    let mut doubtful = 0;
    for (index, doubt, expected) in &rows {
        if *doubt {
            doubtful += 1;
            continue;
        }
        // The golden values carry 2 decimals: 0.005 of rounding on a sum of 600.
        let worst = worst_relative(ours.row(*index), expected);
        assert!(
            worst <= 1e-3,
            "{scan} point {index}: {worst}\n{:?}\n{expected:?}",
            ours.row(*index)
        );
    }
    assert!(rows.len() > 900, "{golden_file}: {} rows", rows.len());
    assert!(
        doubtful * 50 <= rows.len(),
        "{golden_file}: {doubtful} rows in doubt"
    );
}

#[test]
fn the_open3d_fragment_has_open3ds_descriptors() {
    assert_as_open3d("real/open3d/frag_115.ply", "fpfh_frag_115.csv");
}

#[test]
fn the_pond_scan_has_open3ds_descriptors() {
    assert_as_open3d("real/assimp/pond.0.ply", "fpfh_pond.csv");
}

fn wavy_scene(n: usize) -> PointCloud {
    let side = (n as f64).sqrt() as usize;
    let positions = (0..side * side)
        .map(|i| {
            let (x, y) = ((i % side) as f32 / side as f32, (i / side) as f32 / side as f32);
            Point3::new(
                x,
                y,
                0.1 * (5.0 * x).sin() + 0.05 * (7.0 * y).cos() + 1e-3 * ((i * 7919) % 13) as f32,
            )
        })
        .collect();
    PointCloud::new(positions)
}

#[test]
fn a_rigid_motion_leaves_the_descriptors_unchanged() {
    let cloud = wavy_scene(3_000)
        .estimate_normals(&NormalEstimation::new().max_neighbors(20).search_radius(Some(0.1)))
        .unwrap();
    let rotation = Rotation3::from_euler_angles(0.3, -0.7, 1.1);
    let translation = Vector3::new(5.0f32, -3.0, 2.0);
    let moved = PointCloud::from_parts(
        cloud
            .positions()
            .iter()
            .map(|p| rotation * p + translation)
            .collect(),
        Some(cloud.normals().unwrap().iter().map(|n| rotation * n).collect()),
        None,
    )
    .unwrap();
    let fpfh = Fpfh::new().feature_radius(0.08);
    let (before, after) = (
        cloud.fpfh_features(&fpfh).unwrap(),
        moved.fpfh_features(&fpfh).unwrap(),
    );
    let close = before
        .rows()
        .zip(after.rows())
        .filter(|(a, b)| worst_relative(a, &b.iter().map(|&v| f64::from(v)).collect::<Vec<_>>()) <= 1e-3)
        .count();
    // A feature on a bin edge, or a neighbour on the radius, can move with
    // the rounding of the motion; almost none do.
    assert!(close * 1000 >= before.len() * 995, "{close} of {}", before.len());
}

#[test]
fn missing_normals_are_estimated_towards_the_origin() {
    let bare = wavy_scene(2_000);
    let fpfh = Fpfh::new()
        .normal_radius(0.1)
        .normal_max_neighbors(15)
        .feature_radius(0.08);
    let estimated = bare
        .estimate_normals(&NormalEstimation::new().max_neighbors(15).search_radius(Some(0.1)))
        .unwrap();
    assert_eq!(
        bare.fpfh_features(&fpfh).unwrap(),
        estimated.fpfh_features(&fpfh).unwrap()
    );
}

#[test]
fn the_same_bytes_for_any_thread_count() {
    let scene = vitreous::synthetic::tabletop_cans(30_000, 4);
    let fpfh = Fpfh::new().normal_radius(8.0).feature_radius(15.0);
    let one = with_threads(1, || scene.fpfh_features(&fpfh).unwrap());
    let two = with_threads(2, || scene.fpfh_features(&fpfh).unwrap());
    assert_eq!(one, two);
}

#[test]
fn bad_parameters_name_themselves() {
    let scene = vitreous::synthetic::tabletop_cans(500, 1);
    let name = |fpfh: Fpfh| match scene.fpfh_features(&fpfh) {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("expected an error, got {other:?}"),
    };
    assert_eq!(name(Fpfh::new().normal_radius(0.0)), "normal_radius");
    assert_eq!(name(Fpfh::new().feature_radius(f64::NAN)), "feature_radius");
    assert_eq!(name(Fpfh::new().normal_max_neighbors(2)), "normal_max_neighbors");
    assert_eq!(
        name(Fpfh::new().feature_max_neighbors(0)),
        "feature_max_neighbors"
    );
    let bad_normal = scene
        .clone()
        .with_normals(vec![Vector3::new(f32::NAN, 0.0, 1.0); 500])
        .unwrap();
    assert!(matches!(
        bad_normal.fpfh_features(&Fpfh::new()),
        Err(Error::InvalidParameter {
            name: "point_cloud",
            ..
        })
    ));
    assert!(matches!(
        PointCloud::default().fpfh_features(&Fpfh::new()),
        Err(Error::EmptyCloud { .. })
    ));
}
