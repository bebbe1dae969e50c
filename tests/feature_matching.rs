//! Feature matching: the nearest descriptors against a brute-force scan in
//! f64 (random dimensions, coarse values so that ties are common), the
//! mutual check and the cut to `max_correspondences`, the tuple test on a
//! rigid motion with wrong matches mixed in, FPFH matches on a real scan
//! moved rigidly, thread counts, errors.

mod common;

use common::with_threads;
use nalgebra::{Point3, Rotation3, Vector3};
use proptest::prelude::*;
use vitreous::io::LoadOptions;
use vitreous::{Descriptors, Error, FeatureMatching, Fpfh, PointCloud, match_features_using_kdtree};

fn squared(a: &[f32], b: &[f32]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(&x, &y)| (f64::from(x) - f64::from(y)).powi(2))
        .sum()
}

/// The nearest row of `to` to `row` and its squared distance, lowest index
/// among equals.
fn brute_nearest(row: &[f32], to: &Descriptors) -> (usize, f64) {
    to.rows()
        .enumerate()
        .map(|(index, other)| (index, squared(row, other)))
        .fold(
            (usize::MAX, f64::INFINITY),
            |best, c| if c.1 < best.1 { c } else { best },
        )
}

fn brute_matches(
    source: &Descriptors,
    target: &Descriptors,
    cross_check: bool,
    max: usize,
) -> Vec<(usize, usize)> {
    let mut kept: Vec<(usize, usize, f64)> = source
        .rows()
        .enumerate()
        .map(|(i, row)| {
            let (j, d) = brute_nearest(row, target);
            (i, j, d)
        })
        .filter(|&(i, j, _)| !cross_check || brute_nearest(target.row(j), source).0 == i)
        .collect();
    kept.sort_by(|a, b| a.2.total_cmp(&b.2).then(a.0.cmp(&b.0)));
    kept.truncate(max);
    kept.sort_by_key(|k| k.0);
    kept.into_iter().map(|(i, j, _)| (i, j)).collect()
}

fn descriptors(dimension: usize, rows: usize) -> impl Strategy<Value = Descriptors> {
    prop::collection::vec(
        prop_oneof![(0u8..4).prop_map(f32::from), -10.0f32..10.0],
        rows * dimension,
    )
    .prop_map(move |values| Descriptors::new(dimension, values).unwrap())
}

