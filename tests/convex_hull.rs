//! The convex hull against brute force: every point on or inside every
//! face, a closed outward surface, every strictly extreme point a vertex,
//! on random, gridded (coplanar and duplicated), spherical and
//! far-from-origin inputs; its errors and thread-count determinism.

mod common;

use std::collections::HashMap;

use common::with_threads;
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use robust::{Coord3D, orient3d};
use vitreous::{ConvexHull, Error, PointCloud};

fn coord(p: Point3<f64>) -> Coord3D<f64> {
    Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

/// Checks the hull of `cloud` exactly: containment, a closed oriented
/// surface of non-degenerate triangles, Euler's count, and that the unique
/// maximiser of each of many directions is a vertex.
fn assert_valid(cloud: &PointCloud, hull: &ConvexHull) {
    let vertices = hull.vertices();
    for (&index, vertex) in hull.vertex_indices().iter().zip(vertices) {
        assert_eq!(*vertex, cloud.positions()[index].cast::<f64>());
    }
    for triangle in hull.triangles() {
        let [a, b, c] = triangle.map(|v| vertices[v as usize]);
        let normal = (b - a).cross(&(c - a));
        assert!(normal.norm() > 0.0, "degenerate triangle {triangle:?}");
        for point in cloud.positions() {
            let point = point.cast::<f64>();
            assert!(
                orient3d(coord(a), coord(b), coord(c), coord(point)) >= 0.0,
                "{point:?} is above the face {triangle:?}"
            );
        }
    }
    let mut edges: HashMap<(u32, u32), usize> = HashMap::new();
    for triangle in hull.triangles() {
        for edge in 0..3 {
            *edges
                .entry((triangle[edge], triangle[(edge + 1) % 3]))
                .or_default() += 1;
        }
    }
    for (&(from, to), &count) in &edges {
        assert_eq!(count, 1, "edge {from}->{to} used {count} times");
        assert_eq!(edges.get(&(to, from)), Some(&1), "edge {from}->{to} has no twin");
    }
    assert_eq!(hull.triangles().len(), 2 * vertices.len() - 4);
    for k in 0..64 {
        let angle = k as f64 * 0.7;
        let direction = Vector3::new(
            angle.cos() * (k as f64 * 0.3).sin(),
            angle.sin(),
            (k as f64 * 1.3).cos(),
        );
        let heights: Vec<f64> = cloud
            .positions()
            .iter()
            .map(|p| p.cast::<f64>().coords.dot(&direction))
            .collect();
        let top = heights.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let winners: Vec<usize> = (0..heights.len()).filter(|&i| heights[i] == top).collect();
        let distinct = winners
            .iter()
            .all(|&i| cloud.positions()[i] == cloud.positions()[winners[0]]);
        if distinct {
            assert!(
                winners
                    .iter()
                    .any(|i| hull.vertex_indices().binary_search(i).is_ok()),
                "the extreme point {winners:?} along {direction:?} is not a vertex"
            );
        }
    }
}

/// Whether point `i` is a vertex of the hull by brute force: on some plane
/// through three points with every point on one side. For points in
/// general position that is exactly the hull's vertex set.
fn brute_force_vertices(points: &[Point3<f64>]) -> Vec<usize> {
    let n = points.len();
    let mut on_hull = vec![false; n];
    for a in 0..n {
        for b in a + 1..n {
            for c in b + 1..n {
                let sides: Vec<f64> = points
                    .iter()
                    .map(|&p| orient3d(coord(points[a]), coord(points[b]), coord(points[c]), coord(p)))
                    .collect();
                if sides.iter().all(|&s| s >= 0.0) || sides.iter().all(|&s| s <= 0.0) {
                    on_hull[a] = true;
                    on_hull[b] = true;
                    on_hull[c] = true;
                }
            }
        }
    }
    (0..n).filter(|&i| on_hull[i]).collect()
}

fn points(max_len: usize, scale: f32) -> impl Strategy<Value = Vec<Point3<f32>>> {
    prop::collection::vec(prop::array::uniform3(-scale..scale), 4..max_len)
        .prop_map(|raw| raw.into_iter().map(Point3::from).collect())
}

/// Points on a small integer grid: many coplanar, collinear and repeated.
fn grid_points(max_len: usize) -> impl Strategy<Value = Vec<Point3<f32>>> {
    prop::collection::vec(prop::array::uniform3(-2i8..=2), 4..max_len)
        .prop_map(|raw| raw.into_iter().map(|p| Point3::from(p.map(f32::from))).collect())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn random_hulls_are_the_brute_force(positions in points(28, 10.0)) {
        let cloud = PointCloud::new(positions);
        let hull = cloud.convex_hull().unwrap();
        assert_valid(&cloud, &hull);
        let wide: Vec<Point3<f64>> = cloud.positions().iter().map(|p| p.cast::<f64>()).collect();
        prop_assert_eq!(hull.vertex_indices().to_vec(), brute_force_vertices(&wide));
    }

    #[test]
    fn gridded_hulls_are_closed_and_contain_every_point(positions in grid_points(200)) {
        let cloud = PointCloud::new(positions);
        match cloud.convex_hull() {
            Ok(hull) => assert_valid(&cloud, &hull),
            Err(Error::Degenerate { .. }) => {
                let wide: Vec<Point3<f64>> = cloud.positions().iter().map(|p| p.cast::<f64>()).collect();
                let a = wide[0];
                let spans_volume = wide.iter().any(|&b| wide.iter().any(|&c| wide.iter().any(|&d| {
                    orient3d(coord(a), coord(b), coord(c), coord(d)) != 0.0
                })));
                prop_assert!(!spans_volume, "a hull with volume was called degenerate");
            }
            Err(other) => panic!("{other:?}"),
        }
    }

    #[test]
    fn far_from_origin_hulls_are_valid(positions in points(60, 1.0), offset in prop::array::uniform3(-1e5f32..1e5)) {
        let shifted: Vec<Point3<f32>> = positions
            .iter()
            .map(|p| Point3::new(p.x * 0.01 + offset[0], p.y * 0.01 + offset[1], p.z * 0.01 + offset[2]))
            .collect();
        let cloud = PointCloud::new(shifted);
        if let Ok(hull) = cloud.convex_hull() {
            assert_valid(&cloud, &hull);
        }
    }
}

#[test]
fn points_on_a_sphere_are_all_vertices() {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let n = 2_000;
    let positions: Vec<Point3<f32>> = (0..n)
        .map(|i| {
            let y = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - y * y).sqrt();
            let theta = golden * i as f64;
            Point3::new((r * theta.cos()) as f32, y as f32, (r * theta.sin()) as f32)
        })
        .collect();
    let cloud = PointCloud::new(positions);
    let hull = cloud.convex_hull().unwrap();
    assert_valid(&cloud, &hull);
    assert_eq!(hull.vertex_indices().len(), n);
    let sphere = 4.0 / 3.0 * std::f64::consts::PI;
    assert!(
        hull.volume() < sphere && hull.volume() > 0.99 * sphere,
        "{}",
        hull.volume()
    );
}

