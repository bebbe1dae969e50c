//! The mesh skills: sampling a torus of 40k triangles (1M uniform points;
//! 100k Poisson-disk points thinned from 500k) beside a plain serial
//! uniform sampler, and the crop of the 1M-point tabletop by the padded
//! hull of a posed sphere mesh beside a plain serial loop over the hull's
//! face planes.
//!
//! `cargo bench --bench meshes`

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vitreous::{AffineTransform, IDENTITY, MeshSampling, MeshSamplingMethod, TriangleMesh};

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
    let mut group = c.benchmark_group("mesh_sampling");
    group.sample_size(10);
    group.throughput(Throughput::Elements(1_000_000));
    group.bench_function(BenchmarkId::new("uniform", "torus 1M"), |b| {
        b.iter(|| {
            ring.sample_points(black_box(&MeshSampling::new(1_000_000)))
                .unwrap()
        })
    });
    group.bench_function(
        BenchmarkId::new("reference: plain serial uniform", "torus 1M"),
        |b| b.iter(|| plain_uniform(black_box(&ring), 1_000_000)),
    );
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

criterion_group!(benches, meshes);
criterion_main!(benches);
