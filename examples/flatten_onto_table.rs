//! Finds the table under a tabletop scan and flattens the scan onto it: the
//! first step of measuring what stands on a table from above.
//!
//! `cargo run --release --example flatten_onto_table -- [input.ply] [output.ply]`
//! (defaults: the shipped `data/can_vertical_3_downsampled.ply`, and
//! `flattened.ply` in the system's temporary folder).

use std::path::PathBuf;

use vitreous::{PlaneSegmentation, io};

fn main() -> vitreous::Result<()> {
    let mut args = std::env::args().skip(1);
    let input = args.next().map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/can_vertical_3_downsampled.ply"),
        PathBuf::from,
    );
    let output = args
        .next()
        .map_or_else(|| std::env::temp_dir().join("flattened.ply"), PathBuf::from);

    let scan = io::load_point_cloud(&input)?;
    // The table is the largest plane; points within 4 mm of it are its inliers.
    let table = scan.segment_plane(&PlaneSegmentation::new(4.0).confidence(0.999))?;
    let [a, b, c, d] = table.plane.coefficients();
    println!(
        "table {a:.4} x + {b:.4} y + {c:.4} z + {d:.2} = 0: {} of {} points",
        table.inliers.len(),
        scan.len()
    );

    // Everything that is not table, dropped straight down onto it.
    let above = scan.select(&vitreous::Partition::from_kept(table.inliers, scan.len()).removed)?;
    let flat = above.project_onto_plane(&table.plane, None)?;
    io::save_point_cloud(&flat, &output)?;
    println!(
        "{} points flattened onto the table, saved to {}",
        flat.len(),
        output.display()
    );
    Ok(())
}
