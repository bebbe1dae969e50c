//! Transforms, scaling, joining, bounding boxes, box crops and uniform
//! downsampling against f64 brute force, with their errors and thread-count
//! determinism.

mod common;

use common::{cloud, cloud_bytes, with_threads};
use nalgebra::{Matrix3, Matrix4, Point3, Rotation3, Vector3};
use proptest::prelude::*;
use vitreous::{
    Aabb, AffineTransform, Error, PointCloud, add_point_clouds, apply_transform_to_point_cloud,
    filter_point_cloud_using_pass_through_filter, filter_point_cloud_using_uniform_downsampling,
    scale_point_cloud,
};

fn parameter_name(error: Error) -> &'static str {
    match error {
        Error::InvalidParameter { name, .. } => name,
        other => panic!("expected a parameter error, got {other:?}"),
    }
}

/// Affine transforms of every kind: a rotation, then a scale per axis and a
/// shear, then a translation.
fn affine() -> impl Strategy<Value = Matrix4<f64>> {
    (
        prop::array::uniform3(-3.2f64..3.2),
        prop::array::uniform3(0.01f64..100.0),
        -2.0f64..2.0,
        prop::array::uniform3(-1e4f64..1e4),
    )
        .prop_map(|(angles, scales, shear, translation)| {
            let rotation = Rotation3::from_euler_angles(angles[0], angles[1], angles[2]);
            let mut linear = Matrix3::from_diagonal(&Vector3::from(scales)) * rotation.matrix();
            linear[(0, 1)] += shear;
            let mut matrix = Matrix4::identity();
            matrix.fixed_view_mut::<3, 3>(0, 0).copy_from(&linear);
            matrix
                .fixed_view_mut::<3, 1>(0, 3)
                .copy_from(&Vector3::from(translation));
            matrix
        })
}

