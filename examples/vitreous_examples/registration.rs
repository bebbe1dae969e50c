//! Registration skills' entries: each registers a moved copy of the scene
//! (the part nearest the sensor cropped away, as a second view would miss
//! it) back onto the scene, and shows both overlaid: the scene in blue, the
//! copy moved by the result in orange.

use nalgebra::{Isometry3, Vector3};
use vitreous::{Motion, PointCloud, Result};

use crate::{CANS, ENGINE, Entry, Outcome, cloud_with_message};

const EYE: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// The scene's copy moved by the inverse of `truth` (so `truth` carries it
/// back), without its nearest tenth along z.
fn moved_copy(scene: &PointCloud, truth: &Isometry3<f64>) -> Result<PointCloud> {
    let mut depths: Vec<f32> = scene.positions().iter().map(|p| p.z).collect();
    depths.sort_by(f32::total_cmp);
    let near = depths[depths.len() / 10];
    let kept: Vec<usize> = (0..scene.len())
        .filter(|&i| scene.positions()[i].z >= near)
        .collect();
    let view = PointCloud::new(scene.select(&kept)?.positions().to_vec());
    view.transformed(&Motion::Rigid(truth.inverse()).affine())
}

/// The scene in blue and `source` moved by `rows` in orange, with a line
/// saying how far `rows` is from `truth`.
fn overlay(
    scene: &PointCloud,
    source: &PointCloud,
    rows: [[f64; 4]; 4],
    truth: &Isometry3<f64>,
) -> Result<Outcome> {
    let found = Motion::from_rows(rows)?;
    let moved = source.transformed(&found.affine())?;
    let error = found.isometry().inverse() * truth;
    let both = PointCloud::new(
        scene
            .positions()
            .iter()
            .chain(moved.positions())
            .copied()
            .collect(),
    );
    let colors = (0..both.len())
        .map(|i| {
            if i < scene.len() {
                [60, 120, 230]
            } else {
                [250, 140, 30]
            }
        })
        .collect();
    Ok(cloud_with_message(
        format!(
            "off the true motion by {:.3} degrees and {:.2} mm; translation {:.1}, {:.1}, {:.1}",
            error.rotation.angle().to_degrees(),
            error.translation.vector.norm(),
            rows[0][3],
            rows[1][3],
            rows[2][3]
        ),
        both.with_colors(colors)?,
    ))
}

/// A small motion: 4 degrees about a tilted axis and 12 mm.
fn small_motion() -> Isometry3<f64> {
    Isometry3::new(
        Vector3::new(8.0, -6.0, 5.0),
        Vector3::new(0.4, 0.3, 1.0).normalize() * 4f64.to_radians(),
    )
}

/// A large motion: 40 degrees about a tilted axis through the centroid,
/// and 30 mm.
fn large_motion(scene: &PointCloud) -> Result<Isometry3<f64>> {
    let centre = scene.centroid()?.coords.cast::<f64>();
    let turn = nalgebra::UnitQuaternion::from_scaled_axis(
        Vector3::new(0.3, -0.4, 1.0).normalize() * 40f64.to_radians(),
    );
    Ok(Isometry3::from_parts(
        (centre + Vector3::new(30.0, 0.0, 0.0) - turn * centre).into(),
        turn,
    ))
}

/// The voxel (1.5% of the target's bounding-box diagonal, as Open3D's
/// registration tutorial sizes it) and both clouds' positions downsampled
/// by it. The sample's normals are left behind so that both clouds' normals
/// are estimated alike: FPFH depends on how normals are oriented.
fn downsampled(source: &PointCloud, target: &PointCloud) -> Result<(f64, PointCloud, PointCloud)> {
    let target = &PointCloud::new(target.positions().to_vec());
    let aabb = vitreous::calculate_axis_aligned_bounding_box(target)?;
    let voxel = 0.015 * aabb.extent().norm();
    Ok((
        voxel,
        vitreous::filter_point_cloud_using_voxel_downsampling(source, voxel)?,
        vitreous::filter_point_cloud_using_voxel_downsampling(target, voxel)?,
    ))
}

