//! Plane segmentation, voxel downsampling and statistical outlier removal at
//! 100k and 1M points of the tabletop scene (`VITREOUS_BENCH_PLY=<file>` adds
//! a real file), with a plain serial loop counting the inliers of 1000 planes
//! as the RANSAC reference measured in the same run.
//!
//! `cargo bench --bench pipeline_skills`

use std::hint::black_box;

mod common;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use vitreous::{OutlierRemoval, Plane, PlaneSegmentation};

fn segmentation(c: &mut Criterion) {
    let mut group = c.benchmark_group("segment_plane");
    group.sample_size(10);
    for (label, cloud) in common::clouds(&[100_000, 1_000_000], 2, false) {
        group.throughput(Throughput::Elements(cloud.len() as u64));
        let all = PlaneSegmentation::new(4.0).max_iterations(1000);
        group.bench_with_input(BenchmarkId::new("1000 hypotheses", &label), &cloud, |b, cloud| {
            b.iter(|| cloud.segment_plane(black_box(&all)).unwrap())
        });
        let planes: Vec<Plane> = (0..1000)
            .map(|i| {
                let [a, b, c] = [i, i + 7919, i + 104_729]
                    .map(|j| cloud.positions()[(j * 7_368_787) % cloud.len()].cast::<f64>());
                Plane::from_point_normal(a, (b - a).cross(&(c - a)))
                    .unwrap_or_else(|_| Plane::from_coefficients([0.0, 0.0, 1.0, 0.0]).unwrap())
            })
            .collect();
        group.bench_with_input(
            BenchmarkId::new("reference: plain loop counting 1000 planes", &label),
            &cloud,
            |b, cloud| {
                b.iter(|| {
                    planes
                        .iter()
                        .map(|plane| {
                            cloud
                                .positions()
                                .iter()
                                .filter(|p| plane.signed_distance(p.cast::<f64>()).abs() <= 4.0)
                                .count()
                        })
                        .max()
                })
            },
        );
        let sdk = all.confidence(PlaneSegmentation::SDK_CONFIDENCE);
        group.bench_with_input(
            BenchmarkId::new("early stop 0.999 (SDK default)", &label),
            &cloud,
            |b, cloud| b.iter(|| cloud.segment_plane(black_box(&sdk)).unwrap()),
        );
    }
    group.finish();
}

fn voxels(c: &mut Criterion) {
    let mut group = c.benchmark_group("voxel_downsample");
    for (label, cloud) in common::clouds(&[100_000, 1_000_000], 2, false) {
        group.throughput(Throughput::Elements(cloud.len() as u64));
        group.bench_with_input(BenchmarkId::new("voxel 5 mm", &label), &cloud, |b, cloud| {
            b.iter(|| cloud.voxel_downsample(black_box(5.0)).unwrap())
        });
        group.bench_with_input(
            BenchmarkId::new("reference: one serial pass into a std HashMap", &label),
            &cloud,
            |b, cloud| b.iter(|| common::references::hash_map_voxel_centroids(cloud, black_box(5.0))),
        );
    }
    group.finish();
}

fn outliers(c: &mut Criterion) {
    let mut group = c.benchmark_group("statistical_outliers");
    group.sample_size(10);
    for (label, cloud) in common::clouds(&[100_000, 1_000_000], 2, false) {
        group.throughput(Throughput::Elements(cloud.len() as u64));
        let params = OutlierRemoval::new(20, 2.0);
        group.bench_with_input(BenchmarkId::new("k 20", &label), &cloud, |b, cloud| {
            b.iter(|| cloud.statistical_inlier_indices(black_box(&params)).unwrap())
        });
        group.bench_with_input(
            BenchmarkId::new("reference: kiddo k-d tree, 21 nearest of every point", &label),
            &cloud,
            |b, cloud| b.iter(|| common::references::kd_tree_mean_distances(cloud, 20)),
        );
    }
    group.finish();
}

criterion_group!(benches, segmentation, voxels, outliers);
criterion_main!(benches);