/// The transform's formula in f64, rounded once.
fn reference_transform(matrix: &Matrix4<f64>, p: &Point3<f32>) -> Point3<f32> {
    let [x, y, z] = [p.x, p.y, p.z].map(f64::from);
    let row =
        |r: usize| (((matrix[(r, 0)] * x + matrix[(r, 1)] * y) + matrix[(r, 2)] * z) + matrix[(r, 3)]) as f32;
    Point3::new(row(0), row(1), row(2))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn transformed_positions_are_the_f64_formula_rounded_once(cloud in cloud(300, 1e3), matrix in affine()) {
        let transform = AffineTransform::from_matrix(matrix).unwrap();
        let moved = cloud.transformed(&transform).unwrap();
        for (p, q) in cloud.positions().iter().zip(moved.positions()) {
            prop_assert_eq!(*q, reference_transform(&matrix, p));
        }
        prop_assert_eq!(moved.colors(), cloud.colors());
        let mut in_place = cloud.clone();
        in_place.transform_in_place(&transform).unwrap();
        prop_assert_eq!(in_place, moved);
    }

    #[test]
    fn a_transform_and_its_inverse_return_the_positions(cloud in cloud(200, 1e3), matrix in affine()) {
        let transform = AffineTransform::from_matrix(matrix).unwrap();
        let back = cloud.transformed(&transform).unwrap().transformed(&transform.inverse()).unwrap();
        // Each trip rounds to f32 once; the linear part's condition number
        // (scales up to 1e4 apart) bounds how far the inverse carries it.
        let condition = {
            let linear: Matrix3<f64> = matrix.fixed_view::<3, 3>(0, 0).into();
            let singular = linear.singular_values();
            singular.max() / singular.min()
        };
        for (p, q) in cloud.positions().iter().zip(back.positions()) {
            let magnitude = (p.coords.amax() as f64).max(matrix.fixed_view::<3, 1>(0, 3).amax());
            let tolerance = 4.0 * f64::from(f32::EPSILON) * magnitude * condition;
            prop_assert!((p.cast::<f64>() - q.cast::<f64>()).amax() <= tolerance, "{:?} -> {:?}", p, q);
        }
    }

    #[test]
    fn normals_stay_unit_and_perpendicular_to_the_moved_surface(matrix in affine(), u in -5.0f64..5.0, v in -5.0f64..5.0) {
        // The plane z = 0 with its normal; any two of its directions move to
        // directions of the moved plane, which the moved normal is square to.
        let cloud = PointCloud::new(vec![Point3::new(u as f32, v as f32, 0.0)])
            .with_normals(vec![Vector3::z()])
            .unwrap();
        let transform = AffineTransform::from_matrix(matrix).unwrap();
        let normal = cloud.transformed(&transform).unwrap().normals().unwrap()[0].cast::<f64>();
        prop_assert!((normal.norm() - 1.0).abs() < 1e-6);
        let linear: Matrix3<f64> = matrix.fixed_view::<3, 3>(0, 0).into();
        for direction in [Vector3::x(), Vector3::y()] {
            let moved = (linear * direction).normalize();
            prop_assert!(normal.dot(&moved).abs() < 1e-5, "{:?} . {:?}", normal, moved);
        }
    }

    #[test]
    fn scaling_is_the_f64_formula_rounded_once(cloud in cloud(300, 1e3), factor in 0.001f64..1000.0, center in prop::array::uniform3(-1e3f64..1e3)) {
        let scaled = cloud.scaled(factor, center).unwrap();
        for (p, q) in cloud.positions().iter().zip(scaled.positions()) {
            let expected = [0, 1, 2].map(|axis| (center[axis] + factor * (f64::from(p[axis]) - center[axis])) as f32);
            prop_assert_eq!(*q, Point3::from(expected));
        }
        prop_assert_eq!(scaled.normals(), cloud.normals());
        prop_assert_eq!(scaled.colors(), cloud.colors());
    }

    #[test]
    fn the_bounding_box_is_exact_and_the_box_filter_is_the_brute_force(
        cloud in cloud(300, 1e3),
        corners in (prop::array::uniform3(-1e3f64..1e3), prop::array::uniform3(0.0f64..1e3)),
    ) {
        prop_assume!(!cloud.is_empty());
        let aabb = cloud.axis_aligned_bounding_box().unwrap();
        for axis in 0..3 {
            let values = cloud.positions().iter().map(|p| f64::from(p[axis]));
            prop_assert_eq!(aabb.min()[axis], values.clone().fold(f64::INFINITY, f64::min));
            prop_assert_eq!(aabb.max()[axis], values.fold(f64::NEG_INFINITY, f64::max));
        }
        prop_assert!(cloud.positions().iter().all(|p| aabb.contains(p.cast::<f64>())));
        let (low, size) = corners;
        let high = [0, 1, 2].map(|axis| low[axis] + size[axis]);
        let crop = Aabb::new(low, high).unwrap();
        let expected: Vec<usize> = (0..cloud.len()).filter(|&i| crop.contains(cloud.positions()[i].cast::<f64>())).collect();
        prop_assert_eq!(cloud.box_indices(&crop).unwrap(), expected.clone());
        prop_assert_eq!(cloud.filter_by_box(&crop).unwrap(), cloud.select(&expected).unwrap());
    }

    #[test]
    fn uniform_downsampling_keeps_every_step_th_point(cloud in cloud(300, 10.0), step in 1usize..20) {
        let expected: Vec<usize> = (0..cloud.len()).step_by(step).collect();
        prop_assert_eq!(filter_point_cloud_using_uniform_downsampling(&cloud, step).unwrap(), cloud.select(&expected).unwrap());
    }
}

#[test]
fn matrices_are_checked_relative_to_their_scale() {
    let scaled = |s: f64| Matrix4::new_nonuniform_scaling(&Vector3::new(s, s, s));
    // Millimetres to kilometres: det 1e-18, an absolute test's failure.
    assert!(AffineTransform::from_matrix(scaled(1e-6)).is_ok());
    assert!(AffineTransform::from_matrix(scaled(1e6)).is_ok());
    let flat = Matrix4::new_nonuniform_scaling(&Vector3::new(1.0, 1.0, 1e-14));
    assert_eq!(
        parameter_name(AffineTransform::from_matrix(flat).unwrap_err()),
        "transformation_matrix"
    );
    let mut projective = Matrix4::identity();
    projective[(3, 2)] = 0.1;
    assert_eq!(
        parameter_name(AffineTransform::from_matrix(projective).unwrap_err()),
        "transformation_matrix"
    );
    let mut not_finite = Matrix4::identity();
    not_finite[(0, 3)] = f64::NAN;
    assert_eq!(
        parameter_name(AffineTransform::from_matrix(not_finite).unwrap_err()),
        "transformation_matrix"
    );
    let cloud = PointCloud::new(vec![Point3::origin()]);
    assert!(apply_transform_to_point_cloud(&cloud, [[0.0; 4]; 4]).is_err());
}

