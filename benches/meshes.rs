//! The mesh skills: sampling tori (1M uniform points from 100k triangles
//! and from 40k; 100k Poisson-disk points thinned from 500k on the 40k)
//! beside a plain serial uniform sampler, and the crop of the 1M-point tabletop by the padded
//! hull of a posed sphere mesh beside a plain serial loop over the hull's
//! face planes; screened Poisson reconstruction at depth 8 from 100k
//! oriented samples of a sphere, a torus, an open cap and the zoo's depth
//! camera, and from the shipped cans scan (the last three trimmed), beside
//! the unscreened solve of 2006 on the same grid; 100 antipodal grasps on
//! a can of 8,000 triangles, with contact patches and without.
//!
//! `cargo bench --bench meshes`

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vitreous::synthetic::Scene;
use vitreous::{
    AffineTransform, AntipodalSampling, IDENTITY, MeshSampling, MeshSamplingMethod, NormalEstimation,
    NormalOrientation, PointCloud, PoissonSurface, TriangleMesh,
};

/// Uniform points the plain way: running sums of the areas, one serial
/// stream, a binary search and the square-root warp per point.
fn plain_uniform(mesh: &TriangleMesh, count: usize) -> Vec<Point3<f32>> {
    let corners = |t: &[u32; 3]| t.map(|c| mesh.vertices()[c as usize].coords.cast::<f64>());
    let mut total = 0.0;
    let running: Vec<f64> = mesh
        .triangles()
        .iter()
        .map(|t| {
            let [a, b, c] = corners(t);
            total += (b - a).cross(&(c - a)).norm();
            total
        })
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    (0..count)
        .map(|_| {
            let target = rng.random::<f64>() * total;
            let t = running
                .partition_point(|&sum| sum <= target)
                .min(running.len() - 1);
            let [a, b, c] = corners(&mesh.triangles()[t]);
            let (r1, r2) = (rng.random::<f64>().sqrt(), rng.random::<f64>());
            Point3::from((a * (1.0 - r1) + b * (r1 * (1.0 - r2)) + c * (r1 * r2)).cast::<f32>())
        })
        .collect()
}

fn meshes(c: &mut Criterion) {
    let ring = TriangleMesh::torus(100.0, 30.0, 200, 100).unwrap();
    let fine_ring = TriangleMesh::torus(100.0, 30.0, 250, 200).unwrap();
    let mut group = c.benchmark_group("mesh_sampling");
    group.sample_size(10);
    group.throughput(Throughput::Elements(1_000_000));
    for (label, mesh) in [
        ("torus 40k triangles, 1M", &ring),
        ("torus 100k triangles, 1M", &fine_ring),
    ] {
        group.bench_function(BenchmarkId::new("uniform", label), |b| {
            b.iter(|| {
                mesh.sample_points(black_box(&MeshSampling::new(1_000_000)))
                    .unwrap()
            })
        });
        group.bench_function(BenchmarkId::new("reference: plain serial uniform", label), |b| {
            b.iter(|| plain_uniform(black_box(mesh), 1_000_000))
        });
    }
    group.throughput(Throughput::Elements(100_000));
    let poisson = MeshSampling::new(100_000)
        .sampling_method(MeshSamplingMethod::PoissonDisk)
        .initial_sampling_factor(5);
    group.bench_function(BenchmarkId::new("poisson disk", "torus 100k of 500k"), |b| {
        b.iter(|| ring.sample_points(black_box(&poisson)).unwrap())
    });
    group.finish();

    let scene = vitreous::synthetic::tabletop_cans(1_000_000, 2);
    let centre = scene.centroid().unwrap();
    let mut pose = IDENTITY;
    (0..3).for_each(|axis| pose[axis][3] = centre[axis]);
    let hull = TriangleMesh::sphere(150.0, 20)
        .unwrap()
        .convex_hull(&AffineTransform::from_rows(pose).unwrap())
        .unwrap();
    let planes: Vec<(Vector3<f64>, f64)> = hull
        .face_normals()
        .into_iter()
        .zip(hull.triangles())
        .map(|(n, t)| (n, n.dot(&hull.vertices()[t[0] as usize].coords) + 5.0))
        .collect();
    let mut group = c.benchmark_group("mesh_hull_crop");
    group.sample_size(10);
    group.throughput(Throughput::Elements(scene.len() as u64));
    group.bench_function(BenchmarkId::new("filter_by_hulls", "tabletop 1M"), |b| {
        b.iter(|| {
            scene
                .filter_by_hulls(black_box(std::slice::from_ref(&hull)), false, 5.0, 1e-9)
                .unwrap()
        })
    });
    group.bench_function(
        BenchmarkId::new("reference: plain serial plane loop", "tabletop 1M"),
        |b| {
            b.iter(|| {
                scene
                    .positions()
                    .iter()
                    .filter(|p| {
                        let at = p.coords.cast::<f64>();
                        !planes.iter().all(|(n, reach)| n.dot(&at) <= *reach)
                    })
                    .count()
            })
        },
    );
    group.finish();
}

