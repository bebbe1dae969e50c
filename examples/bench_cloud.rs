//! Writes the plane benches' 1M-point tabletop scene (positions only, seed 1)
//! as a binary PLY, for the C reference kernels in `benches/c_reference/`.
//!
//! `cargo run --release --example bench_cloud -- <file.ply>`

use vitreous::io::{self, PlyFormat};
use vitreous::{PointCloud, synthetic};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).ok_or("usage: bench_cloud <file.ply>")?;
    let scene = PointCloud::new(synthetic::tabletop_cans(1_000_000, 1).into_parts().0);
    io::save_point_cloud_with_options(&scene, &path, PlyFormat::BinaryLittleEndian)?;
    println!("wrote {} points to {path}", scene.len());
    Ok(())
}
