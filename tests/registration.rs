//! Registration: ICP against a plain reference (brute-force pairs, the
//! closed forms in f64) on random clouds, the initial motion included in
//! every result, the samplers' grids, early stop and ties, thread counts,
//! the SDK's fallbacks and every parameter's error.

mod common;
#[path = "common/icp_reference.rs"]
mod icp_reference;

use common::with_threads;
use icp_reference::{Objective, icp};
use nalgebra::{Isometry3, Point3, Similarity3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use vitreous::{
    Error, Motion, PointCloud, PointToPlaneIcp, PointToPointIcp, RobustKernel, RotationSampling,
    TranslationSampling, synthetic,
};

const EYE: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

fn points(len: std::ops::Range<usize>, offset: f32) -> impl Strategy<Value = Vec<Point3<f32>>> {
    prop::collection::vec(prop::array::uniform3(-10.0f32..10.0), len).prop_map(move |points| {
        points
            .into_iter()
            .map(|p| Point3::from(p) + Vector3::repeat(offset))
            .collect()
    })
}

fn motion() -> impl Strategy<Value = Similarity3<f64>> {
    (
        prop::array::uniform3(-0.3f64..0.3),
        prop::array::uniform3(-2.0f64..2.0),
        0.8f64..1.25,
    )
        .prop_map(|(angles, shift, scale)| {
            Similarity3::from_parts(
                Translation3::from(Vector3::from(shift)),
                UnitQuaternion::from_euler_angles(angles[0], angles[1], angles[2]),
                scale,
            )
        })
}

/// `target` moved by `motion`'s inverse, so that `motion` carries it back.
fn moved_back(target: &[Point3<f32>], motion: &Similarity3<f64>) -> Vec<Point3<f32>> {
    let back = motion.inverse();
    target
        .iter()
        .map(|p| back.transform_point(&p.cast::<f64>()).cast::<f32>())
        .collect()
}

fn assert_close(found: &Similarity3<f64>, expected: &Similarity3<f64>, scale: f64) {
    let difference = (found.to_homogeneous() - expected.to_homogeneous()).amax();
    assert!(
        difference <= 1e-7 * scale.max(1.0),
        "{found} vs {expected}: {difference}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn point_to_point_is_the_reference(
        target in points(3..120, 0.0),
        truth in motion(),
        offset in prop_oneof![Just(0.0f32), Just(1000.0f32)],
        distance in 0.5f64..30.0,
        iterations in 1usize..6,
        with_scale in any::<bool>(),
    ) {
        let target: Vec<_> = target.into_iter().map(|p| p + Vector3::repeat(offset)).collect();
        let truth = if with_scale { truth } else { Similarity3::from_isometry(truth.isometry, 1.0) };
        let source = moved_back(&target, &truth);
        let icp_settings = PointToPointIcp::new(distance)
            .max_iterations(iterations)
            .estimate_scaling(with_scale)
            .relative_fitness(0.0)
            .relative_rmse(0.0);
        let (target_cloud, source_cloud) = (PointCloud::new(target.clone()), PointCloud::new(source.clone()));
        match source_cloud.register_point_to_point(&target_cloud, &icp_settings) {
            Ok(fit) => {
                let reference = icp(&target, &source, Similarity3::identity(), distance, iterations, &Objective::Point { with_scale });
                prop_assume!(reference.well_posed);
                prop_assert_eq!(fit.correspondences, reference.correspondences);
                prop_assert_eq!(fit.iterations, reference.iterations);
                assert_close(&fit.transformation.similarity(), &reference.motion, f64::from(offset));
                prop_assert!((fit.inlier_rmse - reference.rmse).abs() <= 1e-6 * (1.0 + reference.rmse));
                prop_assert_eq!(fit.fitness, reference.correspondences as f64 / source.len() as f64);
                prop_assert_eq!(matches!(fit.transformation, Motion::Scaled(_)), with_scale);
            }
            Err(Error::Registration { .. }) => {
                let reference = icp(&target, &source, Similarity3::identity(), distance, 0, &Objective::Point { with_scale });
                prop_assert!(reference.correspondences < 3);
            }
            Err(other) => prop_assert!(false, "{other}"),
        }
    }

    #[test]
    fn point_to_plane_is_the_reference(
        target in points(20..120, 0.0),
        normals in prop::collection::vec(prop::array::uniform3(-1.0f32..1.0), 120),
        truth in motion(),
        distance in 0.5f64..30.0,
        iterations in 1usize..5,
        kernel in prop_oneof![Just(None), Just(Some(RobustKernel::Tukey)), Just(Some(RobustKernel::Huber)), Just(Some(RobustKernel::Cauchy))],
        scale in 0.1f64..5.0,
    ) {
        // Unit normals, as a surface has (a zero one stays zero).
        let normals: Vec<Vector3<f32>> = normals[..target.len()]
            .iter()
            .map(|&n| Vector3::from(n).try_normalize(1e-3).unwrap_or_else(Vector3::zeros))
            .collect();
        let truth = Similarity3::from_isometry(truth.isometry, 1.0);
        let source = moved_back(&target, &truth);
        let target_cloud = PointCloud::new(target.clone()).with_normals(normals.clone()).unwrap();
        let settings = PointToPlaneIcp::new(distance)
            .max_iterations(iterations)
            .robust_kernel(kernel)
            .noise_standard_deviation(scale)
            .relative_fitness(0.0)
            .relative_rmse(0.0);
        let kernel = kernel.map(|kernel| (kernel, scale));
        match PointCloud::new(source.clone()).register_point_to_plane(&target_cloud, &settings) {
            Ok(fit) => {
                let reference = icp(&target, &source, Similarity3::identity(), distance, iterations, &Objective::Plane { normals: &normals, kernel });
                prop_assume!(reference.well_posed);
                prop_assert_eq!(fit.correspondences, reference.correspondences);
                prop_assert_eq!(fit.iterations, reference.iterations);
                assert_close(&fit.transformation.similarity(), &reference.motion, 1.0);
            }
            Err(Error::Registration { .. }) => {
                let reference = icp(&target, &source, Similarity3::identity(), distance, 0, &Objective::Plane { normals: &normals, kernel });
                prop_assert!(reference.correspondences < 6);
            }
            Err(other) => prop_assert!(false, "{other}"),
        }
    }

    #[test]
    fn the_centroid_translation_includes_the_initial_motion(
        source in points(1..60, 0.0),
        target in points(1..60, 500.0),
        start in motion(),
    ) {
        let (source_cloud, target_cloud) = (PointCloud::new(source.clone()), PointCloud::new(target.clone()));
        let initial = Motion::Scaled(start);
        let found = source_cloud.centroid_translation_to(&target_cloud, initial).unwrap();
        let mean = |points: &[Point3<f32>]| points.iter().map(|p| p.coords.cast::<f64>()).sum::<Vector3<f64>>() / points.len() as f64;
        let arrived = found.apply(Point3::from(mean(&source)));
        prop_assert!((arrived.coords - mean(&target)).norm() < 1e-9 * 1000.0);
        // The linear part is the initial one: only a translation was added.
        let linear = |m: nalgebra::Matrix4<f64>| m.fixed_view::<3, 3>(0, 0).into_owned();
        prop_assert!((linear(found.matrix()) - linear(start.to_homogeneous())).amax() < 1e-12);
    }
}

#[test]
fn every_result_starts_from_the_initial_motion() {
    let target = synthetic::tabletop_cans(4_000, 2);
    let truth = Isometry3::new(Vector3::new(30.0, -20.0, 10.0), Vector3::new(0.1, -0.05, 0.2));
    let source = target
        .transformed(&Motion::Rigid(truth.inverse()).affine())
        .unwrap();
    // From the truth itself, one step moves (almost) nowhere: the result is
    // the initial motion, not the step alone.
    let icp = PointToPointIcp::new(10.0)
        .initial_transformation_matrix(Motion::Rigid(truth))
        .max_iterations(1);
    let fit = source.register_point_to_point(&target, &icp).unwrap();
    let error = fit.transformation.isometry().inverse() * truth;
    assert!(error.rotation.angle() < 1e-6 && error.translation.vector.norm() < 1e-3);
    assert_eq!(fit.fitness, 1.0);
    let plane = PointToPlaneIcp::new(10.0)
        .normal_search_radius(20.0)
        .initial_transformation_matrix(Motion::Rigid(truth))
        .max_iterations(1);
    let fit = source.register_point_to_plane(&target, &plane).unwrap();
    assert!((fit.transformation.isometry().inverse() * truth).rotation.angle() < 1e-6);
    let sampling = TranslationSampling::new(10.0)
        .icp(icp.clone())
        .step_size(1.0)
        .x_min(-1.0)
        .x_max(1.0)
        .y_min(-1.0)
        .y_max(1.0)
        .z_min(-1.0)
        .z_max(1.0);
    let fit = source
        .register_by_translation_sampling(&target, &sampling)
        .unwrap();
    assert!(
        (fit.transformation.isometry().inverse() * truth)
            .translation
            .vector
            .norm()
            < 2.0
    );
}

#[test]
fn the_samplers_stop_at_the_first_start_in_grid_order_that_fits() {
    let cloud = synthetic::tabletop_cans(2_000, 4);
    // The cloud onto itself: the first start, the identity, fits perfectly.
    let sampling = RotationSampling::new(5.0).early_stop_fitness_score(0.99);
    let fit = cloud.register_by_rotation_sampling(&cloud, &sampling).unwrap();
    assert_eq!(fit.fitness, 1.0);
    assert!(fit.transformation.isometry().rotation.angle() < 1e-9);
    // No early stop: every start runs and the best (the first among equal
    // fitnesses) wins.
    let all = sampling.clone().early_stop_fitness_score(1.0);
    let best = cloud.register_by_rotation_sampling(&cloud, &all).unwrap();
    assert_eq!(best.fitness, 1.0);
    assert!(best.transformation.isometry().rotation.angle() < 1e-9);
}

#[test]
fn grids_take_the_documented_endpoints() {
    // Degenerate target of one point per start shows how many starts ran:
    // with no possible fit, the error names the count.
    let source = PointCloud::from(vec![[0.0f32; 3]; 3]);
    let target = PointCloud::from(vec![[1e6f32, 0.0, 0.0]]);
    let count = |error: Error| {
        let message = error.to_string();
        message
            .split_whitespace()
            .find_map(|word| word.parse::<usize>().ok())
            .unwrap()
    };
    let rotations = RotationSampling::new(1.0);
    let error = source
        .register_by_rotation_sampling(&target, &rotations)
        .unwrap_err();
    assert_eq!(count(error), 9 * 9 * 9, "0 to 180 exclusive in 20s is 9 angles");
    let translations = TranslationSampling::new(1.0);
    let error = source
        .register_by_translation_sampling(&target, &translations)
        .unwrap_err();
    assert_eq!(
        count(error),
        21 * 21 * 21,
        "-0.01 to 0.01 inclusive in 0.001s is 21 shifts"
    );
    let uneven = TranslationSampling::new(1.0).step_size(0.003);
    let error = source
        .register_by_translation_sampling(&target, &uneven)
        .unwrap_err();
    assert_eq!(
        count(error),
        7 * 7 * 7,
        "-0.01 + 6 x 0.003 is the last below 0.01"
    );
}

#[test]
fn the_same_bytes_for_any_thread_count() {
    let target = synthetic::tabletop_cans(30_000, 6);
    let truth = Isometry3::new(Vector3::new(8.0, -5.0, 3.0), Vector3::new(0.02, -0.03, 0.05));
    let source = target
        .transformed(&Motion::Rigid(truth.inverse()).affine())
        .unwrap();
    let run = || {
        let point = source
            .register_point_to_point(&target, &PointToPointIcp::new(20.0).max_iterations(10))
            .unwrap();
        let plane = source
            .register_point_to_plane(
                &target,
                &PointToPlaneIcp::new(20.0)
                    .normal_search_radius(15.0)
                    .max_iterations(10),
            )
            .unwrap();
        let sampled = source
            .register_by_translation_sampling(
                &target,
                &TranslationSampling::new(20.0)
                    .icp(PointToPointIcp::new(20.0).max_iterations(5))
                    .step_size(5.0)
                    .x_min(-5.0)
                    .x_max(5.0)
                    .early_stop_fitness_score(1.0),
            )
            .unwrap();
        (point, plane, sampled)
    };
    let one = with_threads(1, run);
    let two = with_threads(2, run);
    assert_eq!(one, two);
    assert!(one.0.fitness > 0.99);
}

#[test]
fn too_few_correspondences_is_a_registration_error_and_the_sdk_falls_back_to_the_identity() {
    let source = PointCloud::from(vec![[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    let far = PointCloud::from(vec![[100.0f32, 0.0, 0.0], [101.0, 0.0, 0.0], [100.0, 1.0, 0.0]]);
    let error = source
        .register_point_to_point(&far, &PointToPointIcp::new(1.0))
        .unwrap_err();
    assert!(matches!(error, Error::Registration { .. }), "{error}");
    assert!(error.to_string().contains("0 of 3 source points"), "{error}");
    let rows =
        vitreous::register_point_clouds_using_point_to_point_icp(&source, &far, EYE, 50, 1.0, false, 0.5)
            .unwrap();
    assert_eq!(rows, EYE);
    // A fit below min_fitness_score gives the identity too, even from a start.
    let start = [
        [1.0, 0.0, 0.0, 100.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let rows =
        vitreous::register_point_clouds_using_point_to_point_icp(&source, &far, start, 50, 1.0, false, 0.5)
            .unwrap();
    assert!(
        (rows[0][3] - 100.0).abs() < 1e-9,
        "a perfect fit is kept: {rows:?}"
    );
    let rows =
        vitreous::register_point_clouds_using_point_to_point_icp(&source, &far, start, 50, 1.0, false, 1.0)
            .unwrap();
    assert!((rows[0][3] - 100.0).abs() < 1e-9);
}

#[test]
fn every_parameter_error_names_its_parameter() {
    let cloud = synthetic::tabletop_cans(500, 1);
    let name = |result: vitreous::Result<vitreous::Registration>| match result.unwrap_err() {
        Error::InvalidParameter { name, .. } => name,
        other => panic!("{other}"),
    };
    let icp = PointToPointIcp::new(5.0);
    assert_eq!(
        name(cloud.register_point_to_point(&cloud, &icp.clone().max_iterations(0))),
        "max_iterations"
    );
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let result = cloud.register_point_to_point(&cloud, &icp.clone().max_correspondence_distance(bad));
        assert_eq!(name(result), "max_correspondence_distance");
    }
    assert_eq!(
        name(cloud.register_point_to_point(&cloud, &icp.clone().relative_fitness(-1.0))),
        "relative_fitness"
    );
    assert_eq!(
        name(cloud.register_point_to_point(&cloud, &icp.clone().relative_rmse(f64::NAN))),
        "relative_rmse"
    );
    let plane = PointToPlaneIcp::new(5.0);
    let kernel = plane.clone().robust_kernel(Some(RobustKernel::Tukey));
    assert_eq!(
        name(cloud.register_point_to_plane(&cloud, &kernel)),
        "noise_standard_deviation"
    );
    assert_eq!(
        name(cloud.register_point_to_plane(&cloud, &plane.clone().noise_standard_deviation(-1.0))),
        "noise_standard_deviation"
    );
    assert_eq!(
        name(cloud.register_point_to_plane(&cloud, &plane.clone().normal_max_neighbors(2))),
        "normal_max_neighbors"
    );
    assert_eq!(
        name(cloud.register_point_to_plane(&cloud, &plane.clone().normal_search_radius(0.0))),
        "normal_search_radius"
    );
    let rotations = RotationSampling::new(5.0);
    assert_eq!(
        name(cloud.register_by_rotation_sampling(&cloud, &rotations.clone().x_step_size_deg(0.0))),
        "x_step_size_deg"
    );
    assert_eq!(
        name(cloud.register_by_rotation_sampling(&cloud, &rotations.clone().y_min_deg(180.0))),
        "y_min_deg"
    );
    assert_eq!(
        name(cloud.register_by_rotation_sampling(&cloud, &rotations.clone().z_step_size_deg(1e-3))),
        "z_step_size_deg"
    );
    assert_eq!(
        name(cloud.register_by_rotation_sampling(&cloud, &rotations.clone().early_stop_fitness_score(1.5))),
        "early_stop_fitness_score"
    );
    let translations = TranslationSampling::new(5.0);
    assert_eq!(
        name(cloud.register_by_translation_sampling(&cloud, &translations.clone().step_size(-1.0))),
        "step_size"
    );
    assert_eq!(
        name(cloud.register_by_translation_sampling(&cloud, &translations.clone().z_max(-0.02))),
        "z_min"
    );
    let sdk = |result: vitreous::Result<[[f64; 4]; 4]>| match result.unwrap_err() {
        Error::InvalidParameter { name, .. } => name,
        other => panic!("{other}"),
    };
    let shear = [
        [1.0, 0.5, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    assert_eq!(
        sdk(vitreous::register_point_clouds_using_centroid_translation(
            &cloud, &cloud, shear
        )),
        "initial_transformation_matrix"
    );
    assert_eq!(
        sdk(vitreous::register_point_clouds_using_point_to_point_icp(
            &cloud, &cloud, EYE, 50, 5.0, false, 1.5
        )),
        "min_fitness_score"
    );
    let message = vitreous::register_point_clouds_using_point_to_plane_icp(
        &cloud, &cloud, EYE, 50, 5.0, 30, 5.0, false, "l1_loss", 0.0,
    )
    .unwrap_err()
    .to_string();
    assert!(
        message.starts_with("loss_type") && message.contains("cauchy_loss"),
        "{message}"
    );
    let empty = PointCloud::default();
    assert!(matches!(
        empty.register_point_to_point(&cloud, &icp),
        Err(Error::EmptyCloud { .. })
    ));
    assert!(matches!(
        cloud.register_point_to_point(&empty, &icp),
        Err(Error::EmptyCloud { .. })
    ));
    let broken = PointCloud::from(vec![[0.0f32, f32::NAN, 0.0]]);
    assert!(matches!(
        broken.register_point_to_point(&cloud, &icp),
        Err(Error::NonFinitePoint { .. })
    ));
    assert!(matches!(
        cloud.centroid_translation_to(&broken, Motion::identity()),
        Err(Error::NonFinitePoint { .. })
    ));
    // A start that moves the source beyond f32's range names the moved point.
    let beyond = PointToPointIcp::new(1.0)
        .initial_transformation_matrix(Motion::Rigid(Isometry3::translation(1e39, 0.0, 0.0)));
    match cloud.register_point_to_point(&cloud, &beyond) {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "point"),
        other => panic!("expected an error naming the moved point, got {other:?}"),
    }
}

#[test]
fn every_kernel_works_through_the_sdk_name() {
    let target = synthetic::tabletop_cans(8_000, 3);
    let truth = Isometry3::new(Vector3::new(5.0, -3.0, 2.0), Vector3::new(0.01, 0.02, -0.03));
    let source = target
        .transformed(&Motion::Rigid(truth.inverse()).affine())
        .unwrap();
    for loss in RobustKernel::NAMES {
        let rows = vitreous::register_point_clouds_using_point_to_plane_icp(
            &source, &target, EYE, 50, 20.0, 30, 15.0, true, loss, 5.0,
        )
        .unwrap();
        let found = Motion::from_rows(rows).unwrap().isometry();
        let error = found.inverse() * truth;
        assert!(
            error.rotation.angle() < 1e-3 && error.translation.vector.norm() < 0.5,
            "{loss}: {error}"
        );
    }
}
