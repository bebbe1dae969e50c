//! `NeighborIndex` against a brute force that measures the same f32
//! distances between centred coordinates, on random, clustered, duplicated,
//! collinear, sparse-halo and far-from-origin clouds, and across thread
//! counts.

mod common;

use common::with_threads;
use nalgebra::Point3;
use proptest::prelude::*;
use vitreous::{Error, Neighbor, NeighborIndex, PointCloud, QuerySelf};

/// The coordinates the index measures: the positions less the cloud's f64
/// centroid, rounded to f32.
fn centred(cloud: &PointCloud) -> Vec<[f32; 3]> {
    let centroid = cloud.centroid().unwrap();
    cloud
        .positions()
        .iter()
        .map(|p| (p.cast::<f64>() - centroid).cast::<f32>().into())
        .collect()
}

fn squared(a: [f32; 3], b: [f32; 3]) -> f32 {
    let [dx, dy, dz] = [0, 1, 2].map(|axis| b[axis] - a[axis]);
    (dx * dx + dy * dy) + dz * dz
}

/// Every point by (squared distance, index) from `query`, skipping `skip`.
fn ranked(points: &[[f32; 3]], query: [f32; 3], skip: Option<usize>) -> Vec<Neighbor> {
    let mut all: Vec<Neighbor> = points
        .iter()
        .enumerate()
        .filter(|&(index, _)| Some(index) != skip)
        .map(|(index, &point)| Neighbor {
            index: index as u32,
            squared_distance: squared(point, query),
        })
        .collect();
    all.sort_by(|a, b| {
        a.squared_distance
            .total_cmp(&b.squared_distance)
            .then(a.index.cmp(&b.index))
    });
    all
}

fn skip_of(query_self: QuerySelf, index: usize) -> Option<usize> {
    (query_self == QuerySelf::Excluded).then_some(index)
}

/// Clouds of the shapes that stress a grid: a uniform cube, tight clusters,
/// exact duplicates, a line, a dense patch in a sparse halo a hundred times
/// wider; each optionally moved far from the origin.
fn shaped_cloud() -> impl Strategy<Value = PointCloud> {
    let uniform = prop::collection::vec(prop::array::uniform3(-10.0f32..10.0), 2..400).boxed();
    let clusters = (
        prop::collection::vec(prop::array::uniform3(-100.0f32..100.0), 1..6),
        prop::collection::vec((0usize..6, prop::array::uniform3(-0.5f32..0.5)), 2..400),
    )
        .prop_map(|(centres, offsets)| {
            offsets
                .into_iter()
                .map(|(centre, offset)| {
                    let c = centres[centre % centres.len()];
                    [c[0] + offset[0], c[1] + offset[1], c[2] + offset[2]]
                })
                .collect::<Vec<_>>()
        })
        .boxed();
    let duplicated = (
        prop::collection::vec(prop::array::uniform3(-2.0f32..2.0), 1..40),
        2usize..10,
    )
        .prop_map(|(points, copies)| {
            points
                .iter()
                .flat_map(|&point| std::iter::repeat_n(point, copies))
                .collect::<Vec<_>>()
        })
        .boxed();
    let line = prop::collection::vec(-50.0f32..50.0, 2..300)
        .prop_map(|ts| ts.into_iter().map(|t| [t, 0.5 * t, -2.0 * t]).collect::<Vec<_>>())
        .boxed();
    let halo = (
        prop::collection::vec(prop::array::uniform3(-1.0f32..1.0), 50..400),
        prop::collection::vec(prop::array::uniform3(-100.0f32..100.0), 0..40),
    )
        .prop_map(|(mut dense, sparse)| {
            dense.extend(sparse);
            dense
        })
        .boxed();
    (
        prop_oneof![uniform, clusters, duplicated, line, halo],
        any::<bool>(),
    )
        .prop_map(|(points, far)| {
            let offset = if far { [1e5f32, -1e5, 5e4] } else { [0.0; 3] };
            PointCloud::new(
                points
                    .into_iter()
                    .map(|p| Point3::new(p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]))
                    .collect(),
            )
        })
}

