//! Points sampled on meshes: on the surface, spread by area, the same bytes
//! for any thread count, Poisson-disk sets farther apart than uniform ones,
//! and the SDK's checks.

use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use vitreous::{
    Error, IDENTITY, MeshSampling, MeshSamplingMethod, NeighborIndex, PointCloud, QuerySelf, TriangleMesh,
    convert_mesh_to_point_cloud,
};

/// The smallest distance between two points of `cloud`.
fn closest_pair(cloud: &PointCloud) -> f64 {
    let index = NeighborIndex::new(cloud).unwrap();
    let nearest = index.k_nearest_of_each(1, QuerySelf::Excluded).unwrap();
    (0..cloud.len())
        .map(|point| f64::from(nearest.of(point)[0].squared_distance).sqrt())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn uniform_points_lie_on_the_surface_spread_by_area() {
    // A box 1 x 2 x 4: its faces' areas are 2, 4 and 8 (twice each), 28 in all.
    let slab = TriangleMesh::cuboid(1.0, 2.0, 4.0).unwrap();
    let points = slab.sample_points(&MeshSampling::new(200_000).seed(3)).unwrap();
    let mut on_axis = [0usize; 3];
    for (point, normal) in points.positions().iter().zip(points.normals().unwrap()) {
        let half = [0.5f32, 1.0, 2.0];
        let face = (0..3)
            .find(|&axis| (point[axis].abs() - half[axis]).abs() < 1e-6)
            .expect("on a face");
        assert!((0..3).all(|axis| point[axis].abs() <= half[axis] + 1e-6));
        assert_eq!(normal[face].abs(), 1.0, "the face's normal");
        on_axis[face] += 1;
    }
    // x faces: 2 x 4 each (16 of 28), y: 1 x 4 (8), z: 1 x 2 (4).
    for (count, share) in on_axis.iter().zip([16.0 / 28.0, 8.0 / 28.0, 4.0 / 28.0]) {
        assert!((*count as f64 / 200_000.0 - share).abs() < 0.005, "{on_axis:?}");
    }
}

#[test]
fn samples_are_the_same_bytes_for_any_thread_count() {
    let mut ring = vitreous::create_torus_mesh(IDENTITY, 2.0, 0.5, 40, 20, true).unwrap();
    ring.compute_vertex_normals();
    let sample = |threads: usize, method: MeshSamplingMethod| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            ring.sample_points(&MeshSampling::new(150_000).sampling_method(method).seed(11))
                .unwrap()
        })
    };
    assert_eq!(
        sample(1, MeshSamplingMethod::Uniform),
        sample(2, MeshSamplingMethod::Uniform)
    );
    let poisson = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            ring.sample_points(
                &MeshSampling::new(20_000)
                    .sampling_method(MeshSamplingMethod::PoissonDisk)
                    .initial_sampling_factor(4),
            )
            .unwrap()
        })
    };
    assert_eq!(poisson(1), poisson(2));
}

#[test]
fn poisson_disk_points_keep_their_distance() {
    let ball = TriangleMesh::sphere(1.0, 40).unwrap();
    let uniform = ball.sample_points(&MeshSampling::new(2_000)).unwrap();
    let even = ball
        .sample_points(&MeshSampling::new(2_000).sampling_method(MeshSamplingMethod::PoissonDisk))
        .unwrap();
    assert_eq!(even.len(), 2_000);
    // Points of an ideal disk packing of 2000 on the unit sphere are about
    // sqrt(4 pi / (2 sqrt 3 * 2000)) = 0.043 apart; uniform ones come far closer.
    let (close, apart) = (closest_pair(&uniform), closest_pair(&even));
    assert!(
        apart > 0.02 && apart > 5.0 * close,
        "uniform {close}, poisson {apart}"
    );
}

