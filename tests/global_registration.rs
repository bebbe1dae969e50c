//! Fast Global Registration and TEASER++: TEASER++ on synthetic
//! correspondences with 95% outliers (its paper's headline) and with
//! scale, both registrations on a turned scene, the same bytes for any
//! thread count, the SDK's fallbacks, and every bad parameter named.

mod common;

use common::with_threads;
use nalgebra::{Isometry3, Point3, Similarity3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vitreous::{
    Error, FastGlobalRegistration, Motion, PointCloud, TeaserPlusPlus,
    register_point_clouds_using_fast_global_registration, register_point_clouds_using_teaserplusplus,
    synthetic,
};

const EYE: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// A point uniform in the cube `[-1, 1]^3`.
fn in_cube(rng: &mut ChaCha8Rng) -> Point3<f64> {
    Point3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    )
}

/// A vector no longer than `bound`, in any direction.
fn noise(rng: &mut ChaCha8Rng, bound: f64) -> Vector3<f64> {
    loop {
        let v = in_cube(rng).coords;
        if v.norm() <= 1.0 {
            return v * bound;
        }
    }
}

/// `count` correspondences of which the first `inliers` follow `truth`
/// within `bound` and the rest pair random points of the cube.
fn correspondences(
    truth: &Similarity3<f64>,
    count: usize,
    inliers: usize,
    bound: f64,
    seed: u64,
) -> (Vec<Point3<f64>>, Vec<Point3<f64>>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|at| {
            let source = in_cube(&mut rng);
            let target = if at < inliers {
                truth * source + noise(&mut rng, bound)
            } else {
                in_cube(&mut rng) * 2.0
            };
            (source, target)
        })
        .unzip()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    #[test]
    fn teaser_survives_95_percent_outliers(
        axis in prop::array::uniform3(-1.0f64..1.0),
        angle in 0.2f64..3.0,
        shift in prop::array::uniform3(-2.0f64..2.0),
        seed in any::<u64>(),
    ) {
        prop_assume!(Vector3::from(axis).norm() > 0.1);
        let rotation = UnitQuaternion::from_scaled_axis(Vector3::from(axis).normalize() * angle);
        let truth = Similarity3::from_parts(Vector3::from(shift).into(), rotation, 1.0);
        let bound = 0.01;
        let (source, target) = correspondences(&truth, 1000, 50, bound, seed);
        let fit = TeaserPlusPlus::new(bound).solve(&source, &target).unwrap();
        let found = fit.transformation.isometry();
        let turn = (found.rotation * rotation.inverse()).angle().to_degrees();
        let moved = (found.translation.vector - truth.isometry.translation.vector).norm();
        prop_assert!(turn < 0.5, "{turn} degrees off");
        prop_assert!(moved < 0.02, "{moved} off");
        let true_inliers = fit.inliers.iter().filter(|&&at| at < 50).count();
        prop_assert!(true_inliers >= 45 && fit.inliers.len() <= 55, "{:?}", fit.inliers);
    }
}

#[test]
fn teaser_estimates_a_scale() {
    let rotation = UnitQuaternion::from_euler_angles(0.3, -1.2, 2.5);
    let truth = Similarity3::from_parts(Vector3::new(0.5, 1.0, -2.0).into(), rotation, 2.5);
    let (source, target) = correspondences(&truth, 300, 90, 0.005, 7);
    let fit = TeaserPlusPlus::new(0.005)
        .estimate_scaling(true)
        .solve(&source, &target)
        .unwrap();
    let Motion::Scaled(found) = fit.transformation else {
        panic!("a rigid motion when the scale is estimated");
    };
    assert!((found.scaling() - 2.5).abs() < 0.01, "{}", found.scaling());
    assert!((found.isometry.rotation * rotation.inverse()).angle() < 0.01);
    // Without the scale, the same correspondences hold few consistent
    // pairs: distances in the target are 2.5 times those in the source.
    let rigid = TeaserPlusPlus::new(0.005).solve(&source, &target);
    assert!(rigid.is_err() || rigid.unwrap().clique.len() < 10);
}

/// The tabletop and a copy turned by about 34 degrees, the motion that
/// carries the copy back.
fn turned_scene() -> (PointCloud, PointCloud, Isometry3<f64>) {
    let target = synthetic::tabletop_cans(20_000, 3);
    let truth = Isometry3::new(Vector3::new(20.0, -10.0, 5.0), Vector3::new(0.1, -0.2, 0.55));
    let source = target
        .transformed(&Motion::Rigid(truth.inverse()).affine())
        .unwrap();
    (source, target, truth)
}

