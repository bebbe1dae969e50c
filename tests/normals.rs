//! Normal estimation against an f64 brute-force PCA (nalgebra's iterative
//! solver on each neighbourhood), on planes, spheres and random clouds; the
//! orientations; the undetermined points; errors and thread-count
//! determinism.

mod common;

use common::with_threads;
use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};
use proptest::prelude::*;
use vitreous::{Error, NeighborIndex, NormalEstimation, NormalOrientation, PointCloud, QuerySelf};

/// The smallest eigenvector (unit), the eigen gap relative to the largest
/// eigenvalue, and the surface variation of `points`, by nalgebra in f64.
fn brute_force_pca(points: &[Point3<f32>]) -> (Vector3<f64>, f64, f64) {
    let wide: Vec<Vector3<f64>> = points.iter().map(|p| p.coords.cast::<f64>()).collect();
    let mean = wide.iter().sum::<Vector3<f64>>() / wide.len() as f64;
    let covariance = wide
        .iter()
        .map(|p| (p - mean) * (p - mean).transpose())
        .sum::<Matrix3<f64>>();
    let eigen = SymmetricEigen::new(covariance);
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
    let values = order.map(|i| eigen.eigenvalues[i]);
    let normal = eigen.eigenvectors.column(order[0]).into_owned();
    (
        normal,
        (values[1] - values[0]) / values[2],
        values[0] / values.iter().sum::<f64>(),
    )
}

/// The angle between two lines, robust near zero (unlike `acos` of a dot).
fn line_angle(a: Vector3<f64>, b: Vector3<f64>) -> f64 {
    a.cross(&b).norm().atan2(a.dot(&b).abs())
}

fn random_cloud(max_len: usize) -> impl Strategy<Value = Vec<Point3<f32>>> {
    prop::collection::vec(prop::array::uniform3(-10.0f32..10.0), 8..max_len)
        .prop_map(|points| points.into_iter().map(Point3::from).collect())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn normals_are_the_brute_force_pca(
        positions in random_cloud(200),
        k in 3usize..20,
        flatten in 0.0f32..1.0,
    ) {
        // Squash the cloud towards a tilted plane, so that neighbourhoods
        // range from round (ill-defined normals) to flat.
        let positions: Vec<Point3<f32>> = positions
            .iter()
            .map(|p| Point3::new(p.x, p.y, p.z * flatten + 0.3 * p.x - 0.2 * p.y))
            .collect();
        let cloud = PointCloud::new(positions.clone());
        let k = k.min(cloud.len());
        let estimates = cloud.normal_estimates(&NormalEstimation::new().max_neighbors(k)).unwrap();
        let lists = NeighborIndex::new(&cloud).unwrap().k_nearest_of_each(k, QuerySelf::Included).unwrap();
        for i in 0..cloud.len() {
            let neighbours: Vec<Point3<f32>> = lists.of(i).iter().map(|n| positions[n.index as usize]).collect();
            let (expected, gap, variation) = brute_force_pca(&neighbours);
            let normal = estimates.normals()[i].cast::<f64>();
            if gap > 1e-6 {
                let angle = line_angle(normal, expected);
                prop_assert!(angle < 1e-4, "point {i}: {angle} rad off (gap {gap})");
                prop_assert!((f64::from(estimates.curvatures()[i]) - variation).abs() < 1e-6);
            }
            // Default orientation: towards the origin.
            prop_assert!(normal.dot(&-positions[i].coords.cast::<f64>()) >= 0.0);
        }
    }

    #[test]
    fn hybrid_neighbourhoods_are_within_the_radius(
        positions in random_cloud(150),
        radius in 1.0f64..8.0,
    ) {
        let cloud = PointCloud::new(positions.clone());
        let estimation = NormalEstimation::new().max_neighbors(12).search_radius(Some(radius));
        let estimates = cloud.normal_estimates(&estimation).unwrap();
        let lists = NeighborIndex::new(&cloud).unwrap()
            .within_radius_of_each(radius, Some(12), QuerySelf::Included).unwrap();
        let mut undetermined = 0;
        for i in 0..cloud.len() {
            let neighbours: Vec<Point3<f32>> = lists.of(i).iter().map(|n| positions[n.index as usize]).collect();
            if neighbours.len() < 3 {
                undetermined += 1;
                prop_assert_eq!(estimates.normals()[i], Vector3::zeros());
                continue;
            }
            let (expected, gap, _) = brute_force_pca(&neighbours);
            if gap > 1e-6 {
                let normal = estimates.normals()[i].cast::<f64>();
                prop_assert!(line_angle(normal, expected) < 1e-4);
            }
        }
        prop_assert_eq!(estimates.undetermined(), undetermined);
    }
}

