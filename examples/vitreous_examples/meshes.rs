//! The mesh primitives' entries: each builds the SDK docs' shape (the input
//! cloud is not read) and logs its size, area and volume; `--output` saves
//! the mesh's vertices with their normals.

use vitreous::{IDENTITY, PointCloud, Result, TriangleMesh};

use crate::{CANS, Entry, cloud_with_message};

pub const ENTRIES: &[Entry] = &[
    Entry {
        name: "create_cylinder_mesh",
        sample: CANS,
        run: |_| {
            described(vitreous::create_cylinder_mesh(
                0.01, 0.02, 20, 4, true, 1e-6, IDENTITY, true,
            )?)
        },
    },
    Entry {
        name: "create_plane_mesh",
        sample: CANS,
        run: |_| described(vitreous::create_plane_mesh(IDENTITY, 1.0, 1.0, 0.01, true)?),
    },
    Entry {
        name: "create_sphere_mesh",
        sample: CANS,
        run: |_| described(vitreous::create_sphere_mesh(IDENTITY, 0.01, 20, true)?),
    },
    Entry {
        name: "create_torus_mesh",
        sample: CANS,
        run: |_| described(vitreous::create_torus_mesh(IDENTITY, 0.01, 0.005, 20, 10, true)?),
    },
];

/// The mesh's vertices and normals as a cloud, with its size, area and volume.
fn described(mesh: TriangleMesh) -> Result<crate::Outcome> {
    let message = format!(
        "{} vertices, {} triangles, watertight {}, area {:.6e}, volume {:.6e}",
        mesh.len(),
        mesh.triangle_count(),
        mesh.is_watertight(),
        mesh.surface_area(),
        mesh.volume()?
    );
    let normals = mesh.vertex_normals().map(<[_]>::to_vec);
    let cloud = PointCloud::from_parts(mesh.vertices().to_vec(), normals, None)?;
    Ok(cloud_with_message(message, cloud))
}
