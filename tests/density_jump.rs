//! The density-jump split: its definition recomputed by brute force in f64
//! (every point's neighbours by a scan, the profile and every split
//! scored), stacked boxes of known densities in any direction and far from
//! the origin, lines of two densities, thread counts, errors.

mod common;

use common::with_threads;
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use vitreous::{DensityJump, Error, PointCloud, cluster_point_cloud_based_on_density_jump};

/// The split by the definition, in f64 by brute force: the sorted order,
/// the split, and whether a near tie (within 1e-6) between two scores
/// leaves it to rounding.
fn brute_split(cloud: &PointCloud, jump: &DensityJump) -> (Vec<usize>, usize, bool) {
    let axis = jump.projection_axis.normalize();
    let points: Vec<Vector3<f64>> = cloud.positions().iter().map(|p| p.coords.cast()).collect();
    let t: Vec<f64> = points.iter().map(|p| p.dot(&axis)).collect();
    let (k, r) = (jump.num_nearest_neighbors, jump.neighborhood_radius);
    let dimensions = if jump.is_point_cloud_linear { 1.0 } else { 3.0 };
    let density: Vec<f64> = (0..points.len())
        .map(|i| {
            let mut distances: Vec<f64> = (0..points.len())
                .filter(|&j| j != i)
                .map(|j| {
                    if jump.is_point_cloud_linear {
                        (t[j] - t[i]).abs()
                    } else {
                        (points[j] - points[i]).norm()
                    }
                })
                .filter(|&d| d <= r)
                .collect();
            distances.sort_by(f64::total_cmp);
            distances.truncate(k);
            let m = distances.len();
            let d = if m == k { distances[m - 1] } else { r };
            (if m == 0 { 0.5 } else { m as f64 }).ln() - dimensions * d.max(r * 1e-6).ln()
        })
        .collect();
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| t[a].total_cmp(&t[b]).then(a.cmp(&b)));
    let n = order.len();
    let window = k.max((n as f64).sqrt().ceil() as usize).min(n / 2).max(1);
    let ts = |place: usize| t[order[place]];
    let valid = |split: usize| split >= window && split <= n - window && ts(split) > ts(split - 1);
    let mean = |places: std::ops::Range<usize>| {
        places.clone().map(|p| density[order[p]]).sum::<f64>() / places.len() as f64
    };
    let profile: Vec<(usize, f64)> = (0..=n)
        .filter(|&split| valid(split))
        .map(|split| (split, mean(split..split + window) - mean(split - window..split)))
        .collect();
    // The first of the largest, and whether another comes within 1e-6.
    let best = |scores: &[(usize, f64)]| -> Option<(usize, f64, bool)> {
        let top = scores.iter().map(|s| s.1.abs()).fold(f64::NEG_INFINITY, f64::max);
        let first = scores.iter().find(|s| s.1.abs() == top)?;
        let close = scores.iter().filter(|s| s.1.abs() >= top - 1e-6).count() > 1;
        Some((first.0, first.1, close))
    };
    let Some((coarse, sign, coarse_close)) = best(&profile) else {
        return (order, n, false);
    };
    let least = r * 1e-6;
    let log_gap = |place: usize| (ts(place + 1) - ts(place)).max(least).ln();
    let moments = |gaps: std::ops::Range<usize>| {
        let values: Vec<f64> = gaps.map(log_gap).collect();
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / values.len() as f64;
        (mean, variance)
    };
    let spacing: Vec<(usize, f64)> = (coarse.saturating_sub(window)..=coarse + window)
        .filter(|&split| window >= 3 && valid(split))
        .map(|split| {
            let (before, before_variance) = moments(split - window..split - 1);
            let (after, after_variance) = moments(split..split + window - 1);
            let spread = ((before_variance + after_variance) / (window - 1) as f64).sqrt();
            let difference = (before - after) * sign.signum();
            let score = if spread > 1e-9 {
                difference / spread
            } else if difference > 0.0 {
                f64::INFINITY
            } else {
                0.0
            };
            (split, score)
        })
        .filter(|s| s.1 > 0.0)
        .collect();
    match best(&spacing) {
        Some((split, _, close)) => (order, split, coarse_close || close),
        None => (order, coarse, coarse_close),
    }
}

