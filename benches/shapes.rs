//! Hulls, oriented boxes, principal axes, the oriented-box, colour and line
//! filters, depth images and visibility, on the tabletop scene at 100k and
//! 1M points (`VITREOUS_BENCH_PLY=<file>` adds a real file), each filter
//! and the axes beside a plain single-pass serial loop doing the same f64
//! arithmetic into a fresh buffer, measured in the same run.
//!
//! `cargo bench --bench shapes`

use std::hint::black_box;

mod common;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Matrix3, Point3, Vector3};
use vitreous::{DepthImage, Line, Obb, OrientedBoxFit, PinholeIntrinsics, PointCloud, PrincipalAxesMethod};

fn plain_covariance(positions: &[Point3<f32>]) -> Matrix3<f64> {
    let n = positions.len() as f64;
    let mean = positions
        .iter()
        .map(|p| p.coords.cast::<f64>())
        .sum::<Vector3<f64>>()
        / n;
    let mut sums = [0.0f64; 6];
    for p in positions {
        let d = p.coords.cast::<f64>() - mean;
        sums[0] += d.x * d.x;
        sums[1] += d.x * d.y;
        sums[2] += d.x * d.z;
        sums[3] += d.y * d.y;
        sums[4] += d.y * d.z;
        sums[5] += d.z * d.z;
    }
    let [xx, xy, xz, yy, yz, zz] = sums.map(|s| s / n);
    Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
}

fn plain_oriented_crop(positions: &[Point3<f32>], obb: &Obb) -> Vec<Point3<f32>> {
    let (center, rotation, half) = (obb.center(), obb.rotation(), obb.half_extents());
    positions
        .iter()
        .filter(|p| {
            let d = p.cast::<f64>() - center;
            (0..3).all(|axis| rotation.column(axis).dot(&d).abs() <= half[axis])
        })
        .copied()
        .collect()
}

fn plain_color(cloud: &PointCloud, target: [f64; 3], threshold: f64) -> Vec<Point3<f32>> {
    let colors = cloud.colors().unwrap();
    cloud
        .positions()
        .iter()
        .zip(colors)
        .filter(|(_, c)| {
            let d = [0, 1, 2].map(|k| f64::from(c[k]) - target[k]);
            d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= threshold * threshold
        })
        .map(|(p, _)| *p)
        .collect()
}

fn plain_line(
    positions: &[Point3<f32>],
    point: Vector3<f64>,
    unit: Vector3<f64>,
    threshold: f64,
) -> Vec<Point3<f32>> {
    positions
        .iter()
        .filter(|p| (p.coords.cast::<f64>() - point).cross(&unit).norm_squared() <= threshold * threshold)
        .copied()
        .collect()
}

fn plain_back_projection(image: &DepthImage, k: &PinholeIntrinsics) -> Vec<Point3<f32>> {
    let width = image.width();
    image
        .depth()
        .iter()
        .enumerate()
        .filter(|(_, z)| **z > 0.0 && z.is_finite())
        .map(|(pixel, &z)| {
            let (u, v, z) = ((pixel % width) as f64, (pixel / width) as f64, f64::from(z));
            let y = (v - k.cy()) / k.fy();
            let x = (u - k.cx()) / k.fx();
            Point3::new((x * z) as f32, (y * z) as f32, z as f32)
        })
        .collect()
}

fn shapes(c: &mut Criterion) {
    let mut group = c.benchmark_group("shapes");
    group.sample_size(20);
    let obb = Obb::from_sdk_box([0.0, 350.0, 550.0, 300.0, 200.0, 400.0, 10.0, -20.0, 30.0]).unwrap();
    let (point, unit) = (
        Vector3::new(0.0, 350.0, 550.0),
        Vector3::new(0.2, 0.3, 0.9).normalize(),
    );
    let line = Line::new(point, unit).unwrap();
    for (label, cloud) in common::clouds(&[100_000, 1_000_000], 1, false) {
        group.throughput(Throughput::Elements(cloud.len() as u64));
        let positions = cloud.positions();
        group.bench_function(BenchmarkId::new("convex_hull", &label), |b| {
            b.iter(|| black_box(&cloud).convex_hull().unwrap())
        });
        group.bench_function(BenchmarkId::new("oriented_bounding_box", &label), |b| {
            b.iter(|| {
                black_box(&cloud)
                    .oriented_bounding_box(&OrientedBoxFit::new())
                    .unwrap()
            })
        });
        group.bench_function(BenchmarkId::new("principal_axes pca", &label), |b| {
            b.iter(|| {
                black_box(&cloud)
                    .principal_axes(PrincipalAxesMethod::Pca)
                    .unwrap()
            })
        });
        group.bench_function(
            BenchmarkId::new("reference: plain covariance loop", &label),
            |b| b.iter(|| plain_covariance(black_box(positions))),
        );
        group.bench_function(BenchmarkId::new("filter_by_oriented_box", &label), |b| {
            b.iter(|| cloud.filter_by_oriented_box(black_box(&obb)).unwrap())
        });
        group.bench_function(
            BenchmarkId::new("reference: plain oriented crop loop", &label),
            |b| b.iter(|| plain_oriented_crop(black_box(positions), &obb)),
        );
        if cloud.colors().is_some() {
            group.bench_function(BenchmarkId::new("filter_by_color", &label), |b| {
                b.iter(|| {
                    cloud
                        .filter_by_color(black_box([200.0, 40.0, 40.0]), 60.0)
                        .unwrap()
                })
            });
            group.bench_function(BenchmarkId::new("reference: plain colour loop", &label), |b| {
                b.iter(|| plain_color(black_box(&cloud), [200.0, 40.0, 40.0], 60.0))
            });
        }
        group.bench_function(BenchmarkId::new("filter_by_line_distance", &label), |b| {
            b.iter(|| cloud.filter_by_line_distance(black_box(&line), 40.0).unwrap())
        });
        group.bench_function(BenchmarkId::new("reference: plain line loop", &label), |b| {
            b.iter(|| plain_line(black_box(positions), point, unit, 40.0))
        });
        if cloud.len() <= 100_000 {
            group.bench_function(BenchmarkId::new("visible_indices", &label), |b| {
                b.iter(|| cloud.visible_indices(black_box([0.0, 0.0, 0.0]), 1e5).unwrap())
            });
        }
    }
    let (width, height) = (1280, 720);
    let depth: Vec<f32> = (0..width * height)
        .map(|i| {
            if i % 17 == 0 {
                0.0
            } else {
                0.5 + ((i * 7919) % 1000) as f32 * 0.002
            }
        })
        .collect();
    let image = DepthImage::new(width, height, depth).unwrap();
    let k =
        PinholeIntrinsics::from_matrix([[900.0, 0.0, 640.0], [0.0, 900.0, 360.0], [0.0, 0.0, 1.0]]).unwrap();
    group.throughput(Throughput::Elements((width * height) as u64));
    group.bench_function("depth image 1280x720 to_point_cloud", |b| {
        b.iter(|| black_box(&image).to_point_cloud(&k))
    });
    group.bench_function("reference: plain back-projection loop 1280x720", |b| {
        b.iter(|| plain_back_projection(black_box(&image), &k))
    });
    group.finish();
}

criterion_group!(benches, shapes);
criterion_main!(benches);