/// Points on a sphere of `radius` about `centre`, a Fibonacci lattice.
fn sphere(count: usize, centre: Point3<f64>, radius: f64) -> PointCloud {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    PointCloud::new(
        (0..count)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / count as f64;
                let ring = (1.0 - z * z).sqrt();
                let angle = golden * i as f64;
                (centre + Vector3::new(ring * angle.cos(), ring * angle.sin(), z) * radius).cast::<f32>()
            })
            .collect(),
    )
}

#[test]
fn a_tilted_plane_far_from_the_origin_has_its_normal() {
    // Coordinates near 1e4 keep about three decimals in f32: the
    // neighbourhoods are centred in f64, so the normals are still the
    // brute force's on the rounded points, and near the true plane's.
    let unit = Vector3::new(0.3, -0.2, 1.0).normalize();
    let positions: Vec<Point3<f32>> = (0..2_500)
        .map(|i| {
            let (x, y) = (f64::from(i % 50) * 0.05, f64::from(i / 50) * 0.05);
            Point3::new(1e4 + x, -2e4 + y, 5e3 + (-0.3 * x + 0.2 * y)).cast::<f32>()
        })
        .collect();
    let cloud = PointCloud::new(positions.clone());
    let sensor = NormalOrientation::TowardsViewpoint(Point3::new(1e4, -2e4, 6e3));
    let estimates = cloud
        .normal_estimates(&NormalEstimation::new().orientation(sensor))
        .unwrap();
    let lists = NeighborIndex::new(&cloud)
        .unwrap()
        .k_nearest_of_each(30, QuerySelf::Included)
        .unwrap();
    for (i, normal) in estimates.normals().iter().enumerate() {
        let neighbours: Vec<Point3<f32>> = lists.of(i).iter().map(|n| positions[n.index as usize]).collect();
        let (expected, _, _) = brute_force_pca(&neighbours);
        let normal = normal.cast::<f64>();
        assert!(line_angle(normal, expected) < 1e-4, "point {i}");
        assert!(normal.dot(&unit) > 0.99, "point {i}: {normal}");
    }
}

#[test]
fn sphere_normals_face_the_viewpoint_and_agree_when_consistent() {
    let centre = Point3::new(2.0, -1.0, 0.5);
    let cloud = sphere(4_000, centre, 1.5);
    let inward = NormalOrientation::TowardsViewpoint(centre);
    let estimates = cloud
        .normal_estimates(&NormalEstimation::new().orientation(inward))
        .unwrap();
    for (normal, point) in estimates.normals().iter().zip(cloud.positions()) {
        let radial = (point.cast::<f64>() - centre).normalize();
        assert!(normal.cast::<f64>().dot(&radial) < -0.999);
    }
    let consistent = NormalOrientation::ConsistentTangentPlane { neighbors: 8 };
    let estimates = cloud
        .normal_estimates(&NormalEstimation::new().orientation(consistent))
        .unwrap();
    // The top of the sphere starts the walk facing +z: outward everywhere.
    for (normal, point) in estimates.normals().iter().zip(cloud.positions()) {
        let radial = (point.cast::<f64>() - centre).normalize();
        assert!(normal.cast::<f64>().dot(&radial) > 0.999, "{point}");
    }
}

