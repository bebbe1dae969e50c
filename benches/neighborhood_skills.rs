//! Radius outlier removal, cloud subtraction, the principal axis within a
//! radius, normal estimation, DBSCAN and the density-jump split at 100k and
//! 1M points of the tabletop
//! scene (`VITREOUS_BENCH_PLY=<file>` adds a real file), each beside a
//! plain use of the kiddo k-d tree (or, for the axis, a plain serial scan)
//! in the same run.
//!
//! `cargo bench --bench neighborhood_skills`

use std::hint::black_box;

mod common;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use rayon::prelude::*;
use vitreous::{Dbscan, DensityJump, NormalEstimation, PointCloud, RadiusOutlierRemoval};

fn tree_of(cloud: &PointCloud) -> (Vec<[f32; 3]>, ImmutableKdTree<f32, 3>) {
    let points: Vec<[f32; 3]> = cloud.positions().iter().map(|p| [p.x, p.y, p.z]).collect();
    let tree = ImmutableKdTree::new_from_slice(&points).unwrap();
    (points, tree)
}

/// How many points lie within the squared radius `squared` of each point,
/// by kiddo's `within` in parallel.
fn kiddo_within_counts(points: &[[f32; 3]], tree: &ImmutableKdTree<f32, 3>, squared: f32) -> Vec<usize> {
    points
        .par_iter()
        .map(|p| {
            tree.query(p)
                .within::<SquaredEuclidean<f32>>(squared)
                .execute()
                .len()
        })
        .collect()
}

/// The squared distance to the farthest of each point's `k` nearest within
/// the squared radius `squared`, by kiddo in parallel.
fn kiddo_nearest_within(
    points: &[[f32; 3]],
    tree: &ImmutableKdTree<f32, 3>,
    squared: f32,
    k: usize,
) -> Vec<f32> {
    let wanted = std::num::NonZero::new(k).unwrap();
    points
        .par_iter()
        .map(|p| {
            let near = tree
                .query(p)
                .nearest_n::<SquaredEuclidean<f32>>(wanted)
                .within::<SquaredEuclidean<f32>>(squared)
                .execute();
            near.last().map_or(0.0, |n| n.distance)
        })
        .collect()
}

/// nalgebra's eigen decomposition of the covariance of `points` about
/// their mean, in f64.
fn plain_eigen(points: &[Vector3<f64>]) -> SymmetricEigen<f64, nalgebra::U3> {
    let mean = points.iter().sum::<Vector3<f64>>() / points.len() as f64;
    let covariance = points
        .iter()
        .map(|p| (p - mean) * (p - mean).transpose())
        .sum::<Matrix3<f64>>();
    SymmetricEigen::new(covariance)
}

fn plain_axis(cloud: &PointCloud, reference: Vector3<f64>, radius: f64) -> Vector3<f64> {
    let near: Vec<Vector3<f64>> = cloud
        .positions()
        .iter()
        .map(|p| p.coords.cast::<f64>())
        .filter(|p| (p - reference).norm_squared() <= radius * radius)
        .collect();
    let eigen = plain_eigen(&near);
    let top = eigen.eigenvalues.imax();
    eigen.eigenvectors.column(top).into_owned()
}

/// Normals the plain way: kiddo's 30 nearest of each point in parallel,
/// then nalgebra's iterative eigen solver on the f64 covariance.
fn plain_normals(points: &[[f32; 3]], tree: &ImmutableKdTree<f32, 3>) -> Vec<Vector3<f32>> {
    points
        .par_iter()
        .map(|p| {
            let near: Vec<Vector3<f64>> = tree
                .query(p)
                .nearest_n::<SquaredEuclidean<f32>>(std::num::NonZero::new(30).unwrap())
                .execute()
                .iter()
                .map(|n| Vector3::from(points[n.item as usize]).cast::<f64>())
                .collect();
            let eigen = plain_eigen(&near);
            eigen
                .eigenvectors
                .column(eigen.eigenvalues.imin())
                .into_owned()
                .cast::<f32>()
        })
        .collect()
}