#[test]
fn both_registrations_find_a_large_turn_and_the_same_bytes_for_any_thread_count() {
    let (source, target, truth) = turned_scene();
    let fgr = FastGlobalRegistration::new(2.0)
        .normal_radius(20.0)
        .feature_radius(40.0);
    let teaser = TeaserPlusPlus::new(2.0).normal_radius(20.0).feature_radius(40.0);
    let run = || {
        (
            source.register_fast_global(&target, &fgr).unwrap(),
            source.register_teaser(&target, &teaser).unwrap(),
        )
    };
    let one = with_threads(1, run);
    let two = with_threads(2, run);
    assert_eq!(one, two);
    for motion in [one.0.transformation, one.1.registration.transformation] {
        let error = motion.isometry().inverse() * truth;
        assert!(error.rotation.angle().to_degrees() < 0.2, "{error}");
        assert!(error.translation.vector.norm() < 1.0, "{error}");
    }
    assert!(one.0.fitness > 0.99 && one.0.converged);
    assert!(one.1.registration.fitness > 0.9 && one.1.inliers.len() > 20);
    // use_absolute_scale changes nothing in TEASER++ (see its docs).
    let absolute = source
        .register_teaser(&target, &teaser.clone().use_absolute_scale(true))
        .unwrap();
    assert_eq!(absolute, one.1);
}

#[test]
fn the_result_includes_the_initial_motion() {
    let (source, target, truth) = turned_scene();
    // Start half-way: the registration finds the rest and returns the whole.
    let half = Isometry3::from_parts(
        (truth.translation.vector * 0.5).into(),
        UnitQuaternion::identity().slerp(&truth.rotation, 0.5),
    );
    let fgr = FastGlobalRegistration::new(2.0)
        .normal_radius(20.0)
        .feature_radius(40.0)
        .initial_transformation_matrix(Motion::Rigid(half));
    let teaser = TeaserPlusPlus::new(2.0)
        .normal_radius(20.0)
        .feature_radius(40.0)
        .initial_transformation_matrix(Motion::Rigid(half));
    let motions = [
        source.register_fast_global(&target, &fgr).unwrap().transformation,
        source
            .register_teaser(&target, &teaser)
            .unwrap()
            .registration
            .transformation,
    ];
    for motion in motions {
        let error = motion.isometry().inverse() * truth;
        assert!(error.rotation.angle().to_degrees() < 0.2, "{error}");
    }
}

#[test]
fn the_sdk_functions_return_the_matrix_and_fgr_falls_back_to_the_identity() {
    let (source, target, truth) = turned_scene();
    let rows = register_point_clouds_using_fast_global_registration(
        &source, &target, EYE, 20.0, 20, 40.0, 30, 0.3, 2.0,
    )
    .unwrap();
    let found = Motion::from_rows(rows).unwrap().isometry();
    assert!((found.inverse() * truth).rotation.angle() < 0.005);
    let rows = register_point_clouds_using_teaserplusplus(
        &source, &target, EYE, 20.0, 20, 40.0, 30, false, true, true, 0.95, 1000, 2.0, 1.0, false, 1.4, 100,
        1e-12,
    )
    .unwrap();
    let found = Motion::from_rows(rows).unwrap().isometry();
    assert!((found.inverse() * truth).rotation.angle() < 0.005);
    // Too few points, or a fitness no fit reaches: the SDK's identity.
    let two = PointCloud::from(vec![[0.0f32; 3], [1.0, 0.0, 0.0]]);
    let fgr = |source: &PointCloud, min_fitness_score: f64| {
        register_point_clouds_using_fast_global_registration(
            source,
            &target,
            EYE,
            20.0,
            20,
            40.0,
            30,
            min_fitness_score,
            2.0,
        )
        .unwrap()
    };
    assert_eq!(fgr(&two, 0.3), EYE);
    let half = source.every_nth(2).unwrap();
    let cropped = PointCloud::new(
        half.positions()
            .iter()
            .chain(two.positions().iter().cycle().take(half.len()))
            .copied()
            .collect(),
    );
    assert_eq!(fgr(&cropped, 0.9), EYE);
    // TEASER++ states no fallback: too few points is an error.
    let teaser = register_point_clouds_using_teaserplusplus(
        &two, &target, EYE, 20.0, 20, 40.0, 30, false, true, true, 0.95, 1000, 2.0, 1.0, false, 1.4, 100,
        1e-12,
    );
    assert!(matches!(teaser, Err(Error::Registration { .. })));
}

