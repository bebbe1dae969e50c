//! Cleans a scan before registration or meshing: drops the statistical
//! outliers (flying pixels, stray returns), then thins it to one point per
//! voxel, timing each step.
//!
//! `cargo run --release --example clean_and_downsample -- [input.ply] [voxel size] [output.ply]`
//! (defaults: the shipped `data/engine_parts_0.ply`, 2 scene units, and
//! `clean.ply` in the system's temporary folder).

use std::path::PathBuf;
use std::time::Instant;

use vitreous::{OutlierRemoval, io};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let input = args.next().map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/engine_parts_0.ply"),
        PathBuf::from,
    );
    let voxel_size: f64 = args.next().map_or(Ok(2.0), |text| text.parse())?;
    let output = args
        .next()
        .map_or_else(|| std::env::temp_dir().join("clean.ply"), PathBuf::from);

    let start = Instant::now();
    let scan = io::load_point_cloud(&input)?;
    println!("loaded {} points in {:.2?}", scan.len(), start.elapsed());

    let start = Instant::now();
    let clean = scan.remove_statistical_outliers(&OutlierRemoval::new(20, 2.0))?;
    println!(
        "kept {} points ({} outliers) in {:.2?}",
        clean.len(),
        scan.len() - clean.len(),
        start.elapsed()
    );

    let start = Instant::now();
    let thin = clean.voxel_downsample(voxel_size)?;
    println!("{} voxels of {voxel_size} in {:.2?}", thin.len(), start.elapsed());

    io::save_point_cloud(&thin, &output)?;
    println!("saved to {}", output.display());
    Ok(())
}