fn descriptor_pair() -> impl Strategy<Value = (Descriptors, Descriptors)> {
    (1usize..40, 1usize..200, 1usize..200)
        .prop_flat_map(|(dimension, n, m)| (descriptors(dimension, n), descriptors(dimension, m)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn matches_are_the_brute_force((source, target) in descriptor_pair(), cross_check: bool, max in 1usize..250) {
        let matching = FeatureMatching::new().cross_check(cross_check).max_correspondences(max);
        let ours = matching.matches(&source, &target, None).unwrap();
        prop_assert_eq!(ours, brute_matches(&source, &target, cross_check, max));
    }
}

/// `count` points in a 1 m cube and the same points moved rigidly, with
/// one descriptor each that names the point (so every match is right),
/// then the target descriptors of `wrong` points swapped around.
fn moved_scene(count: usize, wrong: usize) -> (Vec<Point3<f32>>, Vec<Point3<f32>>, Descriptors, Descriptors) {
    let source: Vec<Point3<f32>> = (0..count)
        .map(|i| {
            let t = i as f32;
            Point3::new((t * 0.618).fract(), (t * 0.377).fract(), (t * 0.1234).fract())
        })
        .collect();
    let rotation = Rotation3::from_euler_angles(0.4f32, 0.2, -0.9);
    let target: Vec<Point3<f32>> = source
        .iter()
        .map(|p| rotation * p + Vector3::new(2.0, 0.0, -1.0))
        .collect();
    let names: Vec<[f32; 2]> = (0..count).map(|i| [i as f32, (i * i % 97) as f32]).collect();
    let mut moved = names.clone();
    for i in 0..wrong {
        moved.swap(i, (i * 31 + 7) % wrong);
    }
    (
        source,
        target,
        Descriptors::from_rows(&names).unwrap(),
        Descriptors::from_rows(&moved).unwrap(),
    )
}

/// Whether the correspondences `a`, `b` keep their distance within the
/// tuple test's ratio.
fn consistent(
    points: (&[Point3<f32>], &[Point3<f32>]),
    a: (usize, usize),
    b: (usize, usize),
    scale: f64,
) -> bool {
    let source = (points.0[a.0].cast::<f64>() - points.0[b.0].cast::<f64>()).norm();
    let target = (points.1[a.1].cast::<f64>() - points.1[b.1].cast::<f64>()).norm();
    source * scale < target && target < source / scale
}

#[test]
fn the_tuple_test_keeps_what_a_rigid_motion_explains() {
    let (source_points, target_points, source, target) = moved_scene(400, 120);
    let points = (source_points.as_slice(), target_points.as_slice());
    let candidates = FeatureMatching::new().matches(&source, &target, None).unwrap();
    let right = |pairs: &[(usize, usize)]| pairs.iter().filter(|(i, j)| i == j).count();
    assert_eq!(candidates.len(), 400);
    let wrong_before = 400 - right(&candidates);
    assert!(wrong_before > 100);
    let scale = 0.99;
    let tested = FeatureMatching::new()
        .tuple_test(true)
        .tuple_scale(scale)
        .matches(&source, &target, Some(points))
        .unwrap();
    // Every right match is drawn with two others right many times over; a
    // wrong one passes only when chance keeps two of its distances within
    // 1%.
    assert_eq!(right(&tested), 400 - wrong_before, "every right match kept");
    assert!(
        tested.len() - right(&tested) <= wrong_before / 5,
        "{} wrong kept",
        tested.len() - right(&tested)
    );
    // What is kept is in some consistent triple of candidates.
    for &kept in &tested {
        let partners: Vec<(usize, usize)> = candidates
            .iter()
            .copied()
            .filter(|&c| consistent(points, kept, c, scale))
            .collect();
        let in_triple = partners
            .iter()
            .any(|&a| partners.iter().any(|&b| consistent(points, a, b, scale)));
        assert!(in_triple, "{kept:?} is in no consistent triple");
    }
}

#[test]
fn the_tuple_test_draws_the_same_for_the_same_seed() {
    let (source_points, target_points, source, target) = moved_scene(300, 150);
    let points = Some((source_points.as_slice(), target_points.as_slice()));
    let run = |seed: u64| {
        FeatureMatching::new()
            .tuple_test(true)
            .max_correspondences(60)
            .seed(seed)
            .matches(&source, &target, points)
            .unwrap()
    };
    assert_eq!(run(3), run(3));
    assert!(run(3).len() <= 60);
}

#[test]
fn fpfh_of_a_real_scan_moved_rigidly_matches_itself() {
    let Some(path) = common::shared_data("real/open3d/frag_115.ply") else {
        return;
    };
    let everything = LoadOptions::new().remove_duplicated_points(false);
    let scan = vitreous::io::load_point_cloud_with_options(path, &everything).unwrap();
    let scan = PointCloud::new(scan.positions().iter().step_by(4).copied().collect());
    let rotation = Rotation3::from_euler_angles(0.3f32, -0.5, 1.2);
    let moved = PointCloud::new(
        scan.positions()
            .iter()
            .map(|p| rotation * p + Vector3::new(0.5, 2.0, -1.0))
            .collect(),
    );
    // Normals towards a viewpoint that moves with the scan, so both sides
    // sign them alike.
    let fpfh = Fpfh::new().normal_radius(0.03).feature_radius(0.06);
    let with_normals = |cloud: &PointCloud, viewpoint: Point3<f64>| {
        let estimation = vitreous::NormalEstimation::new()
            .max_neighbors(20)
            .search_radius(Some(0.03))
            .orientation(vitreous::NormalOrientation::TowardsViewpoint(viewpoint));
        cloud.estimate_normals(&estimation).unwrap()
    };
    let viewpoint = Point3::new(1.5f32, 1.5, 3.0);
    let source = with_normals(&scan, viewpoint.cast())
        .fpfh_features(&fpfh)
        .unwrap();
    let target = with_normals(
        &moved,
        (rotation * viewpoint + Vector3::new(0.5, 2.0, -1.0)).cast(),
    )
    .fpfh_features(&fpfh)
    .unwrap();
    let pairs = FeatureMatching::new()
        .max_correspondences(usize::MAX)
        .matches(&source, &target, None)
        .unwrap();
    // The descriptors of a point and of its moved copy differ only by the
    // rounding of the motion, so a mutual match is the point itself unless
    // a neighbour's descriptor is as close; the mutual check drops the
    // ambiguous ones.
    let right = pairs.iter().filter(|(i, j)| i == j).count();
    assert!(
        pairs.len() * 2 >= scan.len(),
        "{} mutual of {}",
        pairs.len(),
        scan.len()
    );
    assert!(
        right * 100 >= pairs.len() * 99,
        "{right} of {} pairs matched to themselves",
        pairs.len()
    );
}

#[test]
fn the_same_answer_for_any_thread_count() {
    let (source_points, target_points, source, target) = moved_scene(2_000, 500);
    let points = Some((source_points.as_slice(), target_points.as_slice()));
    let matching = FeatureMatching::new().tuple_test(true);
    let one = with_threads(1, || matching.matches(&source, &target, points).unwrap());
    let two = with_threads(2, || matching.matches(&source, &target, points).unwrap());
    assert_eq!(one, two);
}

#[test]
fn bad_parameters_name_themselves() {
    let (source_points, target_points, source, target) = moved_scene(10, 0);
    let name = |result: vitreous::Result<Vec<(usize, usize)>>| match result {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("expected an error, got {other:?}"),
    };
    let empty = Descriptors::new(2, Vec::new()).unwrap();
    let wide = Descriptors::new(3, vec![0.0; 30]).unwrap();
    let sdk =
        |s: &Descriptors,
         t: &Descriptors,
         sp: Option<&[Point3<f32>]>,
         tp: Option<&[Point3<f32>]>,
         tuple: bool,
         scale: f64,
         max: usize| { match_features_using_kdtree(s, t, sp, tp, true, tuple, scale, max) };
    assert_eq!(
        name(sdk(&empty, &target, None, None, false, 0.95, 10)),
        "source_features"
    );
    assert_eq!(
        name(sdk(&source, &empty, None, None, false, 0.95, 10)),
        "target_features"
    );
    assert_eq!(
        name(sdk(&source, &wide, None, None, false, 0.95, 10)),
        "target_features"
    );
    assert_eq!(
        name(sdk(&source, &target, None, None, false, 0.0, 10)),
        "tuple_scale"
    );
    assert_eq!(
        name(sdk(&source, &target, None, None, false, 1.5, 10)),
        "tuple_scale"
    );
    assert_eq!(
        name(sdk(&source, &target, None, None, false, 0.95, 0)),
        "max_correspondences"
    );
    assert_eq!(
        name(sdk(&source, &target, Some(&source_points), None, true, 0.95, 10)),
        "source_points"
    );
    assert_eq!(
        name(sdk(
            &source,
            &target,
            Some(&source_points[..5]),
            None,
            false,
            0.95,
            10
        )),
        "source_points"
    );
    let mut bad = target_points.clone();
    bad[3].y = f32::NAN;
    assert_eq!(
        name(sdk(&source, &target, None, Some(&bad), false, 0.95, 10)),
        "target_points"
    );
    assert!(
        sdk(
            &source,
            &target,
            Some(&source_points),
            Some(&target_points),
            true,
            0.95,
            10
        )
        .is_ok()
    );
}