fn query_self() -> impl Strategy<Value = QuerySelf> {
    prop_oneof![Just(QuerySelf::Included), Just(QuerySelf::Excluded)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn k_nearest_of_each_is_the_brute_force(cloud in shaped_cloud(), k in 1usize..24, query_self in query_self()) {
        let available = cloud.len() - usize::from(query_self == QuerySelf::Excluded);
        prop_assume!(k <= available);
        let points = centred(&cloud);
        let lists = NeighborIndex::new(&cloud).unwrap().k_nearest_of_each(k, query_self).unwrap();
        prop_assert_eq!(lists.len(), cloud.len());
        for (index, &point) in points.iter().enumerate() {
            let expected = &ranked(&points, point, skip_of(query_self, index))[..k];
            prop_assert_eq!(lists.of(index), expected, "point {}", index);
        }
    }

    #[test]
    fn radius_and_hybrid_of_each_are_the_brute_force(
        cloud in shaped_cloud(),
        radius_factor in 0.001f64..0.5,
        max in prop::option::of(1usize..12),
        query_self in query_self(),
    ) {
        let points = centred(&cloud);
        let extent = points.iter().flat_map(|p| p.iter().map(|v| f64::from(v.abs()))).fold(1e-3, f64::max);
        let radius = radius_factor * extent;
        let lists = NeighborIndex::new(&cloud).unwrap().within_radius_of_each(radius, max, query_self).unwrap();
        for (index, &point) in points.iter().enumerate() {
            let mut expected: Vec<Neighbor> = ranked(&points, point, skip_of(query_self, index))
                .into_iter()
                .filter(|n| f64::from(n.squared_distance) <= radius * radius)
                .collect();
            if let Some(max) = max {
                expected.truncate(max);
            }
            prop_assert_eq!(lists.of(index), expected.as_slice(), "point {}", index);
        }
    }

    #[test]
    fn queries_anywhere_are_the_brute_force(
        cloud in shaped_cloud(),
        queries in prop::collection::vec(prop::array::uniform3(-300.0f64..300.0), 1..12),
        k in 1usize..10,
        radius in 0.01f64..40.0,
    ) {
        prop_assume!(k <= cloud.len());
        let centroid = cloud.centroid().unwrap();
        let points = centred(&cloud);
        let index = NeighborIndex::new(&cloud).unwrap();
        for query in queries {
            // Near the cloud as often as far from it.
            let query = Point3::from(query) + centroid.coords;
            let at: [f32; 3] = (query - centroid).cast::<f32>().into();
            let all = ranked(&points, at, None);
            prop_assert_eq!(index.k_nearest(query, k).unwrap(), all[..k].to_vec());
            let expected: Vec<Neighbor> =
                all.into_iter().filter(|n| f64::from(n.squared_distance) <= radius * radius).collect();
            prop_assert_eq!(index.within_radius(query, radius).unwrap(), expected);
        }
    }
}

#[test]
fn batch_queries_are_the_same_bytes_for_any_thread_count() {
    let scene = vitreous::synthetic::tabletop_cans(150_000, 4);
    let run = || {
        let index = NeighborIndex::new(&scene).unwrap();
        (
            index.k_nearest_of_each(12, QuerySelf::Excluded).unwrap(),
            index
                .within_radius_of_each(3.0, Some(30), QuerySelf::Included)
                .unwrap(),
        )
    };
    let one = with_threads(1, run);
    let two = with_threads(2, run);
    assert!(one == two);
}

#[test]
fn parameters_are_checked_and_named() {
    let cloud = PointCloud::from(vec![[0.0f32; 3], [1.0, 0.0, 0.0]]);
    let index = NeighborIndex::new(&cloud).unwrap();
    let name = |error: Error| match error {
        Error::InvalidParameter { name, .. } => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(name(index.k_nearest([0.0; 3], 0).unwrap_err()), "k");
    assert_eq!(name(index.k_nearest([0.0; 3], 3).unwrap_err()), "k");
    assert_eq!(
        name(index.k_nearest_of_each(2, QuerySelf::Excluded).unwrap_err()),
        "k"
    );
    assert!(index.k_nearest_of_each(2, QuerySelf::Included).is_ok());
    assert_eq!(
        name(index.k_nearest([f64::NAN, 0.0, 0.0], 1).unwrap_err()),
        "point"
    );
    assert_eq!(name(index.within_radius([0.0; 3], 0.0).unwrap_err()), "radius");
    assert_eq!(
        name(index.within_radius([0.0; 3], f64::INFINITY).unwrap_err()),
        "radius"
    );
    assert_eq!(
        name(
            index
                .within_radius_of_each(1.0, Some(0), QuerySelf::Included)
                .unwrap_err()
        ),
        "max_neighbors"
    );
    assert!(matches!(
        NeighborIndex::new(&PointCloud::default()),
        Err(Error::EmptyCloud { .. })
    ));
    let bad = PointCloud::new(vec![Point3::origin(), Point3::new(f32::NAN, 0.0, 0.0)]);
    assert!(matches!(
        NeighborIndex::new(&bad),
        Err(Error::NonFinitePoint { index: 1, .. })
    ));
}

#[test]
fn a_scan_with_flying_pixels_matches_the_brute_force_on_a_sample() {
    // Isolated points far from the rest go through the widest blocks and
    // the tree; check a strided sample of every kind of point.
    let scene = vitreous::synthetic::tabletop_cans(30_000, 7);
    let points = centred(&scene);
    let lists = NeighborIndex::new(&scene)
        .unwrap()
        .k_nearest_of_each(20, QuerySelf::Excluded)
        .unwrap();
    for index in (0..scene.len()).step_by(97) {
        assert_eq!(
            lists.of(index),
            &ranked(&points, points[index], Some(index))[..20],
            "point {index}"
        );
    }
}

#[test]
fn one_repeated_point_answers_any_radius_and_k() {
    // Its grid's cells are far smaller than any radius asked.
    let cloud = PointCloud::new(vec![Point3::new(1e5, -2.5, 7.0); 50]);
    let index = NeighborIndex::new(&cloud).unwrap();
    for radius in [1e-30, 1.0, 1e30] {
        let lists = index
            .within_radius_of_each(radius, None, QuerySelf::Excluded)
            .unwrap();
        assert!(
            (0..50).all(|i| lists.of(i).len() == 49 && lists.of(i).iter().all(|n| n.squared_distance == 0.0))
        );
        assert_eq!(index.within_radius([1e5, -2.5, 7.0], radius).unwrap().len(), 50);
    }
    let nearest = index.k_nearest_of_each(49, QuerySelf::Excluded).unwrap();
    assert_eq!(
        nearest.of(3).iter().map(|n| n.index).collect::<Vec<_>>(),
        (0..50).filter(|&i| i != 3).collect::<Vec<u32>>()
    );
}