/// The oriented samples of the scene: 100k of a unit sphere, a torus of
/// radii 1 and 0.35, or the sphere's upper half (an open scan); 100k of the
/// zoo's depth camera (with its flying pixels and their random normals);
/// or the shipped cans scan (60k) with normals from 30 neighbours signed
/// along a spanning tree, as the example does.
fn poisson_scene(name: &str) -> PointCloud {
    let sampling = MeshSampling::new(100_000).seed(3);
    match name {
        "depth camera" => Scene::DepthCamera.generate(100_000, 1),
        "cans scan" => {
            let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/can_vertical_3_downsampled.ply");
            let consistent = NormalOrientation::ConsistentTangentPlane { neighbors: 10 };
            vitreous::io::load_point_cloud(path)
                .unwrap()
                .estimate_normals(&NormalEstimation::new().orientation(consistent))
                .unwrap()
        }
        "sphere" => TriangleMesh::sphere(1.0, 400)
            .unwrap()
            .sample_points(&sampling)
            .unwrap(),
        "torus" => TriangleMesh::torus(1.0, 0.35, 400, 200)
            .unwrap()
            .sample_points(&sampling)
            .unwrap(),
        _ => {
            let whole = TriangleMesh::sphere(1.0, 400)
                .unwrap()
                .sample_points(&MeshSampling::new(200_000).seed(3))
                .unwrap();
            let upper: Vec<usize> = (0..whole.len())
                .filter(|&i| whole.positions()[i].z > 0.0)
                .collect();
            whole.select(&upper).unwrap()
        }
    }
}

fn poisson(c: &mut Criterion) {
    let mut group = c.benchmark_group("mesh_poisson");
    group.sample_size(10);
    for name in ["sphere", "torus", "open cap", "depth camera", "cans scan"] {
        let cloud = poisson_scene(name);
        let trim = if matches!(name, "sphere" | "torus") {
            0.0
        } else {
            0.1
        };
        let params = PoissonSurface::new().density_trim(trim);
        group.throughput(Throughput::Elements(cloud.len() as u64));
        group.bench_function(BenchmarkId::new("depth 8", name), |b| {
            b.iter(|| cloud.poisson_surface(black_box(&params)).unwrap())
        });
        let unscreened = params.clone().point_weight(0.0);
        group.bench_function(BenchmarkId::new("reference: unscreened depth 8", name), |b| {
            b.iter(|| cloud.poisson_surface(black_box(&unscreened)).unwrap())
        });
    }
    group.finish();
}

fn grasps(c: &mut Criterion) {
    let can = TriangleMesh::cylinder(0.015, 0.1, 200, 20, true).unwrap();
    let pose = AffineTransform::identity();
    let mut group = c.benchmark_group("mesh_grasps");
    group.sample_size(10);
    group.throughput(Throughput::Elements(100));
    let plain = AntipodalSampling::new(100).max_sample_retries(10_000);
    group.bench_function(BenchmarkId::new("antipodal", "can 8k triangles"), |b| {
        b.iter(|| can.antipodal_grasps(&pose, black_box(&plain)).unwrap())
    });
    let patched = plain.clone().normal_patch_size(0.005);
    group.bench_function(
        BenchmarkId::new("antipodal, 5 mm patches", "can 8k triangles"),
        |b| b.iter(|| can.antipodal_grasps(&pose, black_box(&patched)).unwrap()),
    );
    group.finish();
}

criterion_group!(benches, meshes, poisson, grasps);
criterion_main!(benches);
