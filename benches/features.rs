//! FPFH descriptors at 100k and 1M points of the tabletop scene (normals
//! estimated once beforehand, so both sides reuse them;
//! `VITREOUS_BENCH_PLY=<file>` adds a real file), beside a plain FPFH in
//! the same run: kiddo's hybrid search of every point, then the definition
//! written out plainly (`tests/common/fpfh_definition.rs`, the tests'
//! reference too). Then, at 100k, the mutual matching of
//! those descriptors with a moved copy's, beside kiddo's 33-dimensional
//! tree asked the same nearest descriptors both ways.
//!
//! `cargo bench --bench features`

use std::hint::black_box;

mod common;
#[path = "../tests/common/fpfh_definition.rs"]
mod fpfh_definition;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::Vector3;
use rayon::prelude::*;
use vitreous::{Descriptors, FeatureMatching, Fpfh, NormalEstimation, PointCloud};

/// Every point's other neighbours within the squared radius, `max` at most,
/// nearest first, by kiddo.
fn kiddo_hybrid(
    points: &[[f32; 3]],
    tree: &ImmutableKdTree<f32, 3>,
    squared: f32,
    max: usize,
) -> Vec<Vec<(usize, f64)>> {
    let wanted = std::num::NonZero::new(max + 1).unwrap();
    points
        .par_iter()
        .enumerate()
        .map(|(i, p)| {
            tree.query(p)
                .nearest_n::<SquaredEuclidean<f32>>(wanted)
                .within::<SquaredEuclidean<f32>>(squared)
                .execute()
                .into_iter()
                .filter(|n| n.item as usize != i)
                .take(max)
                .map(|n| (n.item as usize, f64::from(n.distance)))
                .collect()
        })
        .collect()
}

/// FPFH the plain way: kiddo's hybrid search, then the definition.
fn plain_fpfh(cloud: &PointCloud, radius: f64, max_nn: usize) -> Vec<[f64; 33]> {
    let points: Vec<[f32; 3]> = cloud.positions().iter().map(|p| [p.x, p.y, p.z]).collect();
    let tree = ImmutableKdTree::new_from_slice(&points).unwrap();
    let positions: Vec<Vector3<f64>> = cloud.positions().iter().map(|p| p.coords.cast()).collect();
    let normals: Vec<Vector3<f64>> = cloud.normals().unwrap().iter().map(|n| n.cast()).collect();
    let lists: Vec<Vec<usize>> = kiddo_hybrid(&points, &tree, (radius * radius) as f32, max_nn - 1)
        .into_iter()
        .map(|near| near.into_iter().map(|(j, _)| j).collect())
        .collect();
    fpfh_definition::fpfh_of_lists(&positions, &normals, &lists)
}

/// The mutual nearest descriptors by kiddo's tree in 33 dimensions.
fn kiddo_mutual(source: &Descriptors, target: &Descriptors) -> usize {
    let rows = |d: &Descriptors| -> Vec<[f32; 33]> { d.rows().map(|r| r.try_into().unwrap()).collect() };
    let (source, target) = (rows(source), rows(target));
    let nearest = |from: &[[f32; 33]], to: &[[f32; 33]]| -> Vec<u32> {
        let tree: ImmutableKdTree<f32, 33> = ImmutableKdTree::new_from_slice(to).unwrap();
        from.par_iter()
            .map(|row| {
                tree.query(row)
                    .nearest_one::<SquaredEuclidean<f32>>()
                    .execute()
                    .item
            })
            .collect()
    };
    let forward = nearest(&source, &target);
    let backward = nearest(&target, &source);
    forward
        .iter()
        .enumerate()
        .filter(|&(i, &j)| backward[j as usize] as usize == i)
        .count()
}

fn features(c: &mut Criterion) {
    let mut group = c.benchmark_group("features");
    group.sample_size(10);
    for (label, cloud) in common::clouds(&[100_000, 1_000_000], 2, true) {
        group.throughput(Throughput::Elements(cloud.len() as u64));
        let cloud = cloud
            .estimate_normals(&NormalEstimation::new().max_neighbors(20))
            .unwrap();
        // About 60 points within the radius, 30 kept: the hybrid cut at work.
        let radius = common::radius_for(&cloud, 60);
        let fpfh = Fpfh::new().feature_radius(radius).feature_max_neighbors(30);
        group.bench_function(
            BenchmarkId::new("fpfh_features (30 of ~60 within)", &label),
            |b| b.iter(|| cloud.fpfh_features(black_box(&fpfh)).unwrap()),
        );
        group.bench_function(
            BenchmarkId::new("reference: kiddo hybrid search and plain FPFH", &label),
            |b| b.iter(|| plain_fpfh(black_box(&cloud), radius, 30)),
        );
        // Matching a million descriptors in 33 dimensions takes tens of
        // seconds a run on both sides; registration matches downsampled
        // clouds, so the matching is measured at 100k.
        if cloud.len() > 100_000 {
            continue;
        }
        let source = cloud.fpfh_features(&fpfh).unwrap();
        let turned = nalgebra::Rotation3::from_euler_angles(0.1f32, 0.2, 0.3);
        let moved = PointCloud::from_parts(
            cloud.positions().iter().map(|p| turned * p).collect(),
            Some(cloud.normals().unwrap().iter().map(|n| turned * n).collect()),
            None,
        )
        .unwrap();
        let target = moved.fpfh_features(&fpfh).unwrap();
        let matching = FeatureMatching::new().max_correspondences(usize::MAX);
        group.bench_function(BenchmarkId::new("matches (mutual, 33 dimensions)", &label), |b| {
            b.iter(|| matching.matches(black_box(&source), &target, None).unwrap())
        });
        group.bench_function(
            BenchmarkId::new("reference: kiddo 33-dimensional tree both ways", &label),
            |b| b.iter(|| kiddo_mutual(black_box(&source), &target)),
        );
    }
    group.finish();
}

criterion_group!(benches, features);
criterion_main!(benches);
