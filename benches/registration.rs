//! ICP at 100k points, 30 iterations (no early stop), on two scenes built
//! by the tests' registration cases (`tests/common/registration_cases.rs`)
//! from a start 3 degrees and 2% of the extent off the truth:
//! - `tabletop`: the tabletop scene, its copy with 0.5% noise, 30% cropped
//!   and 10% outliers;
//! - `engine`: the engine parts, their copy with 0.05% noise, 10% cropped
//!   and no outliers (a clean second view).
//!
//! Beside point-to-point and point-to-plane ICP, in the same run, plain
//! point-to-point ICP: kiddo's nearest target point of every moved source
//! point in parallel, then the same closed form in f64.
//!
//! Then the global registrations at 100k points, FPFH and matching
//! included, on the tabletop case from the identity: normals from 20
//! points within 1% of the extent, features from 30 within 2.5% (the SDK's
//! neighbour counts), Fast Global Registration's final scale and TEASER++'s
//! noise bound 1% of the extent.
//!
//! `cargo bench --bench registration`

use std::hint::black_box;

#[path = "../tests/common/registration_cases.rs"]
#[allow(dead_code)]
mod cases;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::{Matrix3, Rotation3, Similarity3, UnitQuaternion, Vector3};
use rayon::prelude::*;
use vitreous::{
    FastGlobalRegistration, Motion, NormalEstimation, PointCloud, PointToPlaneIcp, PointToPointIcp,
    TeaserPlusPlus, synthetic,
};

const ITERATIONS: usize = 30;

/// Point-to-point ICP the plain way, `ITERATIONS` steps from `start`.
fn plain_icp(
    source: &PointCloud,
    target: &PointCloud,
    start: Similarity3<f64>,
    distance: f64,
) -> Similarity3<f64> {
    let points: Vec<[f32; 3]> = target.positions().iter().map(|p| [p.x, p.y, p.z]).collect();
    let tree = ImmutableKdTree::new_from_slice(&points).unwrap();
    let squared = (distance * distance) as f32;
    let mut motion = start;
    for _ in 0..ITERATIONS {
        let pairs: Vec<(Vector3<f64>, Vector3<f64>)> = source
            .positions()
            .par_iter()
            .filter_map(|p| {
                let moved = motion.transform_point(&p.cast::<f64>());
                let query = moved.coords.cast::<f32>();
                let nearest = tree
                    .query(&[query.x, query.y, query.z])
                    .nearest_n::<SquaredEuclidean<f32>>(std::num::NonZero::<usize>::MIN)
                    .execute();
                let nearest = nearest.first()?;
                (nearest.distance <= squared).then(|| {
                    (
                        moved.coords,
                        target.positions()[nearest.item as usize].coords.cast(),
                    )
                })
            })
            .collect();
        let n = pairs.len() as f64;
        let mean_p = pairs.iter().map(|p| p.0).sum::<Vector3<f64>>() / n;
        let mean_q = pairs.iter().map(|p| p.1).sum::<Vector3<f64>>() / n;
        let covariance: Matrix3<f64> = pairs
            .iter()
            .map(|(p, q)| (q - mean_q) * (p - mean_p).transpose())
            .sum();
        let svd = covariance.svd(true, true);
        let (u, v_t) = (svd.u.unwrap(), svd.v_t.unwrap());
        let mut signs = Vector3::new(1.0, 1.0, 1.0);
        if u.determinant() * v_t.determinant() < 0.0 {
            signs.z = -1.0;
        }
        let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
            u * Matrix3::from_diagonal(&signs) * v_t,
        ));
        let step = Similarity3::from_parts((mean_q - rotation * mean_p).into(), rotation, 1.0);
        motion = step * motion;
    }
    motion
}

fn registration(c: &mut Criterion) {
    let mut group = c.benchmark_group("icp_30_iterations");
    group.sample_size(10);
    let clean = cases::Distortion {
        degrees: (5.0, 30.0),
        shift: (0.05, 0.2),
        noise: 0.0005,
        cropped: 0.1,
        outliers: 0.0,
    };
    let scenes = [
        ("tabletop", synthetic::tabletop_cans(100_000, 3), &cases::STANDARD),
        ("engine", synthetic::engine_parts(100_000, 1), &clean),
    ];
    for (label, scene, distortion) in scenes {
        let target = PointCloud::new(scene.positions().to_vec());
        let case = cases::case(&target, distortion, 7);
        let start = Motion::Rigid(cases::start_near(&case, 3.0, 0.02, 7));
        let distance = 0.02 * case.extent;
        let with_normals = case
            .target
            .estimate_normals(&NormalEstimation::new().search_radius(Some(0.01 * case.extent)))
            .unwrap();
        group.throughput(Throughput::Elements(case.source.len() as u64));
        let point = PointToPointIcp::new(distance)
            .initial_transformation_matrix(start)
            .max_iterations(ITERATIONS)
            .relative_fitness(0.0)
            .relative_rmse(0.0);
        group.bench_function(BenchmarkId::new("vitreous_point_to_point", label), |b| {
            b.iter(|| black_box(case.source.register_point_to_point(&case.target, &point).unwrap()))
        });
        let plane = PointToPlaneIcp::new(distance)
            .initial_transformation_matrix(start)
            .max_iterations(ITERATIONS)
            .relative_fitness(0.0)
            .relative_rmse(0.0);
        group.bench_function(BenchmarkId::new("vitreous_point_to_plane", label), |b| {
            b.iter(|| {
                black_box(
                    case.source
                        .register_point_to_plane(&with_normals, &plane)
                        .unwrap(),
                )
            })
        });
        group.bench_function(BenchmarkId::new("kiddo_plain_point_to_point", label), |b| {
            b.iter(|| {
                black_box(plain_icp(
                    &case.source,
                    &case.target,
                    start.similarity(),
                    distance,
                ))
            })
        });
    }
    group.finish();
}

fn global_registration(c: &mut Criterion) {
    let mut group = c.benchmark_group("global_registration");
    group.sample_size(10);
    let target = PointCloud::new(synthetic::tabletop_cans(100_000, 3).positions().to_vec());
    let case = cases::case(&target, &cases::STANDARD, 7);
    let extent = case.extent;
    group.throughput(Throughput::Elements(
        (case.source.len() + case.target.len()) as u64,
    ));
    let fgr = FastGlobalRegistration::new(0.01 * extent)
        .normal_radius(0.01 * extent)
        .feature_radius(0.025 * extent);
    group.bench_function(BenchmarkId::new("vitreous_fast_global", "tabletop"), |b| {
        b.iter(|| black_box(case.source.register_fast_global(&case.target, &fgr).unwrap()))
    });
    let teaser = TeaserPlusPlus::new(0.01 * extent)
        .normal_radius(0.01 * extent)
        .feature_radius(0.025 * extent);
    group.bench_function(BenchmarkId::new("vitreous_teaser", "tabletop"), |b| {
        b.iter(|| black_box(case.source.register_teaser(&case.target, &teaser).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, registration, global_registration);
criterion_main!(benches);
