//! Oriented boxes and principal axes: containment, the true volume of
//! rotated cuboids, the minimal box never larger than the default, flat
//! clouds, the SDK layout and its Euler convention, the oriented-box filter
//! against an f64 brute force, the axes against an f64 eigen-decomposition,
//! errors and thread-count determinism.

mod common;

use common::{cloud, shared_data, with_threads};
use nalgebra::{Matrix3, Point3, Rotation3, SymmetricEigen, Vector3};
use proptest::prelude::*;
use vitreous::{
    Error, Obb, OrientedBoxFit, PointCloud, PrincipalAxesMethod, calculate_oriented_bounding_box,
    estimate_principal_axes, filter_point_cloud_using_oriented_bounding_box,
};

const MINIMAL: OrientedBoxFit = OrientedBoxFit::new().minimize_bbox_volume(true);

/// Points filling a `size` cuboid (surface and inside), rotated by `angles`
/// and moved to `offset`, from a seeded sequence.
fn cuboid(size: [f64; 3], angles: [f64; 3], offset: [f64; 3], count: usize) -> PointCloud {
    let rotation = Rotation3::from_euler_angles(angles[0], angles[1], angles[2]);
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut unit = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let positions = (0..count)
        .map(|i| {
            let mut local = Vector3::new(unit() - 0.5, unit() - 0.5, unit() - 0.5);
            if i < 8 {
                local = Vector3::new(
                    (i & 1) as f64 - 0.5,
                    ((i >> 1) & 1) as f64 - 0.5,
                    ((i >> 2) & 1) as f64 - 0.5,
                );
            }
            let local = local.component_mul(&Vector3::from(size));
            (Point3::from(offset) + rotation * local).cast::<f32>()
        })
        .collect();
    PointCloud::new(positions)
}

fn assert_contains_all(obb: &Obb, cloud: &PointCloud) {
    assert!(cloud.positions().iter().all(|p| obb.contains(p.cast::<f64>())));
    assert_eq!(cloud.oriented_box_indices(obb).unwrap().len(), cloud.len());
    let rotation = obb.rotation();
    assert!(
        (rotation.transpose() * rotation - Matrix3::identity())
            .abs()
            .max()
            < 1e-12
    );
    assert!((rotation.determinant() - 1.0).abs() < 1e-12);
}

#[test]
fn the_minimal_box_of_a_rotated_cuboid_is_the_cuboid() {
    for (size, angles, offset) in [
        ([4.0, 2.0, 1.0], [0.3, -0.2, 0.9], [0.0, 0.0, 0.0]),
        ([10.0, 9.5, 0.3], [1.2, 0.4, -2.0], [1e4, -2e4, 5e3]),
        ([1.0, 1.0, 1.0], [0.7, 0.7, 0.7], [3.0, 2.0, 1.0]),
    ] {
        let cloud = cuboid(size, angles, offset, 20_000);
        let truth = size.iter().product::<f64>();
        let default = cloud.oriented_bounding_box(&OrientedBoxFit::new()).unwrap();
        let minimal = cloud.oriented_bounding_box(&MINIMAL).unwrap();
        assert_contains_all(&default, &cloud);
        assert_contains_all(&minimal, &cloud);
        assert!(minimal.volume() <= default.volume());
        // The f32 positions are the cuboid's rounded: up to half an ulp of
        // the offset's magnitude out on each face.
        let ulp = f64::from(f32::EPSILON) * offset.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        let rounding = size.iter().map(|side| 2.0 * ulp / side).sum::<f64>();
        let tolerance = (1e-3 + rounding) * truth;
        assert!(
            (minimal.volume() - truth).abs() < tolerance,
            "{} vs {truth}",
            minimal.volume()
        );
        let extents = minimal.half_extents();
        assert!(extents.x >= extents.y && extents.y >= extents.z, "{extents:?}");
    }
}

#[test]
fn the_minimal_box_is_never_larger_on_the_scans() {
    let mut clouds: Vec<(String, PointCloud)> = vitreous::synthetic::sample_scenes()
        .into_iter()
        .map(|(name, cloud)| (name.to_string(), cloud))
        .collect();
    for path in [
        "real/stanford_bunny/bun_zipper_res4.ply",
        "real/pcl_table/table_voxel_down.ply",
    ] {
        if let Some(file) = shared_data(path) {
            clouds.push((path.to_string(), vitreous::io::load_point_cloud(file).unwrap()));
        }
    }
    for (name, cloud) in clouds {
        let default = calculate_oriented_bounding_box(&cloud, false, false).unwrap();
        let minimal = calculate_oriented_bounding_box(&cloud, true, false).unwrap();
        assert_contains_all(&default, &cloud);
        assert_contains_all(&minimal, &cloud);
        assert!(minimal.volume() <= default.volume(), "{name}");
        let aabb = cloud.axis_aligned_bounding_box().unwrap();
        assert!(minimal.volume() <= aabb.volume() * (1.0 + 1e-9), "{name}");
    }
}