fn cloud_strategy() -> impl Strategy<Value = (PointCloud, DensityJump)> {
    let points = prop::collection::vec(prop::array::uniform3(-1.0f32..1.0), 2..150);
    let dense = prop::collection::vec(prop::array::uniform3(-0.2f32..0.2), 0..150);
    (
        points,
        dense,
        prop::array::uniform3(-1.0f64..1.0),
        0.05f64..1.5,
        1usize..20,
        any::<bool>(),
    )
        .prop_filter("an axis", |(.., axis, _, _, _)| Vector3::from(*axis).norm() > 0.1)
        .prop_map(|(mut points, dense, axis, radius, k, linear)| {
            points.extend(dense.into_iter().map(|p| [p[0] + 1.5, p[1], p[2]]));
            let jump = DensityJump::new(axis.into())
                .neighborhood_radius(radius)
                .num_nearest_neighbors(k)
                .is_point_cloud_linear(linear);
            (PointCloud::from(points), jump)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn the_split_is_the_definitions((cloud, jump) in cloud_strategy()) {
        let split = cloud.density_jump_split(&jump).unwrap();
        let (order, at, near_tie) = brute_split(&cloud, &jump);
        // f32 neighbour distances against f64 ones: a near tie may go
        // either way.
        prop_assume!(!near_tie);
        let mut lower: Vec<usize> = order[..at].to_vec();
        lower.sort_unstable();
        prop_assert_eq!(&split.lower, &lower);
        prop_assert_eq!(split.lower.len() + split.upper.len(), cloud.len());
    }
}

/// A sparse box of `sparse` points in `[0, 1]^3` below a box of `dense`
/// points on top of it, along `axis` (the boxes' third side), moved by
/// `offset`.
fn stacked_boxes(sparse: usize, dense: usize, axis: Vector3<f32>, offset: Vector3<f32>) -> PointCloud {
    let axis = axis.normalize();
    let helper = if axis.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = axis.cross(&helper).normalize();
    let v = axis.cross(&u);
    let mut state = 99u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 40) as f32 / (1u64 << 24) as f32
    };
    let positions = (0..sparse + dense)
        .map(|i| {
            let height = if i < sparse { next() } else { 1.0 + next() };
            Point3::from(offset + u * next() + v * next() + axis * height)
        })
        .collect();
    PointCloud::new(positions)
}

#[test]
fn stacked_boxes_split_where_the_density_changes() {
    for (axis, offset) in [
        (Vector3::z(), Vector3::zeros()),
        (Vector3::new(1.0, -2.0, 0.5), Vector3::zeros()),
        (Vector3::z(), Vector3::new(1e4, -2e4, 5e3)),
    ] {
        let cloud = stacked_boxes(3_000, 24_000, axis, offset);
        let jump = DensityJump::new(axis.cast()).neighborhood_radius(0.3);
        let split = cloud.density_jump_split(&jump).unwrap();
        let at_one = f64::from(offset.dot(&axis.normalize())) + 1.0;
        assert!(
            (split.boundary - at_one).abs() < 0.03,
            "{axis:?}: boundary {}",
            split.boundary
        );
        // Eight times denser, ln 8 = 2.1 apart; the points beside the
        // interface have neighbours on both sides, which blurs the score.
        assert!(split.jump > 0.3, "eight times denser: {}", split.jump);
        let wrong = split.lower.iter().filter(|&&i| i >= 3_000).count()
            + split.upper.iter().filter(|&&i| i < 3_000).count();
        assert!(wrong * 100 <= cloud.len(), "{axis:?}: {wrong} on the wrong side");
        // Turning the axis round swaps the sides and the sign.
        let turned = cloud
            .density_jump_split(&DensityJump::new(-axis.cast()).neighborhood_radius(0.3))
            .unwrap();
        assert_eq!(
            (turned.lower.len(), turned.upper.len()),
            (split.upper.len(), split.lower.len())
        );
        assert!(turned.jump < -0.3);
    }
}