pub const ENTRIES: &[Entry] = &[
    Entry {
        name: "register_point_clouds_using_centroid_translation",
        sample: ENGINE,
        run: |cloud| {
            let truth = Isometry3::translation(40.0, -25.0, 10.0);
            let source = moved_copy(cloud, &truth)?;
            let rows = vitreous::register_point_clouds_using_centroid_translation(&source, cloud, EYE)?;
            overlay(cloud, &source, rows, &truth)
        },
    },
    Entry {
        name: "register_point_clouds_using_point_to_point_icp",
        sample: CANS,
        run: |cloud| {
            let truth = small_motion();
            let source = moved_copy(cloud, &truth)?;
            // Millimetres: pairs within 20 mm, the identity below half the
            // points paired.
            let rows = vitreous::register_point_clouds_using_point_to_point_icp(
                &source, cloud, EYE, 50, 20.0, false, 0.5,
            )?;
            overlay(cloud, &source, rows, &truth)
        },
    },
    Entry {
        name: "register_point_clouds_using_point_to_plane_icp",
        sample: CANS,
        run: |cloud| {
            let truth = small_motion();
            let source = moved_copy(cloud, &truth)?;
            // Target normals from 30 points within 15 mm; Tukey's kernel at
            // 3 mm, so pairs far off their plane do not pull.
            let rows = vitreous::register_point_clouds_using_point_to_plane_icp(
                &source,
                cloud,
                EYE,
                50,
                20.0,
                30,
                15.0,
                true,
                "tukey_loss",
                3.0,
            )?;
            overlay(cloud, &source, rows, &truth)
        },
    },
    Entry {
        name: "register_point_clouds_using_rotation_sampler_icp",
        sample: ENGINE,
        run: |cloud| {
            // Turned 100 degrees about the vertical through the parts'
            // centre: beyond ICP's reach, found by sampling the turn every
            // 30 degrees after bringing the centroids together.
            let centre = cloud.centroid()?.coords;
            let turn = nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 100f64.to_radians());
            let truth = Isometry3::from_parts((centre - turn * centre).into(), turn);
            let source = moved_copy(cloud, &truth)?;
            let start = vitreous::register_point_clouds_using_centroid_translation(&source, cloud, EYE)?;
            let rows = vitreous::register_point_clouds_using_rotation_sampler_icp(
                &source, cloud, start, 20.0, 20.0, 30.0, 0.0, 1.0, 0.0, 1.0, 0.0, 360.0, 0.9, 0.5, 50, 10.0,
                false,
            )?;
            overlay(cloud, &source, rows, &truth)
        },
    },
    Entry {
        name: "register_point_clouds_using_cuboid_translation_sampler_icp",
        sample: ENGINE,
        run: |cloud| {
            // Shifted 60 mm along x: pairs within 10 mm miss from the
            // identity, so starts every 30 mm along x are tried.
            let truth = Isometry3::translation(60.0, 0.0, 0.0);
            let source = moved_copy(cloud, &truth)?;
            let rows = vitreous::register_point_clouds_using_cuboid_translation_sampler_icp(
                &source, cloud, EYE, 30.0, -90.0, 90.0, -1.0, 1.0, -1.0, 1.0, 0.9, 0.5, 50, 10.0, false,
            )?;
            overlay(cloud, &source, rows, &truth)
        },
    },
    Entry {
        name: "register_point_clouds_using_fast_global_registration",
        sample: ENGINE,
        run: |cloud| {
            // Turned 40 degrees: no start near the answer is needed. Both
            // clouds downsampled first, every size following the voxel.
            let truth = large_motion(cloud)?;
            let source = moved_copy(cloud, &truth)?;
            let (voxel, source_down, target_down) = downsampled(&source, cloud)?;
            let rows = vitreous::register_point_clouds_using_fast_global_registration(
                &source_down,
                &target_down,
                EYE,
                2.0 * voxel,
                30,
                5.0 * voxel,
                100,
                0.3,
                voxel,
            )?;
            overlay(cloud, &source, rows, &truth)
        },
    },
    Entry {
        name: "register_point_clouds_using_teaserplusplus",
        sample: ENGINE,
        run: |cloud| {
            // The same turn, inliers within three quarters of a voxel.
            let truth = large_motion(cloud)?;
            let source = moved_copy(cloud, &truth)?;
            let (voxel, source_down, target_down) = downsampled(&source, cloud)?;
            let rows = vitreous::register_point_clouds_using_teaserplusplus(
                &source_down,
                &target_down,
                EYE,
                2.0 * voxel,
                30,
                5.0 * voxel,
                100,
                false,
                true,
                true,
                0.95,
                1000,
                0.75 * voxel,
                1.0,
                false,
                1.4,
                100,
                1e-12,
            )?;
            overlay(cloud, &source, rows, &truth)
        },
    },
];