#[test]
fn flat_clouds_need_robust_fitting() {
    let plane: Vec<Point3<f32>> = (0..200)
        .map(|i| Point3::new((i % 20) as f32, (i / 20) as f32 * 0.5, 3.0))
        .collect();
    let plane = PointCloud::new(plane);
    let err = plane.oriented_bounding_box(&OrientedBoxFit::new()).unwrap_err();
    assert!(matches!(err, Error::Degenerate { .. }) && err.to_string().contains("use_robust_fitting"));
    for minimize in [false, true] {
        let obb = calculate_oriented_bounding_box(&plane, minimize, true).unwrap();
        assert_contains_all(&obb, &plane);
        assert!(obb.half_extents().z < 1e-6, "{:?}", obb.half_extents());
        assert!((obb.half_extents().x * 2.0 - 19.0).abs() < 1e-5);
    }
    let line = PointCloud::new(
        (0..50)
            .map(|i| Point3::new(i as f32, 2.0 * i as f32, -1.0))
            .collect(),
    );
    let obb = calculate_oriented_bounding_box(&line, false, true).unwrap();
    assert_contains_all(&obb, &line);
    assert!(obb.half_extents().y < 1e-5 && obb.half_extents().z < 1e-5);
    let same = PointCloud::new(vec![Point3::new(1.0, 2.0, 3.0); 7]);
    let obb = calculate_oriented_bounding_box(&same, false, true).unwrap();
    assert_eq!(obb.volume(), 0.0);
    assert_contains_all(&obb, &same);
    let err = calculate_oriented_bounding_box(&same, true, true).unwrap_err();
    assert!(
        matches!(
            err,
            Error::InvalidParameter {
                name: "point_cloud",
                ..
            }
        ),
        "{err}"
    );
    assert!(matches!(
        calculate_oriented_bounding_box(&PointCloud::default(), false, true),
        Err(Error::EmptyCloud { .. })
    ));
}

#[test]
fn the_sdk_layout_is_extrinsic_xyz_in_degrees() {
    let (roll, pitch, yaw) = (20.0f64, -35.0f64, 110.0f64);
    let obb = Obb::from_sdk_box([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, roll, pitch, yaw]).unwrap();
    let about = |axis: Vector3<f64>, degrees: f64| {
        Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), degrees.to_radians())
    };
    let expected = about(Vector3::z(), yaw) * about(Vector3::y(), pitch) * about(Vector3::x(), roll);
    assert!((obb.rotation() - expected.matrix()).norm() < 1e-14);
    let back = obb.to_sdk_box();
    for (a, b) in [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, roll, pitch, yaw].iter().zip(back) {
        assert!((a - b).abs() < 1e-9, "{back:?}");
    }
    let corner = obb.corners()[7];
    assert!((corner - (Point3::new(1.0, 2.0, 3.0) + expected * Vector3::new(2.0, 2.5, 3.0))).norm() < 1e-12);
}

