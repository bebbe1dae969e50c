//! The pipeline and plane skills over the scene zoo (`synthetic::Scene`:
//! depth camera with flying pixels, lidar, object scan with far outliers,
//! bin picking, uniform cube, far floor) at 100k and 1M points, with
//! normals and colours and positions only, each beside the plain reference
//! of `pipeline_skills` or `plane_skills` measured in the same run.
//! Parameters follow each scene's spacing (its median nearest-neighbour
//! distance): voxels of 5 spacings, RANSAC inliers within 3.
//!
//! `cargo bench --bench scene_zoo` (`VITREOUS_ZOO_SIZES=100000,1000000,10000000`
//! for the full zoo; criterion's filter picks a skill or a scene, as in
//! `cargo bench --bench scene_zoo -- lidar/1000000`)

use std::hint::black_box;

mod common;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use vitreous::{OutlierRemoval, Plane, PlaneSegmentation};

/// Voxel size and RANSAC threshold, in spacings.
const VOXEL_SPACINGS: f64 = 5.0;
const INLIER_SPACINGS: f64 = 3.0;

fn zoo(c: &mut Criterion) {
    let sizes = [100_000, 1_000_000];
    let outliers = OutlierRemoval::new(20, 2.0);
    for zoo in common::zoo(&sizes) {
        let (label, cloud) = (&zoo.label, &zoo.cloud);
        let size = cloud.len() as u64;

        let mut group = c.benchmark_group("zoo_statistical_outliers");
        group.sample_size(10).throughput(Throughput::Elements(size));
        group.bench_with_input(BenchmarkId::new("k 20", label), cloud, |b, cloud| {
            b.iter(|| cloud.statistical_inlier_indices(black_box(&outliers)).unwrap())
        });
        group.bench_with_input(
            BenchmarkId::new("reference: kiddo k-d tree, 21 nearest of every point", label),
            cloud,
            |b, cloud| b.iter(|| common::references::kd_tree_mean_distances(cloud, 20)),
        );
        group.finish();

        let voxel = VOXEL_SPACINGS * zoo.spacing;
        let mut group = c.benchmark_group("zoo_voxel_downsample");
        group.throughput(Throughput::Elements(size));
        group.bench_with_input(BenchmarkId::new("voxel 5 spacings", label), cloud, |b, cloud| {
            b.iter(|| cloud.voxel_downsample(black_box(voxel)).unwrap())
        });
        group.bench_with_input(
            BenchmarkId::new("reference: one serial pass into a std HashMap", label),
            cloud,
            |b, cloud| b.iter(|| common::references::hash_map_voxel_centroids(cloud, black_box(voxel))),
        );
        group.finish();

        let segmentation = PlaneSegmentation::new(INLIER_SPACINGS * zoo.spacing)
            .max_iterations(1000)
            .confidence(PlaneSegmentation::SDK_CONFIDENCE);
        let mut group = c.benchmark_group("zoo_segment_plane");
        group.sample_size(20).throughput(Throughput::Elements(size));
        group.bench_with_input(
            BenchmarkId::new("early stop 0.999 (SDK default)", label),
            cloud,
            |b, cloud| b.iter(|| cloud.segment_plane(black_box(&segmentation)).unwrap()),
        );
        group.finish();

        let plane = cloud.segment_plane(&segmentation).map_or_else(
            |_| Plane::from_coefficients([0.0, 0.0, 1.0, 0.0]).unwrap(),
            |fit| fit.plane,
        );
        let distance = INLIER_SPACINGS * zoo.spacing;
        let mut group = c.benchmark_group("zoo_plane_skills");
        group.throughput(Throughput::Elements(size));
        group.bench_with_input(
            BenchmarkId::new("project_onto_plane", label),
            cloud,
            |b, cloud| b.iter(|| cloud.project_onto_plane(black_box(&plane), None).unwrap()),
        );
        group.bench_with_input(
            BenchmarkId::new("filter_by_plane_distance", label),
            cloud,
            |b, cloud| {
                b.iter(|| {
                    cloud
                        .filter_by_plane_distance(black_box(&plane), distance)
                        .unwrap()
                })
            },
        );
        group.bench_with_input(
            BenchmarkId::new("reference: serial projection loop", label),
            cloud,
            |b, cloud| {
                b.iter(|| {
                    common::references::project_serially(black_box(cloud.positions()), plane.coefficients())
                })
            },
        );
        group.finish();
    }
}

criterion_group!(benches, zoo);
criterion_main!(benches);
