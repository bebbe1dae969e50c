//! Writes the sample scenes and mesh of `data/` from the crate's seeded
//! generator and primitives:
//! `cargo run --release --example make_sample_data [-- <output folder>]`.

use std::path::PathBuf;

fn main() -> vitreous::Result<()> {
    let folder = std::env::args().nth(1).map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data"),
        PathBuf::from,
    );
    std::fs::create_dir_all(&folder).map_err(|source| vitreous::Error::Io {
        path: folder.clone(),
        source,
    })?;
    for (name, cloud) in vitreous::synthetic::sample_scenes() {
        let path = folder.join(name);
        vitreous::io::save_point_cloud(&cloud, &path)?;
        println!("wrote {} ({} points)", path.display(), cloud.len());
    }
    let (name, mesh) = vitreous::synthetic::sample_mesh();
    let path = folder.join(name);
    vitreous::io::save_mesh(&mesh, &path)?;
    println!("wrote {} ({} triangles)", path.display(), mesh.triangle_count());
    Ok(())
}