#[test]
fn bad_boxes_name_oriented_bbox() {
    let skewed = Matrix3::new(1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
    for result in [
        Obb::new([0.0; 3], skewed, Vector3::new(1.0, 1.0, 1.0)),
        Obb::new([0.0; 3], Matrix3::identity(), Vector3::new(1.0, -1.0, 1.0)),
        Obb::new(
            [f64::NAN, 0.0, 0.0],
            Matrix3::identity(),
            Vector3::new(1.0, 1.0, 1.0),
        ),
        Obb::from_sdk_box([0.0, 0.0, 0.0, 1.0, 1.0, 1.0, f64::INFINITY, 0.0, 0.0]),
    ] {
        assert!(
            matches!(
                result,
                Err(Error::InvalidParameter {
                    name: "oriented_bbox",
                    ..
                })
            ),
            "{result:?}"
        );
    }
}

#[test]
fn principal_axes_errors_name_their_parameter() {
    let cloud = vitreous::synthetic::tabletop_cans(1_000, 4);
    let err = estimate_principal_axes(&cloud, "PCA").unwrap_err();
    assert!(matches!(err, Error::InvalidParameter { name: "method", .. }));
    assert!(err.to_string().contains("\"obb\"") && err.to_string().contains("\"pca\""));
    let two = PointCloud::new(vec![Point3::origin(), Point3::new(1.0, 0.0, 0.0)]);
    assert!(matches!(
        estimate_principal_axes(&two, "pca"),
        Err(Error::InvalidParameter {
            name: "point_cloud",
            ..
        })
    ));
}

#[test]
fn boxes_and_axes_are_the_same_for_any_thread_count() {
    let cloud = vitreous::synthetic::engine_parts(200_000, 5);
    let run = || {
        (
            cloud.oriented_bounding_box(&OrientedBoxFit::new()).unwrap(),
            cloud.oriented_bounding_box(&MINIMAL).unwrap(),
            cloud.principal_axes(PrincipalAxesMethod::Pca).unwrap(),
            cloud.principal_axes(PrincipalAxesMethod::Obb).unwrap(),
        )
    };
    assert_eq!(with_threads(1, run), with_threads(2, run));
}

/// The covariance of `cloud` in f64, summed in plain order.
fn reference_covariance(cloud: &PointCloud) -> Matrix3<f64> {
    let n = cloud.len() as f64;
    let mean = cloud
        .positions()
        .iter()
        .map(|p| p.coords.cast::<f64>())
        .sum::<Vector3<f64>>()
        / n;
    cloud
        .positions()
        .iter()
        .map(|p| {
            let d = p.coords.cast::<f64>() - mean;
            d * d.transpose()
        })
        .sum::<Matrix3<f64>>()
        / n
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn the_oriented_box_filter_is_the_brute_force(
        cloud in cloud(300, 10.0),
        layout in (prop::array::uniform3(-5.0f64..5.0), prop::array::uniform3(0.0f64..12.0), prop::array::uniform3(-180.0f64..180.0)),
    ) {
        let (center, size, angles) = layout;
        let obb = Obb::from_sdk_box([center[0], center[1], center[2], size[0], size[1], size[2], angles[0], angles[1], angles[2]]).unwrap();
        let inverse = obb.rotation().transpose();
        let mut expected = Vec::new();
        for (i, p) in cloud.positions().iter().enumerate() {
            let local = inverse * (p.cast::<f64>() - obb.center());
            let margin = (0..3).map(|axis| obb.half_extents()[axis] - local[axis].abs()).fold(f64::INFINITY, f64::min);
            prop_assume!(margin.abs() > 1e-9);
            if margin > 0.0 {
                expected.push(i);
            }
        }
        prop_assert_eq!(cloud.oriented_box_indices(&obb).unwrap(), expected.clone());
        let kept = filter_point_cloud_using_oriented_bounding_box(&cloud, &obb).unwrap();
        prop_assert_eq!(kept, cloud.select(&expected).unwrap());
    }

    #[test]
    fn pca_axes_are_the_f64_eigenvectors(cloud in cloud(200, 50.0)) {
        prop_assume!(cloud.len() >= 3);
        let covariance = reference_covariance(&cloud);
        let eigen = SymmetricEigen::new(covariance);
        let mut values: Vec<f64> = eigen.eigenvalues.iter().copied().collect();
        values.sort_by(|a, b| b.total_cmp(a));
        prop_assume!(values[0] - values[1] > 1e-6 * values[0] && values[1] - values[2] > 1e-6 * values[0]);
        let axes = cloud.principal_axes(PrincipalAxesMethod::Pca).unwrap();
        prop_assert!((axes.transpose() * axes - Matrix3::identity()).abs().max() < 1e-12);
        prop_assert!((axes.determinant() - 1.0).abs() < 1e-12);
        for (k, value) in values.iter().enumerate() {
            let column = axes.column(k);
            prop_assert!((covariance * column - column * *value).norm() < 1e-6 * values[0].max(1e-300), "axis {}", k);
        }
        for k in 0..2 {
            let column = axes.column(k);
            let largest = (0..3).max_by(|&a, &b| column[a].abs().total_cmp(&column[b].abs())).unwrap();
            prop_assert!(column[largest] > 0.0);
        }
        let obb_axes = cloud.principal_axes(PrincipalAxesMethod::Obb);
        if let Ok(obb_axes) = obb_axes {
            let variance = |k: usize| obb_axes.column(k).dot(&(covariance * obb_axes.column(k)));
            prop_assert!(variance(0) >= variance(1) && variance(1) >= variance(2));
            prop_assert!((obb_axes.determinant() - 1.0).abs() < 1e-12);
        }
    }
}
