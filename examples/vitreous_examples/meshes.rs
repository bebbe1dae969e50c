//! The mesh entries: the primitives build the SDK docs' shape (the input
//! cloud is not read) and log its size, area and volume, `--output` saving
//! the mesh's vertices with their normals and `--render` drawing its
//! triangles; the sampling, base-removal and grasp entries work on the
//! shipped `data/can_mesh.ply`, the convex-hull and Poisson entries on the
//! input cloud.

use vitreous::{IDENTITY, NormalEstimation, NormalOrientation, PointCloud, Result, TriangleMesh};

use crate::{CANS, Entry, cloud_only, cloud_with_message, mesh_with_message};

pub const ENTRIES: &[Entry] = &[
    Entry {
        name: "create_cylinder_mesh",
        sample: CANS,
        run: |_| {
            described(
                vitreous::create_cylinder_mesh(0.01, 0.02, 20, 4, true, 1e-6, IDENTITY, true)?,
                false,
            )
        },
    },
    Entry {
        name: "create_plane_mesh",
        sample: CANS,
        run: |_| {
            described(
                vitreous::create_plane_mesh(IDENTITY, 1.0, 1.0, 0.01, true)?,
                false,
            )
        },
    },
    Entry {
        name: "create_sphere_mesh",
        sample: CANS,
        run: |_| described(vitreous::create_sphere_mesh(IDENTITY, 0.01, 20, true)?, false),
    },
    Entry {
        name: "create_torus_mesh",
        sample: CANS,
        run: |_| {
            described(
                vitreous::create_torus_mesh(IDENTITY, 0.01, 0.005, 20, 10, true)?,
                false,
            )
        },
    },
    Entry {
        name: "convert_mesh_to_point_cloud",
        sample: CANS,
        run: |_| {
            let even =
                vitreous::convert_mesh_to_point_cloud(&shipped_can()?, 1000, "poisson_disk", 5, None, false)?;
            Ok(cloud_only(even, "Sampled (Poisson disk)"))
        },
    },
    Entry {
        name: "filter_mesh_using_cylinder_base_removal",
        sample: CANS,
        run: |_| {
            let can = shipped_can()?;
            let open = vitreous::filter_mesh_using_cylinder_base_removal(&can, 0.001, true)?;
            let message = format!(
                "{} of {} vertices, {} of {} triangles left, watertight {}",
                open.len(),
                can.len(),
                open.triangle_count(),
                can.triangle_count(),
                open.is_watertight()
            );
            mesh_with_message(message, open, false)
        },
    },
    Entry {
        name: "reconstruct_mesh_using_convex_hull",
        sample: CANS,
        run: |cloud| described(vitreous::reconstruct_mesh_using_convex_hull(cloud, false)?, true),
    },
    Entry {
        name: "generate_grasps_using_antipodal_sampler",
        sample: CANS,
        run: |_| {
            // The shipped can, 3 cm across, standing upright, grasped from
            // above (the default approach) by a gripper opening to 4 cm.
            let can = shipped_can()?;
            let (poses, scores, candidates) = vitreous::generate_grasps_using_antipodal_sampler(
                &can, 20, IDENTITY, -0.95, 0.04, 0.005, 1_000, None, None, 20.0, 1.0, 0.0, None, 0.0, 180.0,
            )?;
            let message = format!(
                "{} grasps, costs {:.4} to {:.4}, first TCP at {:?}",
                poses.len(),
                scores.first().copied().unwrap_or(0.0),
                scores.last().copied().unwrap_or(0.0),
                poses.first().map(|pose| [pose[0][3], pose[1][3], pose[2][3]])
            );
            let contacts = candidates
                .iter()
                .flat_map(|c| [c[0], c[1]])
                .map(|p| p.map(|v| v as f32).into())
                .collect();
            Ok(cloud_with_message(message, PointCloud::new(contacts)))
        },
    },
    Entry {
        name: "reconstruct_mesh_using_poisson",
        sample: CANS,
        run: |cloud| {
            // The scan has no normals: estimated from 30 neighbours each,
            // signed consistently along a spanning tree (the cans' far
            // sides, which a sensor would not see, face away from it).
            let consistent = NormalOrientation::ConsistentTangentPlane { neighbors: 10 };
            let oriented = cloud.estimate_normals(&NormalEstimation::new().orientation(consistent))?;
            let surface = vitreous::reconstruct_mesh_using_poisson(&oriented, 8, 0, 1.05)?;
            let message = format!(
                "{} vertices, {} triangles, area {:.6e}, watertight {} (trimmed where the scan saw nothing)",
                surface.len(),
                surface.triangle_count(),
                surface.surface_area(),
                surface.is_watertight()
            );
            mesh_with_message(message, surface, true)
        },
    },
    Entry {
        name: "filter_point_cloud_using_mesh_convex_hull",
        sample: CANS,
        run: |cloud| {
            // A sphere of a fifth of the cloud's extent at its centroid,
            // grown by 1% of the extent: the points around it are kept.
            let aabb = cloud.axis_aligned_bounding_box()?;
            let extent = (aabb.max() - aabb.min()).norm();
            let centre = cloud.centroid()?;
            let mut pose = IDENTITY;
            (0..3).for_each(|axis| pose[axis][3] = centre[axis]);
            let sphere = vitreous::create_sphere_mesh(IDENTITY, extent / 10.0, 20, false)?;
            let kept = vitreous::filter_point_cloud_using_mesh_convex_hull(
                cloud,
                &[sphere],
                Some(&[pose]),
                "exclude",
                extent / 100.0,
                1e-9,
            )?;
            Ok(cloud_only(kept, "Kept outside the sphere's hull:"))
        },
    },
];

/// The shipped sample mesh: a can 30 mm across and 100 mm tall, in metres.
fn shipped_can() -> Result<TriangleMesh> {
    vitreous::io::load_mesh(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/can_mesh.ply"))
}

/// The mesh's vertices and normals as a cloud, with its size, area and
/// volume; made from the input or not.
fn described(mesh: TriangleMesh, from_input: bool) -> Result<crate::Outcome> {
    let message = format!(
        "{} vertices, {} triangles, watertight {}, area {:.6e}, volume {:.6e}",
        mesh.len(),
        mesh.triangle_count(),
        mesh.is_watertight(),
        mesh.surface_area(),
        mesh.volume()?
    );
    mesh_with_message(message, mesh, from_input)
}
