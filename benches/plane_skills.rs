//! Plane skills at 100k and 1M points (10M for projection and the proximity
//! filter), each beside a plain serial loop measured in the same run as the
//! reference. `VITREOUS_BENCH_PLY=<file>` adds a run on a real file.
//!
//! `cargo bench --bench plane_skills`

use std::hint::black_box;

mod common;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Point3;
use vitreous::{Plane, synthetic};

/// The reference filter: a plain serial loop pushing kept points.
fn reference_filter(positions: &[Point3<f32>], coefficients: [f64; 4], threshold: f64) -> Vec<Point3<f32>> {
    let [a, b, c, d] = coefficients;
    let mut kept = Vec::new();
    for p in positions {
        let t = a * f64::from(p.x) + b * f64::from(p.y) + c * f64::from(p.z) + d;
        if t.abs() <= threshold {
            kept.push(*p);
        }
    }
    kept
}

fn projection(c: &mut Criterion) {
    let plane = Plane::from_coefficients(synthetic::TABLE_PLANE).unwrap();
    let coefficients = plane.coefficients();
    let mut group = c.benchmark_group("projection");
    for (label, cloud) in common::clouds(&[100_000, 1_000_000, 10_000_000], 1, true) {
        group.throughput(Throughput::Elements(cloud.len() as u64));
        group.sample_size(if cloud.len() >= 10_000_000 { 10 } else { 50 });
        group.bench_with_input(
            BenchmarkId::new("project_onto_plane", &label),
            &cloud,
            |b, cloud| b.iter(|| cloud.project_onto_plane(black_box(&plane), None).unwrap()),
        );
        group.bench_with_input(
            BenchmarkId::new("into_projected_onto_plane (reused buffer)", &label),
            &cloud,
            |b, cloud| {
                b.iter_batched(
                    || cloud.clone(),
                    |owned| owned.into_projected_onto_plane(black_box(&plane), None).unwrap(),
                    criterion::BatchSize::LargeInput,
                )
            },
        );
        group.bench_with_input(
            BenchmarkId::new("reference serial loop", &label),
            &cloud,
            |b, cloud| {
                b.iter(|| common::references::project_serially(black_box(cloud.positions()), coefficients))
            },
        );
    }
    group.finish();
}

fn proximity_filter(c: &mut Criterion) {
    let plane = Plane::from_coefficients(synthetic::TABLE_PLANE).unwrap();
    let coefficients = plane.coefficients();
    let mut group = c.benchmark_group("plane_proximity_filter");
    for (label, cloud) in common::clouds(&[100_000, 1_000_000, 10_000_000], 1, true) {
        group.throughput(Throughput::Elements(cloud.len() as u64));
        group.sample_size(if cloud.len() >= 10_000_000 { 10 } else { 50 });
        group.bench_with_input(
            BenchmarkId::new("filter_by_plane_distance", &label),
            &cloud,
            |b, cloud| b.iter(|| cloud.filter_by_plane_distance(black_box(&plane), 4.0).unwrap()),
        );
        group.bench_with_input(
            BenchmarkId::new("plane_distance_indices", &label),
            &cloud,
            |b, cloud| b.iter(|| cloud.plane_distance_indices(black_box(&plane), 4.0).unwrap()),
        );
        group.bench_with_input(
            BenchmarkId::new("reference serial loop", &label),
            &cloud,
            |b, cloud| b.iter(|| reference_filter(black_box(cloud.positions()), coefficients, 4.0)),
        );
    }
    group.finish();
}

fn other_skills(c: &mut Criterion) {
    let plane = Plane::from_coefficients(synthetic::TABLE_PLANE).unwrap();
    let mut group = c.benchmark_group("plane_skills");
    for (label, cloud) in common::clouds(&[100_000, 1_000_000], 1, true) {
        group.throughput(Throughput::Elements(cloud.len() as u64));
        group.bench_with_input(
            BenchmarkId::new("filter_by_plane_side", &label),
            &cloud,
            |b, cloud| b.iter(|| cloud.filter_by_plane_side(black_box(&plane), true).unwrap()),
        );
        group.bench_with_input(BenchmarkId::new("centroid", &label), &cloud, |b, cloud| {
            b.iter(|| cloud.centroid().unwrap())
        });
        group.bench_with_input(
            BenchmarkId::new(
                "filter_point_cloud_using_plane_defined_by_point_normal_proximity",
                &label,
            ),
            &cloud,
            |b, cloud| {
                b.iter(|| {
                    vitreous::filter_point_cloud_using_plane_defined_by_point_normal_proximity(
                        cloud,
                        [0.0, 0.0, 555.0],
                        [0.0, -0.57, -0.81],
                        4.0,
                    )
                    .unwrap()
                })
            },
        );
    }
    group.bench_function("calculate_plane_normal", |b| {
        b.iter(|| vitreous::calculate_plane_normal(black_box(synthetic::TABLE_PLANE)).unwrap())
    });
    group.finish();
}

criterion_group!(benches, projection, proximity_filter, other_skills);
criterion_main!(benches);
