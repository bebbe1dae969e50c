//! PLY load and save at 100k and 1M points (10M for binary load), with
//! xyz + normals + rgb, beside `std::fs::read` of the same file (the I/O
//! floor) measured in the same run. `VITREOUS_BENCH_PLY=<file>` adds a load
//! of a real file.
//!
//! `cargo bench --bench ply_io`

use std::path::PathBuf;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Vector3;
use vitreous::io::{self, LoadOptions, PlyFormat};
use vitreous::{PointCloud, synthetic};

const RAW: LoadOptions = LoadOptions::new()
    .remove_nan_points(false)
    .remove_infinite_points(false)
    .remove_duplicated_points(false);

/// A tabletop scene of `n` points with normals and colours.
fn scene(n: usize) -> PointCloud {
    let cloud = synthetic::tabletop_cans(n, 5);
    let normals = vec![Vector3::new(0.0, 0.6, 0.8); n];
    cloud.with_normals(normals).unwrap()
}

/// Writes the scene in `format` to a file kept for the run.
fn write_file(dir: &std::path::Path, cloud: &PointCloud, format: PlyFormat, name: &str) -> PathBuf {
    let path = dir.join(name);
    io::save_point_cloud_with_options(cloud, &path, format).unwrap();
    path
}

fn load(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let mut group = c.benchmark_group("ply_load");
    let mut files: Vec<(String, PathBuf, usize)> = Vec::new();
    for n in [100_000, 1_000_000] {
        let cloud = scene(n);
        for (format, tag) in [
            (PlyFormat::BinaryLittleEndian, "binary"),
            (PlyFormat::Ascii, "ascii"),
        ] {
            files.push((
                format!("{tag}-{n}"),
                write_file(dir.path(), &cloud, format, &format!("{tag}-{n}.ply")),
                n,
            ));
        }
    }
    files.push((
        "binary-10000000".into(),
        write_file(
            dir.path(),
            &scene(10_000_000),
            PlyFormat::BinaryLittleEndian,
            "binary-10M.ply",
        ),
        10_000_000,
    ));
    if let Ok(path) = std::env::var("VITREOUS_BENCH_PLY") {
        let n = io::load_point_cloud(&path)
            .expect("VITREOUS_BENCH_PLY must name a readable PLY")
            .len();
        files.push((format!("file-{n}"), PathBuf::from(path), n));
    }
    for (label, path, n) in &files {
        group.throughput(Throughput::Elements(*n as u64));
        group.sample_size(if *n >= 10_000_000 || label.starts_with("ascii-1000000") {
            10
        } else {
            30
        });
        group.bench_with_input(BenchmarkId::new("load raw", label), path, |b, path| {
            b.iter(|| io::load_point_cloud_with_options(path, &RAW).unwrap())
        });
        group.bench_with_input(
            BenchmarkId::new("load default (drop NaN, inf, duplicates)", label),
            path,
            |b, path| b.iter(|| io::load_point_cloud(path).unwrap()),
        );
        group.bench_with_input(
            BenchmarkId::new("reference std::fs::read", label),
            path,
            |b, path| b.iter(|| std::fs::read(path).unwrap()),
        );
    }
    group.finish();
}

fn save(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let mut group = c.benchmark_group("ply_save");
    for n in [100_000, 1_000_000] {
        let cloud = scene(n);
        group.throughput(Throughput::Elements(n as u64));
        group.sample_size(10);
        for (format, tag) in [
            (PlyFormat::BinaryLittleEndian, "binary"),
            (PlyFormat::Ascii, "ascii"),
        ] {
            let path = dir.path().join(format!("save-{tag}-{n}.ply"));
            group.bench_with_input(BenchmarkId::new(tag, n), &cloud, |b, cloud| {
                b.iter(|| io::save_point_cloud_with_options(cloud, &path, format).unwrap())
            });
        }
    }
    group.finish();
}

criterion_group!(benches, load, save);
criterion_main!(benches);