fn skills(c: &mut Criterion) {
    let mut group = c.benchmark_group("neighborhood_skills");
    group.sample_size(10);
    for (label, cloud) in common::clouds(&[100_000, 1_000_000], 2, true) {
        group.throughput(Throughput::Elements(cloud.len() as u64));
        let radius = common::radius_for(&cloud, 30);
        let params = RadiusOutlierRemoval::new(10, radius);
        group.bench_function(
            BenchmarkId::new("radius_inlier_indices (10 within ~30)", &label),
            |b| b.iter(|| cloud.radius_inlier_indices(black_box(&params)).unwrap()),
        );
        let (points, tree) = tree_of(&cloud);
        let squared = (radius * radius) as f32;
        group.bench_function(
            BenchmarkId::new("reference: kiddo build and count within", &label),
            |b| {
                b.iter(|| {
                    let tree = ImmutableKdTree::new_from_slice(&points).unwrap();
                    kiddo_within_counts(&points, &tree, squared)
                        .into_iter()
                        .map(|count| count > 10)
                        .collect::<Vec<bool>>()
                })
            },
        );
        let background = cloud.every_nth(3).unwrap();
        group.bench_function(
            BenchmarkId::new("indices_away_from (a third, 1 mm)", &label),
            |b| b.iter(|| cloud.indices_away_from(black_box(&background), 1.0).unwrap()),
        );
        group.bench_function(
            BenchmarkId::new("reference: kiddo build and nearest of each", &label),
            |b| {
                b.iter(|| {
                    let (_, background_tree) = tree_of(black_box(&background));
                    points
                        .par_iter()
                        .map(|p| {
                            background_tree
                                .query(p)
                                .nearest_one::<SquaredEuclidean<f32>>()
                                .execute()
                                .distance
                                > 1.0
                        })
                        .collect::<Vec<bool>>()
                })
            },
        );
        let reference = vitreous::calculate_point_cloud_centroid(&cloud).unwrap();
        group.bench_function(
            BenchmarkId::new("principal_axis_within_radius (100 mm)", &label),
            |b| {
                b.iter(|| {
                    cloud
                        .principal_axis_within_radius(black_box(reference), 100.0)
                        .unwrap()
                })
            },
        );
        group.bench_function(
            BenchmarkId::new("reference: plain scan and covariance", &label),
            |b| b.iter(|| plain_axis(black_box(&cloud), reference.coords, 100.0)),
        );
        group.bench_function(BenchmarkId::new("normal_estimates (30 nearest)", &label), |b| {
            b.iter(|| {
                cloud
                    .normal_estimates(black_box(&NormalEstimation::new()))
                    .unwrap()
            })
        });
        group.bench_function(
            BenchmarkId::new("reference: kiddo 30 nearest and nalgebra eigen", &label),
            |b| b.iter(|| plain_normals(black_box(&points), &tree)),
        );
        let dbscan = Dbscan::new(radius, 10);
        group.bench_function(BenchmarkId::new("dbscan_labels (~30 within, 10)", &label), |b| {
            b.iter(|| cloud.dbscan_labels(black_box(&dbscan)).unwrap())
        });
        group.bench_function(
            BenchmarkId::new(
                "reference: kiddo within of every point (one of DBSCAN's passes)",
                &label,
            ),
            |b| b.iter(|| kiddo_within_counts(&points, &tree, squared)),
        );
        let jump = DensityJump::new(Vector3::z()).neighborhood_radius(radius);
        group.bench_function(
            BenchmarkId::new("density_jump_split (12 within ~30)", &label),
            |b| b.iter(|| cloud.density_jump_split(black_box(&jump)).unwrap()),
        );
        group.bench_function(
            BenchmarkId::new(
                "reference: kiddo 13 nearest within of every point (the densities)",
                &label,
            ),
            |b| b.iter(|| kiddo_nearest_within(&points, &tree, squared, 13)),
        );
        drop(tree);
    }
    group.finish();
}

criterion_group!(benches, skills);
criterion_main!(benches);
