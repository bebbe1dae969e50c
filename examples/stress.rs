//! Scale run: generates a cloud with normals and colours (100M points by
//! default), saves and loads it, and runs projection, the proximity filter and
//! plane segmentation on it, printing each step's time and the process's peak
//! memory (VmHWM) against the bytes the clouds in play hold. Exits non-zero if
//! the peak ever exceeds 1.5x those bytes.
//!
//! ```sh
//! cargo run --release --example stress -- [--points N] [--dir FOLDER]
//! ```

use std::path::PathBuf;
use std::time::Instant;

use nalgebra::Vector3;
use vitreous::{Plane, PlaneSegmentation, PointCloud, synthetic};

/// Bytes a cloud's buffers hold.
fn bytes_of(cloud: &PointCloud) -> u64 {
    let per_point = 12 + cloud.normals().map_or(0, |_| 12) + cloud.colors().map_or(0, |_| 3);
    (cloud.len() * per_point) as u64
}

/// The process's peak resident memory so far, from /proc/self/status.
fn peak_bytes() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|line| line.strip_prefix("VmHWM:"))
        .and_then(|rest| rest.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        .map_or(0, |kib| kib * 1024)
}

/// Logs steps and tracks the largest bytes-in-play seen.
struct Report {
    most_in_play: u64,
    worst_ratio: f64,
}

impl Report {
    fn step(&mut self, name: &str, start: Instant, in_play: u64) {
        self.most_in_play = self.most_in_play.max(in_play);
        let peak = peak_bytes();
        let ratio = peak as f64 / self.most_in_play as f64;
        self.worst_ratio = self.worst_ratio.max(ratio);
        let gib = |b: u64| b as f64 / f64::from(1u32 << 30);
        println!(
            "{name:<28} {:>9.2?}   peak {:>6.2} GiB   clouds in play {:>6.2} GiB   ratio {ratio:.2}",
            start.elapsed(),
            gib(peak),
            gib(self.most_in_play)
        );
    }
}

fn main() -> vitreous::Result<()> {
    let mut points = 100_000_000usize;
    let mut dir = std::env::temp_dir();
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        match (flag.as_str(), args.next()) {
            ("--points", Some(value)) => points = value.parse().expect("--points takes a whole number"),
            ("--dir", Some(value)) => dir = PathBuf::from(value),
            _ => panic!("usage: stress [--points N] [--dir FOLDER]"),
        }
    }
    let path = dir.join(format!("vitreous-stress-{points}.ply"));
    let mut report = Report {
        most_in_play: 1,
        worst_ratio: 0.0,
    };

    let start = Instant::now();
    let cloud = synthetic::tabletop_cans(points, 1);
    let cloud = cloud.with_normals(vec![Vector3::new(0.0, 0.57, 0.82); points])?;
    report.step("generate", start, bytes_of(&cloud));

    let start = Instant::now();
    vitreous::io::save_point_cloud(&cloud, &path)?;
    report.step("save (binary)", start, bytes_of(&cloud));

    let start = Instant::now();
    let loaded = vitreous::io::load_point_cloud(&path)?;
    report.step(
        "load (default options)",
        start,
        bytes_of(&cloud) + bytes_of(&loaded),
    );
    assert_eq!(
        loaded.len(),
        cloud.len(),
        "the synthetic scene holds no duplicates"
    );
    drop(cloud);
    std::fs::remove_file(&path).ok();

    let table = Plane::from_coefficients(synthetic::TABLE_PLANE)?;
    let start = Instant::now();
    let projected = loaded.project_onto_plane(&table, None)?;
    report.step(
        "project_onto_plane",
        start,
        bytes_of(&loaded) + bytes_of(&projected),
    );
    drop(projected);

    let start = Instant::now();
    let near = loaded.filter_by_plane_distance(&table, 4.0)?;
    report.step(
        "filter_by_plane_distance",
        start,
        bytes_of(&loaded) + bytes_of(&near),
    );
    drop(near);

    let start = Instant::now();
    let fit = loaded.segment_plane(&PlaneSegmentation::new(4.0).confidence(0.999))?;
    let index_bytes = (fit.inliers.len() * std::mem::size_of::<usize>()) as u64;
    report.step("segment_plane", start, bytes_of(&loaded) + index_bytes);
    println!(
        "segmented {} inliers, plane {:?}",
        fit.inliers.len(),
        fit.plane.coefficients()
    );

    let start = Instant::now();
    let flat = loaded.into_projected_onto_plane(&fit.plane, None)?;
    report.step("into_projected_onto_plane", start, bytes_of(&flat) + index_bytes);

    println!("worst peak / clouds in play: {:.2}", report.worst_ratio);
    if report.worst_ratio > 1.5 {
        eprintln!("peak memory exceeded 1.5x the clouds in play");
        std::process::exit(1);
    }
    Ok(())
}