#[test]
fn a_line_of_two_densities_splits_at_the_change() {
    let line: Vec<[f32; 3]> = (0..300)
        .map(|i| [0.2 * i as f32, 0.0, 1.0])
        // 0.1 across the change: a point alone between two spacings would
        // belong to either side.
        .chain((0..1200).map(|i| [59.9 + 0.05 * i as f32, 0.0, 1.0]))
        .collect();
    let cloud = PointCloud::from(line);
    let [sparse, dense] =
        cluster_point_cloud_based_on_density_jump(&cloud, [1.0, 0.0, 0.0].into(), 12, 3.0, true).unwrap();
    assert_eq!((sparse.len(), dense.len()), (300, 1200));
    // In space the line's density is a line's too: the same split.
    let [sparse, dense] =
        cluster_point_cloud_based_on_density_jump(&cloud, [1.0, 0.0, 0.0].into(), 12, 3.0, false).unwrap();
    assert_eq!((sparse.len(), dense.len()), (300, 1200));
}

#[test]
fn one_position_along_the_axis_has_no_split() {
    let flat = PointCloud::from(
        (0..50)
            .map(|i| [i as f32, (i * i) as f32, 2.0])
            .collect::<Vec<_>>(),
    );
    let split = flat
        .density_jump_split(&DensityJump::new(Vector3::z()).neighborhood_radius(1.0))
        .unwrap();
    assert_eq!(
        (split.lower.len(), split.upper.len(), split.jump, split.boundary),
        (50, 0, 0.0, 2.0)
    );
}

#[test]
fn the_same_answer_for_any_thread_count() {
    let cloud = stacked_boxes(20_000, 100_000, Vector3::new(0.3, 0.2, 1.0), Vector3::zeros());
    for linear in [false, true] {
        let jump = DensityJump::new([0.3, 0.2, 1.0].into())
            .neighborhood_radius(0.2)
            .is_point_cloud_linear(linear);
        let one = with_threads(1, || cloud.density_jump_split(&jump).unwrap());
        let two = with_threads(2, || cloud.density_jump_split(&jump).unwrap());
        assert_eq!(one, two);
    }
}

#[test]
fn bad_parameters_name_themselves() {
    let cloud = stacked_boxes(50, 50, Vector3::z(), Vector3::zeros());
    let name = |result: vitreous::Result<[PointCloud; 2]>| match result {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("expected an error, got {other:?}"),
    };
    let sdk = |cloud: &PointCloud, axis: [f64; 3], k: usize, r: f64| {
        cluster_point_cloud_based_on_density_jump(cloud, axis.into(), k, r, false)
    };
    assert_eq!(name(sdk(&cloud, [0.0; 3], 12, 0.1)), "projection_axis");
    assert_eq!(
        name(sdk(&cloud, [f64::NAN, 0.0, 1.0], 12, 0.1)),
        "projection_axis"
    );
    assert_eq!(
        name(sdk(&cloud, [0.0, 0.0, 1.0], 0, 0.1)),
        "num_nearest_neighbors"
    );
    assert_eq!(
        name(sdk(&cloud, [0.0, 0.0, 1.0], 12, -1.0)),
        "neighborhood_radius"
    );
    assert_eq!(
        name(sdk(
            &PointCloud::from(vec![[0.0f32; 3]]),
            [0.0, 0.0, 1.0],
            12,
            0.1
        )),
        "point_cloud"
    );
    let broken = PointCloud::from(vec![[0.0f32; 3], [f32::NAN, 0.0, 0.0]]);
    assert!(matches!(
        sdk(&broken, [0.0, 0.0, 1.0], 12, 0.1),
        Err(Error::NonFinitePoint { index: 1, .. })
    ));
}

#[test]
fn a_gap_between_two_objects_keeps_them_apart() {
    let mut positions = stacked_boxes(3_000, 0, Vector3::z(), Vector3::zeros())
        .positions()
        .to_vec();
    let above = stacked_boxes(0, 20_000, Vector3::z(), Vector3::new(0.0, 0.0, 0.3));
    positions.extend_from_slice(above.positions());
    let cloud = PointCloud::new(positions);
    let split = cloud
        .density_jump_split(&DensityJump::new(Vector3::z()).neighborhood_radius(0.3))
        .unwrap();
    assert_eq!((split.lower.len(), split.upper.len()), (3_000, 20_000));
    assert!(split.boundary > 1.0 && split.boundary < 1.3, "{}", split.boundary);
}
