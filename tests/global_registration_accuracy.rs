//! Global registration on known truth, from the identity: the cases of
//! `registration_accuracy.rs` (every real scan and sample scene, moved by
//! 5 to 30 degrees and 5 to 20% of the extent, noise of 0.5% of the
//! extent, 30% cropped, 10% outliers), both clouds voxel-downsampled to
//! 1.5% of the extent, normals from 30 points within 2 voxels, FPFH from
//! 100 within 5 voxels (Open3D's tutorial settings), then Fast Global
//! Registration (final scale 1 voxel) and TEASER++ (noise bound 3/4 voxel).
//! A case passes within 2 degrees and 2% of the extent.
//!
//! Open3D 0.20's `registration_fgr_based_on_feature_matching` on the same
//! downsampled clouds, with the same normal and feature settings, passes
//! `bun000` and `bun_zipper` with its tutorial's distance (half a voxel),
//! and `bun045` as well at two voxels; it passes nothing else. Both
//! registrations here must pass those and the cases listed in [`PASSING`].

#[path = "common/registration_cases.rs"]
#[allow(dead_code)]
mod cases;
mod common;

use vitreous::{FastGlobalRegistration, Motion, PointCloud, TeaserPlusPlus};

/// The cases Open3D's FGR passes.
const OPEN3D_PASSES: [&str; 3] = [
    "stanford_bunny/bun000.ply",
    "stanford_bunny/bun045.ply",
    "stanford_bunny/bun_zipper.ply",
];

/// The cases both registrations here pass, Open3D's among them. The others
/// fail for FGR and TEASER++ alike, and for Open3D: lidar sweeps (the
/// noise is wider than their local structure), `frag_115` (no match
/// survives the tuple test), the coarse `bun_zipper_res4` (348 points
/// after downsampling), `pond.0` and the tall can, whose FPFH features
/// repeat around their symmetry.
const PASSING: [&str; 7] = [
    "open3d/livingroom1_fragment_002.ply",
    "pcl_table/table_remove_plane.ply",
    "pcl_table/table_voxel_down.ply",
    "stanford_bunny/bun000.ply",
    "stanford_bunny/bun045.ply",
    "stanford_bunny/bun_zipper.ply",
    "engine_parts_0.ply",
];

/// The downsampled clouds of a case, and the voxel size.
fn downsampled(case: &cases::Case) -> (PointCloud, PointCloud, f64) {
    let voxel = 0.015 * case.extent;
    (
        case.source.voxel_downsample(voxel).unwrap(),
        case.target.voxel_downsample(voxel).unwrap(),
        voxel,
    )
}

#[test]
fn fgr_and_teaser_recover_known_motions_from_the_identity() {
    assert!(OPEN3D_PASSES.iter().all(|name| PASSING.contains(name)));
    let mut failures = Vec::new();
    let mut passed = Vec::new();
    for (seed, (name, cloud)) in common::registration_scenes().into_iter().enumerate() {
        let case = cases::case(&cloud, &cases::STANDARD, seed as u64);
        let (source, target, voxel) = downsampled(&case);
        let fgr = FastGlobalRegistration::new(voxel)
            .normal_radius(2.0 * voxel)
            .normal_max_neighbors(30)
            .feature_radius(5.0 * voxel)
            .feature_max_neighbors(100);
        let teaser = TeaserPlusPlus::new(0.75 * voxel)
            .normal_radius(2.0 * voxel)
            .normal_max_neighbors(30)
            .feature_radius(5.0 * voxel)
            .feature_max_neighbors(100);
        let found: [(&str, Option<Motion>); 2] = [
            (
                "FGR",
                source
                    .register_fast_global(&target, &fgr)
                    .ok()
                    .map(|fit| fit.transformation),
            ),
            (
                "TEASER++",
                source
                    .register_teaser(&target, &teaser)
                    .ok()
                    .map(|fit| fit.registration.transformation),
            ),
        ];
        for (method, motion) in found {
            let (degrees, shift) = motion.map_or((f64::INFINITY, f64::INFINITY), |motion| {
                cases::errors(&case, &motion.isometry())
            });
            let pass = degrees <= 2.0 && shift <= 0.02;
            eprintln!(
                "{name:40} {method:8}: {degrees:7.3} deg, {:7.3}% of the extent{}",
                shift * 100.0,
                if pass { "" } else { "  (outside)" }
            );
            if pass {
                passed.push((name.clone(), method));
            } else if PASSING.contains(&name.as_str()) {
                failures.push(format!("{name} {method}: {degrees} deg, {shift} of the extent"));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
    assert!(passed.len() >= 2 * PASSING.len(), "{passed:?}");
}
