//! Everyday geometry at 100k and 1M points of the tabletop scene
//! (`VITREOUS_BENCH_PLY=<file>` adds a real file): transform, scale, the
//! box crop and the bounding box, each beside a plain single-pass serial
//! loop doing the same f64 arithmetic into a fresh buffer (or, for the box,
//! one read of the positions) measured in the same run.
//!
//! `cargo bench --bench geometry`

use std::hint::black_box;

mod common;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Point3;
use vitreous::{Aabb, AffineTransform};

const ROWS: [[f64; 4]; 4] = [
    [0.0, -1.0, 0.0, 5.0],
    [1.0, 0.0, 0.2, -3.0],
    [0.0, 0.0, 2.0, 1.0],
    [0.0, 0.0, 0.0, 1.0],
];

fn plain_transform(positions: &[Point3<f32>]) -> Vec<Point3<f32>> {
    positions
        .iter()
        .map(|p| {
            let [x, y, z] = [p.x, p.y, p.z].map(f64::from);
            let row = |r: [f64; 4]| (((r[0] * x + r[1] * y) + r[2] * z) + r[3]) as f32;
            Point3::new(row(ROWS[0]), row(ROWS[1]), row(ROWS[2]))
        })
        .collect()
}

fn plain_scale(positions: &[Point3<f32>], factor: f64, center: [f64; 3]) -> Vec<Point3<f32>> {
    positions
        .iter()
        .map(|p| {
            let [x, y, z] =
                [0, 1, 2].map(|axis| (center[axis] + factor * (f64::from(p[axis]) - center[axis])) as f32);
            Point3::new(x, y, z)
        })
        .collect()
}

fn plain_crop(positions: &[Point3<f32>], low: [f64; 3], high: [f64; 3]) -> Vec<Point3<f32>> {
    positions
        .iter()
        .filter(|p| (0..3).all(|axis| low[axis] <= f64::from(p[axis]) && f64::from(p[axis]) <= high[axis]))
        .copied()
        .collect()
}

fn plain_read(positions: &[Point3<f32>]) -> f32 {
    positions.iter().fold(0.0, |sum, p| sum + p.x + p.y + p.z)
}

fn geometry(c: &mut Criterion) {
    let transform = AffineTransform::from_rows(ROWS).unwrap();
    let (low, high) = ([-150.0, 150.0, 350.0], [150.0, 550.0, 750.0]);
    let crop = Aabb::new(low, high).unwrap();
    let mut group = c.benchmark_group("geometry");
    for (label, cloud) in common::clouds(&[100_000, 1_000_000], 1, true) {
        group.throughput(Throughput::Elements(cloud.len() as u64));
        let positions = cloud.positions();
        group.bench_function(BenchmarkId::new("transformed", &label), |b| {
            b.iter(|| cloud.transformed(black_box(&transform)).unwrap())
        });
        group.bench_function(BenchmarkId::new("reference: plain transform loop", &label), |b| {
            b.iter(|| plain_transform(black_box(positions)))
        });
        group.bench_function(BenchmarkId::new("scaled", &label), |b| {
            b.iter(|| cloud.scaled(black_box(1.5), [1.0, 2.0, 3.0]).unwrap())
        });
        group.bench_function(BenchmarkId::new("reference: plain scale loop", &label), |b| {
            b.iter(|| plain_scale(black_box(positions), 1.5, [1.0, 2.0, 3.0]))
        });
        group.bench_function(BenchmarkId::new("filter_by_box", &label), |b| {
            b.iter(|| cloud.filter_by_box(black_box(&crop)).unwrap())
        });
        group.bench_function(BenchmarkId::new("reference: plain crop loop", &label), |b| {
            b.iter(|| plain_crop(black_box(positions), low, high))
        });
        group.bench_function(BenchmarkId::new("axis_aligned_bounding_box", &label), |b| {
            b.iter(|| black_box(&cloud).axis_aligned_bounding_box().unwrap())
        });
        group.bench_function(
            BenchmarkId::new("reference: one read of the positions", &label),
            |b| b.iter(|| plain_read(black_box(positions))),
        );
    }
    group.finish();
}

criterion_group!(benches, geometry);
criterion_main!(benches);
