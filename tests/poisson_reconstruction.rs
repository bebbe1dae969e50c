//! Screened Poisson reconstruction: closed, outward and of the right genus
//! on a sampled sphere and torus, within a cell of the true surface and
//! covering it, the invented lid of an open scan trimmed, the same bytes
//! on any thread count, bad parameters refused by name.

use std::f64::consts::PI;

use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use vitreous::{Error, MeshSampling, PointCloud, PoissonSurface, TriangleMesh};

/// `count` points spread evenly over the unit sphere (a Fibonacci lattice)
/// moved to `centre` and scaled by `radius`, with outward normals.
fn sphere_samples(count: usize, centre: [f64; 3], radius: f64) -> PointCloud {
    let golden = PI * (3.0 - 5f64.sqrt());
    let (positions, normals): (Vec<_>, Vec<_>) = (0..count)
        .map(|i| {
            let y = 1.0 - 2.0 * (i as f64 + 0.5) / count as f64;
            let ring = (1.0 - y * y).sqrt();
            let angle = golden * i as f64;
            let normal = Vector3::new(ring * angle.cos(), y, ring * angle.sin());
            let position = Point3::from(centre) + normal * radius;
            (position.cast::<f32>(), normal.cast::<f32>())
        })
        .unzip();
    PointCloud::new(positions).with_normals(normals).unwrap()
}

/// The cell side of a reconstruction of `cloud` at `depth` with the default
/// scale (the cube is the longest side of the box times 1.05, or more).
fn cell(extent: f64, depth: u32) -> f64 {
    let cells = f64::from(1u32 << depth);
    extent * 1.05f64.max(cells / (cells - 6.0)) / cells
}

/// The largest distance from the mesh's vertices to the sphere.
fn farthest_from_sphere(mesh: &TriangleMesh, centre: [f64; 3], radius: f64) -> f64 {
    mesh.vertices()
        .iter()
        .map(|v| ((v.cast::<f64>() - Point3::from(centre)).norm() - radius).abs())
        .fold(0.0, f64::max)
}

/// Vertices minus edges plus faces.
fn euler_characteristic(mesh: &TriangleMesh) -> i64 {
    let mut edges: Vec<(u32, u32)> = mesh
        .triangles()
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .map(|(a, b)| (a.min(b), a.max(b)))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    mesh.len() as i64 - edges.len() as i64 + mesh.triangle_count() as i64
}

#[test]
fn a_sampled_sphere_gives_a_closed_outward_sphere_within_a_cell() {
    let samples = sphere_samples(30_000, [0.0; 3], 1.0);
    let depth = 6;
    let mesh = samples
        .poisson_surface(&PoissonSurface::new().octree_depth(depth))
        .unwrap();
    assert!(mesh.is_watertight() && mesh.is_orientable());
    assert_eq!(euler_characteristic(&mesh), 2, "a sphere's genus is 0");
    let volume = mesh.volume().unwrap();
    assert!((volume / (4.0 / 3.0 * PI) - 1.0).abs() < 0.01, "volume {volume}");
    let h = cell(2.0, depth);
    assert!(farthest_from_sphere(&mesh, [0.0; 3], 1.0) < 0.5 * h);
    let normals = mesh.vertex_normals().unwrap();
    assert!(
        mesh.vertices()
            .iter()
            .zip(normals)
            .all(|(v, n)| v.coords.dot(n) > 0.0),
        "vertex normals point outward"
    );
}

#[test]
fn a_sampled_torus_gives_a_closed_torus_that_covers_it() {
    let ring = TriangleMesh::torus(1.0, 0.35, 120, 60).unwrap();
    let samples = ring.sample_points(&MeshSampling::new(60_000)).unwrap();
    let depth = 7;
    let mesh = samples
        .poisson_surface(&PoissonSurface::new().octree_depth(depth))
        .unwrap();
    assert!(mesh.is_watertight() && mesh.is_orientable());
    assert_eq!(euler_characteristic(&mesh), 0, "a torus's genus is 1");
    let distance_to_torus = |p: Point3<f64>| ((p.x.hypot(p.y) - 1.0).hypot(p.z) - 0.35).abs();
    let h = cell(2.7, depth);
    let farthest = mesh
        .vertices()
        .iter()
        .map(|v| distance_to_torus(v.cast::<f64>()))
        .fold(0.0, f64::max);
    assert!(farthest < 0.5 * h, "{farthest} against a cell of {h}");
    let volume = mesh.volume().unwrap();
    let exact = 2.0 * PI * PI * 0.35 * 0.35;
    assert!(
        (volume / exact - 1.0).abs() < 0.01,
        "volume {volume} against {exact}"
    );
}