#[test]
fn a_failed_transform_in_place_leaves_the_cloud_unchanged() {
    let mut cloud = PointCloud::new(vec![Point3::new(1.0, 2.0, 3.0), Point3::new(f32::NAN, 0.0, 0.0)]);
    let before = cloud.clone();
    let shift = AffineTransform::from_matrix(Matrix4::new_translation(&Vector3::new(1.0, 0.0, 0.0))).unwrap();
    assert!(matches!(
        cloud.transform_in_place(&shift),
        Err(Error::NonFinitePoint { index: 1, .. })
    ));
    assert_eq!(cloud.positions()[0], before.positions()[0]);
    assert!(cloud.positions()[1].x.is_nan());
}

#[test]
fn joining_keeps_order_and_the_attributes_both_have() {
    let a = vitreous::synthetic::engine_parts(1_000, 1);
    let b = vitreous::synthetic::tabletop_cans(2_000, 2);
    let (joined, dropped) = a.concatenated(&b);
    assert_eq!(&joined.positions()[..1_000], a.positions());
    assert_eq!(&joined.positions()[1_000..], b.positions());
    assert_eq!(joined.colors().map(<[_]>::len), Some(3_000));
    assert_eq!(joined.normals().is_some(), b.normals().is_some());
    assert_eq!(dropped.normals, b.normals().is_none());
    let bad = PointCloud::new(vec![Point3::origin(), Point3::new(0.0, f32::INFINITY, 0.0)]);
    assert!(matches!(
        add_point_clouds(&a, &bad),
        Err(Error::NonFinitePoint { index: 1_001, .. })
    ));
}

#[test]
fn parameters_are_checked_and_named() {
    let cloud = vitreous::synthetic::engine_parts(100, 1);
    assert_eq!(
        parameter_name(scale_point_cloud(&cloud, 0.0, [0.0; 3]).unwrap_err()),
        "scale_factor"
    );
    assert_eq!(
        parameter_name(scale_point_cloud(&cloud, f64::NAN, [0.0; 3]).unwrap_err()),
        "scale_factor"
    );
    assert_eq!(
        parameter_name(scale_point_cloud(&cloud, 1.0, [f64::INFINITY, 0.0, 0.0]).unwrap_err()),
        "center_point"
    );
    let pass = |bounds: [f64; 6]| {
        filter_point_cloud_using_pass_through_filter(
            &cloud, bounds[0], bounds[1], bounds[2], bounds[3], bounds[4], bounds[5],
        )
    };
    assert_eq!(
        parameter_name(pass([1.0, 1.0, 0.0, 1.0, 0.0, 1.0]).unwrap_err()),
        "x_min"
    );
    assert_eq!(
        parameter_name(pass([0.0, 1.0, 2.0, 1.0, 0.0, 1.0]).unwrap_err()),
        "y_min"
    );
    assert_eq!(
        parameter_name(pass([0.0, 1.0, 0.0, 1.0, f64::NAN, 1.0]).unwrap_err()),
        "z_min"
    );
    assert_eq!(
        parameter_name(Aabb::new([0.0, 2.0, 0.0], [1.0, 1.0, 1.0]).unwrap_err()),
        "bbox"
    );
    assert_eq!(
        parameter_name(filter_point_cloud_using_uniform_downsampling(&cloud, 0).unwrap_err()),
        "step_size"
    );
    assert!(matches!(
        PointCloud::default().axis_aligned_bounding_box(),
        Err(Error::EmptyCloud { .. })
    ));
}

#[test]
fn results_are_the_same_bytes_for_any_thread_count() {
    let scene = vitreous::synthetic::tabletop_cans(300_000, 3);
    let transform = AffineTransform::from_rows([
        [0.0, -1.0, 0.0, 5.0],
        [1.0, 0.0, 0.2, -3.0],
        [0.0, 0.0, 2.0, 1.0],
        [0.0, 0.0, 0.0, 1.0],
    ])
    .unwrap();
    let crop = Aabb::new([-100.0, -100.0, 400.0], [100.0, 100.0, 600.0]).unwrap();
    let run = || {
        [
            cloud_bytes(&scene.transformed(&transform).unwrap()),
            cloud_bytes(&scene.scaled(1.7, [1.0, 2.0, 3.0]).unwrap()),
            cloud_bytes(&scene.filter_by_box(&crop).unwrap()),
        ]
    };
    assert_eq!(with_threads(1, run), with_threads(2, run));
}