#[test]
fn a_cube_with_inner_face_and_edge_points_has_its_eight_corners() {
    let mut positions: Vec<Point3<f32>> = Vec::new();
    for x in 0..=4 {
        for y in 0..=4 {
            for z in 0..=4 {
                positions.push(Point3::new(x as f32, y as f32, z as f32));
            }
        }
    }
    positions.extend_from_slice(&positions.clone());
    let cloud = PointCloud::new(positions);
    let hull = cloud.convex_hull().unwrap();
    assert_valid(&cloud, &hull);
    assert!((hull.volume() - 64.0).abs() < 1e-12);
    assert!((hull.area() - 96.0).abs() < 1e-12);
    assert!(hull.contains([2.0, 2.0, 4.0]) && !hull.contains([2.0, 2.0, 4.000001]));
}

#[test]
fn scans_hulls_are_valid_and_the_same_for_any_thread_count() {
    for (name, cloud) in vitreous::synthetic::sample_scenes() {
        let hull = with_threads(1, || cloud.convex_hull().unwrap());
        assert_eq!(hull, with_threads(2, || cloud.convex_hull().unwrap()), "{name}");
        assert!(
            cloud.positions().iter().all(|p| hull.contains(p.cast::<f64>())),
            "{name}: a point is outside"
        );
    }
}

#[test]
fn large_clouds_set_aside_only_inner_points() {
    // Above the size at which the points certainly inside a sample's hull
    // are set aside before quickhull: the hull must still be exact, its
    // vertices those of the brute-force maximisers.
    let scenes = [
        ("tabletop", vitreous::synthetic::tabletop_cans(300_000, 7)),
        (
            "far-away tabletop",
            vitreous::synthetic::tabletop_cans(270_000, 8)
                .transformed(
                    &vitreous::AffineTransform::from_rows([
                        [1.0, 0.0, 0.0, 4.0e4],
                        [0.0, 1.0, 0.0, -2.5e4],
                        [0.0, 0.0, 1.0, 1.0e4],
                        [0.0, 0.0, 0.0, 1.0],
                    ])
                    .unwrap(),
                )
                .unwrap(),
        ),
    ];
    for (name, cloud) in scenes {
        let hull = with_threads(2, || cloud.convex_hull().unwrap());
        assert_eq!(hull, with_threads(1, || cloud.convex_hull().unwrap()), "{name}");
        assert_valid(&cloud, &hull);
    }
}

#[test]
fn degenerate_and_bad_clouds_are_errors() {
    let line: Vec<Point3<f32>> = (0..10)
        .map(|i| Point3::new(i as f32, 2.0 * i as f32, 0.5))
        .collect();
    let err = PointCloud::new(line).convex_hull().unwrap_err();
    assert!(err.to_string().contains("collinear"), "{err}");
    let same = PointCloud::new(vec![Point3::new(1.0, 2.0, 3.0); 5]);
    assert!(same.convex_hull().unwrap_err().to_string().contains("same point"));
    let three = PointCloud::new(vec![
        Point3::origin(),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
    ]);
    assert!(matches!(three.convex_hull(), Err(Error::Degenerate { .. })));
    assert!(matches!(
        PointCloud::default().convex_hull(),
        Err(Error::EmptyCloud { .. })
    ));
    let mut nan: Vec<Point3<f32>> = (0..5)
        .map(|i| Point3::new(i as f32, (i * i) as f32, (i * i * i) as f32))
        .collect();
    nan[3].y = f32::NAN;
    assert!(matches!(
        PointCloud::new(nan).convex_hull(),
        Err(Error::NonFinitePoint { index: 3, .. })
    ));
}