#[test]
fn an_open_scan_keeps_its_invented_lid_unless_trimmed() {
    let whole = sphere_samples(40_000, [0.0; 3], 1.0);
    let upper: Vec<usize> = (0..whole.len())
        .filter(|&i| whole.positions()[i].y > 0.0)
        .collect();
    let cap = whole.select(&upper).unwrap();
    // Trimming reaches six cells from the samples.
    let reach = 6.5 * cell(2.0, 6) as f32;
    let far_from_samples = |mesh: &TriangleMesh| {
        mesh.vertices()
            .iter()
            .filter(|v| cap.positions().iter().all(|p| (*p - **v).norm() > reach))
            .count()
    };
    let params = PoissonSurface::new().octree_depth(6);
    let closed = cap.poisson_surface(&params).unwrap();
    assert!(closed.is_watertight());
    assert!(far_from_samples(&closed) > 100, "the solve closes the cap");
    let trimmed = cap.poisson_surface(&params.density_trim(0.1)).unwrap();
    assert_eq!(far_from_samples(&trimmed), 0);
    assert!(trimmed.len() < closed.len());
    let mut used = vec![false; trimmed.len()];
    trimmed
        .triangles()
        .iter()
        .flatten()
        .for_each(|&v| used[v as usize] = true);
    assert!(used.iter().all(|&u| u), "no vertex is left without a triangle");
    assert_eq!(
        trimmed,
        vitreous::reconstruct_mesh_using_poisson(&cap, 6, 0, 1.05).unwrap(),
        "the SDK's skill trims at its documented ratio"
    );
}

#[test]
fn reconstructions_are_the_same_bytes_for_any_thread_count() {
    let samples = sphere_samples(20_000, [3.0, -1.0, 2.0], 0.5);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            samples
                .poisson_surface(&PoissonSurface::new().octree_depth(7))
                .unwrap()
        })
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn bad_parameters_and_clouds_are_refused_by_name() {
    let samples = sphere_samples(2_000, [0.0; 3], 1.0);
    let named = |params: PoissonSurface, cloud: &PointCloud| match cloud.poisson_surface(&params) {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    let base = PoissonSurface::new().octree_depth(4);
    assert_eq!(named(base.clone().octree_depth(2), &samples), "octree_depth");
    assert_eq!(named(base.clone().octree_depth(9), &samples), "octree_depth");
    assert_eq!(named(base.clone().scale_factor(0.0), &samples), "scale_factor");
    assert_eq!(
        named(base.clone().scale_factor(f64::NAN), &samples),
        "scale_factor"
    );
    assert_eq!(named(base.clone().octree_width(2.0), &samples), "octree_width");
    assert_eq!(named(base.clone().octree_width(-1.0), &samples), "octree_width");
    assert_eq!(named(base.clone().point_weight(-1.0), &samples), "point_weight");
    assert_eq!(named(base.clone().density_trim(1.5), &samples), "density_trim");
    let bare = PointCloud::new(samples.positions().to_vec());
    assert_eq!(named(base.clone(), &bare), "point_cloud");
    assert!(samples.poisson_surface(&base.clone().octree_width(4.0)).is_ok());
    let empty = PointCloud::new(vec![]).with_normals(vec![]).unwrap();
    assert!(matches!(
        empty.poisson_surface(&base),
        Err(Error::EmptyCloud { .. })
    ));
    let single = PointCloud::new(vec![Point3::origin(); 3])
        .with_normals(vec![Vector3::z(); 3])
        .unwrap();
    assert!(matches!(
        single.poisson_surface(&base),
        Err(Error::Degenerate { .. })
    ));
    let nan = PointCloud::new(vec![Point3::new(f32::NAN, 0.0, 0.0), Point3::origin()])
        .with_normals(vec![Vector3::z(); 2])
        .unwrap();
    assert!(matches!(
        nan.poisson_surface(&base),
        Err(Error::NonFinitePoint { index: 0, .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// Anywhere and at any size, the surface stays within half a cell of
    /// the sphere its samples lie on.
    #[test]
    fn spheres_anywhere_are_reconstructed_within_half_a_cell(
        centre in prop::array::uniform3(-1.0e4..1.0e4f64),
        radius in 0.01..100.0f64,
    ) {
        let samples = sphere_samples(6_000, centre, radius);
        let mesh = samples.poisson_surface(&PoissonSurface::new().octree_depth(5)).unwrap();
        prop_assert!(mesh.is_watertight());
        let h = cell(2.0 * radius, 5);
        prop_assert!(farthest_from_sphere(&mesh, centre, radius) < 0.5 * h + 1e-6 * centre.iter().map(|c| c.abs()).fold(0.0, f64::max));
    }
}
