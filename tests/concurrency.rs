//! The skills called from many threads at once on different clouds, and from
//! inside a caller's own rayon pool, give the same bytes as alone: the crate
//! holds no global mutable state.

mod common;

use common::cloud_bytes;
use vitreous::{OutlierRemoval, Partition, Plane, PlaneSegmentation, PointCloud, WhiteNoise, synthetic};

/// Every skill's output on `cloud`, as bits.
fn everything(cloud: &PointCloud, seed: u64) -> Vec<Vec<u32>> {
    let table = Plane::from_coefficients(synthetic::TABLE_PLANE).unwrap();
    let noise = Some(WhiteNoise::new(0.5, seed));
    let fit = cloud
        .segment_plane(&PlaneSegmentation::new(4.0).seed(seed).confidence(0.99))
        .unwrap();
    let outliers = Partition::from_kept(
        cloud
            .statistical_inlier_indices(&OutlierRemoval::new(8, 2.0))
            .unwrap(),
        cloud.len(),
    );
    let mut bytes = vec![
        cloud_bytes(&cloud.project_onto_plane(&table, noise).unwrap()),
        cloud_bytes(&cloud.filter_by_plane_distance(&table, 4.0).unwrap()),
        cloud_bytes(&cloud.filter_by_plane_side(&table, true).unwrap()),
        cloud_bytes(&cloud.voxel_downsample(5.0).unwrap()),
        fit.inliers.iter().map(|&i| i as u32).collect(),
        fit.plane
            .coefficients()
            .iter()
            .flat_map(|v| [v.to_bits() as u32, (v.to_bits() >> 32) as u32])
            .collect(),
        outliers.kept.iter().map(|&i| i as u32).collect(),
    ];
    let mut ply = Vec::new();
    vitreous::io::write_point_cloud(cloud, &mut ply, vitreous::io::PlyFormat::Ascii).unwrap();
    bytes.push(cloud_bytes(
        &vitreous::io::parse_point_cloud(&ply, &Default::default()).unwrap(),
    ));
    bytes
}

#[test]
fn many_threads_at_once_match_each_alone() {
    let clouds: Vec<PointCloud> = (0..6)
        .map(|seed| synthetic::tabletop_cans(30_000 + 5_000 * seed as usize, seed))
        .collect();
    let alone: Vec<_> = clouds
        .iter()
        .zip(0..)
        .map(|(cloud, seed)| everything(cloud, seed))
        .collect();
    let together: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = clouds
            .iter()
            .zip(0..)
            .map(|(cloud, seed)| scope.spawn(move || everything(cloud, seed)))
            .collect();
        handles.into_iter().map(|handle| handle.join().unwrap()).collect()
    });
    assert!(
        alone == together,
        "concurrent results differ from sequential ones"
    );
}

#[test]
fn inside_a_callers_pool_matches_the_global_pool() {
    let cloud = synthetic::engine_parts(80_000, 5);
    let global = everything(&cloud, 3);
    for threads in [1, 3] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let inside = pool.install(|| everything(&cloud, 3));
        assert!(inside == global, "{threads}-thread pool differs");
        let nested = pool.install(|| {
            use rayon::prelude::*;
            (0..4u64)
                .into_par_iter()
                .map(|_| everything(&cloud, 3))
                .collect::<Vec<_>>()
        });
        assert!(
            nested.iter().all(|result| *result == global),
            "nested calls in a {threads}-thread pool differ"
        );
    }
}