#[test]
fn too_few_consistent_correspondences_is_an_error() {
    let source = [Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0)];
    let result = TeaserPlusPlus::new(0.01).solve(&source, &source);
    assert!(matches!(result, Err(Error::Registration { .. })), "{result:?}");
    // Three points, pairwise inconsistent: no clique of 3.
    let source = [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.0, 2.0, 0.0),
    ];
    let target = [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(3.0, 0.0, 0.0),
        Point3::new(0.0, 7.0, 0.0),
    ];
    let result = TeaserPlusPlus::new(0.01).solve(&source, &target);
    assert!(matches!(result, Err(Error::Registration { .. })), "{result:?}");
}

/// The parameter an error names.
fn named<T: std::fmt::Debug>(result: vitreous::Result<T>) -> &'static str {
    match result.unwrap_err() {
        Error::InvalidParameter { name, .. } => name,
        other => panic!("{other}"),
    }
}

#[test]
fn every_parameter_error_names_its_parameter() {
    let cloud = synthetic::tabletop_cans(500, 1);
    let teaser = TeaserPlusPlus::new(2.0).normal_radius(20.0).feature_radius(40.0);
    let run = |options: TeaserPlusPlus| cloud.register_teaser(&cloud, &options);
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(named(run(teaser.clone().noise_bound(bad))), "noise_bound");
        assert_eq!(named(run(teaser.clone().cbar2(bad))), "cbar2");
        assert_eq!(
            named(run(teaser.clone().rotation_cost_threshold(bad))),
            "rotation_cost_threshold"
        );
        assert_eq!(named(run(teaser.clone().normal_radius(bad))), "normal_radius");
        assert_eq!(named(run(teaser.clone().feature_radius(bad))), "feature_radius");
    }
    for bad in [1.0, 0.5, f64::NAN] {
        assert_eq!(
            named(run(teaser.clone().rotation_gnc_factor(bad))),
            "rotation_gnc_factor"
        );
    }
    assert_eq!(
        named(run(teaser.clone().rotation_max_iterations(0))),
        "rotation_max_iterations"
    );
    for bad in [0, 20_001] {
        assert_eq!(
            named(run(teaser.clone().max_correspondences(bad))),
            "max_correspondences"
        );
    }
    assert_eq!(named(run(teaser.clone().tuple_scale(1.5))), "tuple_scale");
    assert_eq!(
        named(run(teaser.clone().normal_max_neighbors(2))),
        "normal_max_neighbors"
    );
    assert_eq!(
        named(run(teaser.clone().feature_max_neighbors(0))),
        "feature_max_neighbors"
    );

    let fgr = FastGlobalRegistration::new(2.0)
        .normal_radius(20.0)
        .feature_radius(40.0);
    let run = |options: FastGlobalRegistration| cloud.register_fast_global(&cloud, &options);
    for bad in [0.0, -1.0, f64::NAN] {
        assert_eq!(
            named(run(fgr.clone().max_correspondence_distance(bad))),
            "max_correspondence_distance"
        );
        assert_eq!(named(run(fgr.clone().normal_radius(bad))), "normal_radius");
    }
    assert_eq!(named(run(fgr.clone().iteration_number(0))), "iteration_number");
    // A factor of 1 never lowers the scale; one barely above 1 would take
    // millions of steps.
    for bad in [1.0, 0.9, 1.000_000_1] {
        assert_eq!(named(run(fgr.clone().division_factor(bad))), "division_factor");
    }
    assert_eq!(named(run(fgr.clone().tuple_scale(0.0))), "tuple_scale");
    assert_eq!(
        named(run(fgr.clone().maximum_tuple_count(0))),
        "maximum_tuple_count"
    );
    let sdk = register_point_clouds_using_fast_global_registration(
        &cloud, &cloud, EYE, 20.0, 20, 40.0, 30, 1.5, 2.0,
    );
    assert_eq!(named(sdk), "min_fitness_score");

    let points = [Point3::new(0.0, 0.0, 0.0); 4];
    assert_eq!(
        named(TeaserPlusPlus::new(0.01).solve(&points, &points[..3])),
        "target"
    );
    let mut far = points;
    far[2].x = f64::NAN;
    assert_eq!(named(TeaserPlusPlus::new(0.01).solve(&points, &far)), "target");
}