#[test]
fn consistent_orientation_follows_a_folded_sheet() {
    // A sheet folded over a cylinder's half: no single viewpoint sees every
    // normal from its side, the walk along the surface does.
    let positions: Vec<Point3<f32>> = (0..60)
        .flat_map(|a| (0..40).map(move |h| (a, h)))
        .map(|(a, h)| {
            let angle = std::f64::consts::PI * f64::from(a) / 59.0;
            Point3::new(angle.cos(), f64::from(h) * 0.05, angle.sin()).cast::<f32>()
        })
        .collect();
    let cloud = PointCloud::new(positions);
    let consistent = NormalOrientation::ConsistentTangentPlane { neighbors: 6 };
    let estimates = cloud
        .normal_estimates(&NormalEstimation::new().orientation(consistent))
        .unwrap();
    for (normal, point) in estimates.normals().iter().zip(cloud.positions()) {
        let outward = Vector3::new(f64::from(point.x), 0.0, f64::from(point.z)).normalize();
        assert!(normal.cast::<f64>().dot(&outward) > 0.99, "{point}: {normal}");
    }
}

#[test]
fn lines_and_isolated_points_have_no_normal() {
    let mut positions: Vec<Point3<f32>> = (0..20).map(|i| Point3::new(i as f32 * 0.1, 0.0, 0.0)).collect();
    positions.push(Point3::new(100.0, 100.0, 100.0));
    let cloud = PointCloud::new(positions);
    let estimation = NormalEstimation::new().max_neighbors(5).search_radius(Some(1.0));
    let estimates = cloud.normal_estimates(&estimation).unwrap();
    assert_eq!(estimates.undetermined(), 21);
    assert!(estimates.normals().iter().all(|n| *n == Vector3::zeros()));
    assert!(estimates.curvatures().iter().all(|&c| c == 0.0));
}

#[test]
fn estimate_normals_keeps_positions_and_colours() {
    let scene = vitreous::synthetic::tabletop_cans(3_000, 2);
    let with_normals = scene.estimate_normals(&NormalEstimation::new()).unwrap();
    assert_eq!(with_normals.positions(), scene.positions());
    assert_eq!(with_normals.colors(), scene.colors());
    let normals = with_normals.normals().unwrap();
    assert!(normals.iter().all(|n| (n.norm() - 1.0).abs() < 1e-6));
}

#[test]
fn the_same_bytes_for_any_thread_count() {
    let scene = vitreous::synthetic::tabletop_cans(50_000, 4);
    for orientation in [
        NormalOrientation::TowardsViewpoint(Point3::origin()),
        NormalOrientation::ConsistentTangentPlane { neighbors: 10 },
    ] {
        let estimation = NormalEstimation::new().orientation(orientation);
        let one = with_threads(1, || scene.normal_estimates(&estimation).unwrap());
        let two = with_threads(2, || scene.normal_estimates(&estimation).unwrap());
        assert_eq!(one, two, "{orientation:?}");
    }
}

#[test]
fn bad_parameters_name_themselves() {
    let scene = vitreous::synthetic::tabletop_cans(500, 1);
    let name = |estimation: NormalEstimation| match scene.normal_estimates(&estimation) {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("expected an error, got {other:?}"),
    };
    assert_eq!(name(NormalEstimation::new().max_neighbors(2)), "max_neighbors");
    assert_eq!(
        name(NormalEstimation::new().search_radius(Some(0.0))),
        "search_radius"
    );
    assert_eq!(
        name(NormalEstimation::new().search_radius(Some(f64::NAN))),
        "search_radius"
    );
    let nowhere = NormalOrientation::TowardsViewpoint(Point3::new(f64::NAN, 0.0, 0.0));
    assert_eq!(name(NormalEstimation::new().orientation(nowhere)), "orientation");
    let no_graph = NormalOrientation::ConsistentTangentPlane { neighbors: 0 };
    assert_eq!(name(NormalEstimation::new().orientation(no_graph)), "orientation");
    assert!(matches!(
        PointCloud::default().normal_estimates(&NormalEstimation::new()),
        Err(Error::EmptyCloud { .. })
    ));
}