#[test]
fn normals_follow_the_vertex_normals_or_the_triangles() {
    let mut ball = TriangleMesh::sphere(1.0, 12).unwrap();
    ball.compute_vertex_normals();
    let smooth = ball.sample_points(&MeshSampling::new(5_000)).unwrap();
    let flat = ball
        .sample_points(&MeshSampling::new(5_000).use_triangle_normal(true))
        .unwrap();
    let faces = ball.face_normals();
    // Interpolated normals point away from the centre, close to the radius.
    for (point, normal) in smooth.positions().iter().zip(smooth.normals().unwrap()) {
        assert!(normal.dot(&point.coords.normalize()) > 0.99);
    }
    // Flat normals are those of some face.
    for normal in flat.normals().unwrap() {
        assert!(faces.iter().any(|face| (face - normal).norm() < 1e-6));
    }
}

#[test]
fn colours_are_interpolated_from_the_vertices() {
    let vertices = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
    ];
    let colors = Some(vec![[0, 0, 0], [200, 0, 0], [0, 100, 0]]);
    let triangle = TriangleMesh::from_parts(vertices, vec![[0, 1, 2]], None, colors).unwrap();
    let points = triangle.sample_points(&MeshSampling::new(1_000)).unwrap();
    for (point, color) in points.positions().iter().zip(points.colors().unwrap()) {
        assert!((f32::from(color[0]) - 200.0 * point.x).abs() <= 0.51);
        assert!((f32::from(color[1]) - 100.0 * point.y).abs() <= 0.51);
        assert_eq!(color[2], 0);
    }
    assert!(points.normals().unwrap().iter().all(|n| *n == Vector3::z()));
}

#[test]
fn bad_parameters_are_refused_by_name() {
    let ball = TriangleMesh::sphere(1.0, 12).unwrap();
    let named = |result: vitreous::Result<PointCloud>| match result {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        named(convert_mesh_to_point_cloud(&ball, 0, "uniform", 1, None, false)),
        "num_points"
    );
    assert_eq!(
        named(convert_mesh_to_point_cloud(&ball, 10, "random", 1, None, false)),
        "sampling_method"
    );
    assert_eq!(
        named(convert_mesh_to_point_cloud(&ball, 10, "uniform", 0, None, false)),
        "initial_sampling_factor"
    );
    assert_eq!(
        named(convert_mesh_to_point_cloud(
            &ball,
            10,
            "poisson_disk",
            1,
            None,
            false
        )),
        "initial_sampling_factor"
    );
    let few = PointCloud::new(vec![Point3::origin(); 5]);
    assert_eq!(
        named(convert_mesh_to_point_cloud(
            &ball,
            10,
            "poisson_disk",
            2,
            Some(&few),
            false
        )),
        "initial_point_cloud"
    );
    assert_eq!(
        named(convert_mesh_to_point_cloud(
            &TriangleMesh::default(),
            10,
            "uniform",
            1,
            None,
            false
        )),
        "mesh"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Every uniform sample lies on one of the mesh's triangles (within
    /// f32 rounding), on random posed tori.
    #[test]
    fn uniform_samples_lie_on_some_triangle(
        seed in any::<u64>(),
        radii in (1.0f64..5.0, 0.1f64..0.9),
        shift in prop::array::uniform3(-1e3f64..1e3),
    ) {
        let mut rows = IDENTITY;
        (0..3).for_each(|axis| rows[axis][3] = shift[axis]);
        let ring = vitreous::create_torus_mesh(rows, radii.0, radii.0 * radii.1, 12, 8, false).unwrap();
        let points = ring.sample_points(&MeshSampling::new(300).seed(seed)).unwrap();
        for point in points.positions() {
            let p = point.coords.cast::<f64>();
            let on_some = ring.triangles().iter().any(|&[a, b, c]| {
                let [a, b, c] = [a, b, c].map(|v| ring.vertices()[v as usize].coords.cast::<f64>());
                let normal = (b - a).cross(&(c - a));
                let area = normal.norm();
                let off_plane = (p - a).dot(&normal) / area;
                let sub = |x: Vector3<f64>, y: Vector3<f64>| (x - p).cross(&(y - p)).norm();
                let inside = (sub(a, b) + sub(b, c) + sub(c, a)) <= area * (1.0 + 1e-4) + 1e-9;
                off_plane.abs() < 1e-3 && inside
            });
            prop_assert!(on_some);
        }
    }
}
