//! The neighbour index at 100k and 1M points of the tabletop scene
//! (`VITREOUS_BENCH_PLY=<file>` adds a real file): building it, the 20
//! nearest of every point, and every point within a radius holding about 30
//! neighbours, each beside a plain use of the kiddo k-d tree in the same run.
//!
//! `cargo bench --bench neighbor_index`

use std::hint::black_box;
use std::num::NonZeroUsize;

mod common;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use rayon::prelude::*;
use vitreous::{NeighborIndex, PointCloud, QuerySelf};

fn plain_tree(cloud: &PointCloud) -> (Vec<[f32; 3]>, ImmutableKdTree<f32, 3>) {
    let points: Vec<[f32; 3]> = cloud.positions().iter().map(|p| [p.x, p.y, p.z]).collect();
    let tree = ImmutableKdTree::new_from_slice(&points).unwrap();
    (points, tree)
}

fn neighbors(c: &mut Criterion) {
    let mut group = c.benchmark_group("neighbor_index");
    group.sample_size(10);
    for (label, cloud) in common::clouds(&[100_000, 1_000_000], 2, true) {
        group.throughput(Throughput::Elements(cloud.len() as u64));
        group.bench_with_input(BenchmarkId::new("build", &label), &cloud, |b, cloud| {
            b.iter(|| NeighborIndex::new(black_box(cloud)).unwrap())
        });
        let index = NeighborIndex::new(&cloud).unwrap();
        group.bench_with_input(BenchmarkId::new("k 20 of each", &label), &index, |b, index| {
            b.iter(|| {
                index
                    .k_nearest_of_each(black_box(20), QuerySelf::Excluded)
                    .unwrap()
            })
        });
        let (points, tree) = plain_tree(&cloud);
        let wanted = NonZeroUsize::new(21).unwrap();
        group.bench_function(
            BenchmarkId::new("reference: kiddo, 21 nearest of each", &label),
            |b| {
                b.iter(|| {
                    points
                        .par_iter()
                        .map(|point| {
                            tree.query(point)
                                .nearest_n::<SquaredEuclidean<f32>>(wanted)
                                .execute()
                        })
                        .collect::<Vec<_>>()
                })
            },
        );
        let radius = common::radius_for(&cloud, 30);
        group.bench_with_input(
            BenchmarkId::new("radius (about 30) of each", &label),
            &index,
            |b, index| {
                b.iter(|| {
                    index
                        .within_radius_of_each(black_box(radius), None, QuerySelf::Excluded)
                        .unwrap()
                })
            },
        );
        let squared = (radius * radius) as f32;
        group.bench_function(BenchmarkId::new("reference: kiddo within, sorted", &label), |b| {
            b.iter(|| {
                points
                    .par_iter()
                    .map(|point| {
                        tree.query(point)
                            .within::<SquaredEuclidean<f32>>(squared)
                            .execute()
                    })
                    .collect::<Vec<_>>()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, neighbors);
criterion_main!(benches);
