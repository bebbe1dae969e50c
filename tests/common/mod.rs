//! Helpers shared by the integration tests.

#![allow(dead_code)]

use std::path::PathBuf;

pub mod fpfh_definition;

/// `../shared/data/<relative>`, or `None` (with a message) when the shared
/// data is not beside the repository. Under CI (`CI` set) its absence fails
/// the test instead.
pub fn shared_data(relative: &str) -> Option<PathBuf> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data")
        .join(relative);
    if path.exists() {
        return Some(path);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "{} is missing: CI must have ../shared/data beside the repository",
        path.display()
    );
    eprintln!("skipping: {} is not present", path.display());
    None
}

/// Whether `python3` can import `modules` (comma-separated), as the tests
/// that compare against independent Python references need; `.ci/run`
/// installs them, so under CI (`CI` set) their absence fails the test.
pub fn python_has(modules: &str) -> bool {
    let found = std::process::Command::new("python3")
        .args(["-c", &format!("import {modules}")])
        .status()
        .is_ok_and(|status| status.success());
    assert!(
        found || std::env::var_os("CI").is_none(),
        "CI must have python3 with {modules}"
    );
    if !found {
        eprintln!("skipping: python3 cannot import {modules} (see README.md for the pip line)");
    }
    found
}

use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use vitreous::PointCloud;

/// Finite f32 coordinates of mixed magnitude, up to `scale`.
pub fn coordinate(scale: f32) -> impl Strategy<Value = f32> {
    prop_oneof![-scale..scale, -1.0f32..1.0, Just(0.0f32)]
}

/// Clouds of up to `max_len` finite points with random attribute sets.
pub fn cloud(max_len: usize, scale: f32) -> impl Strategy<Value = PointCloud> {
    let point =
        (coordinate(scale), coordinate(scale), coordinate(scale)).prop_map(|(x, y, z)| Point3::new(x, y, z));
    (
        prop::collection::vec(point, 0..max_len),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(positions, with_normals, with_colors)| {
            let n = positions.len();
            let normals = with_normals.then(|| (0..n).map(|i| Vector3::new(i as f32, 1.0, -1.0)).collect());
            let colors = with_colors.then(|| (0..n).map(|i| [i as u8, (i / 256) as u8, 7]).collect());
            PointCloud::from_parts(positions, normals, colors).unwrap()
        })
}

/// Plane coefficients `[a, b, c, d]` with a normal far from zero, unnormalised.
pub fn plane_coefficients(offset_scale: f64) -> impl Strategy<Value = [f64; 4]> {
    (
        -1.0f64..1.0,
        -1.0f64..1.0,
        -1.0f64..1.0,
        -offset_scale..offset_scale,
        0.01f64..100.0,
    )
        .prop_filter("normal far from zero", |(a, b, c, _, _)| {
            a * a + b * b + c * c > 0.01
        })
        .prop_map(|(a, b, c, d, k)| [a * k, b * k, c * k, d * k])
}

/// The f64 reference: unit normal and offset of `coefficients`.
pub fn reference_plane(coefficients: [f64; 4]) -> ([f64; 3], f64) {
    let [a, b, c, d] = coefficients;
    let length = (a * a + b * b + c * c).sqrt();
    ([a / length, b / length, c / length], d / length)
}

/// f64 signed distance of an f32 point to the reference plane.
pub fn reference_distance(plane: &([f64; 3], f64), p: &Point3<f32>) -> f64 {
    let ([a, b, c], d) = *plane;
    a * f64::from(p.x) + b * f64::from(p.y) + c * f64::from(p.z) + d
}

/// Runs `f` inside a rayon pool of `threads` threads.
pub fn with_threads<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> R {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

/// Every byte of a cloud, for comparing results bit for bit.
pub fn cloud_bytes(cloud: &PointCloud) -> Vec<u32> {
    let mut bits: Vec<u32> = cloud
        .positions()
        .iter()
        .flat_map(|p| p.iter().map(|v| v.to_bits()))
        .collect();
    if let Some(normals) = cloud.normals() {
        bits.extend(normals.iter().flat_map(|n| n.iter().map(|v| v.to_bits())));
    }
    if let Some(colors) = cloud.colors() {
        bits.extend(colors.iter().map(|c| u32::from_le_bytes([c[0], c[1], c[2], 0])));
    }
    bits
}

/// Writes the positions of `cloud` to `path` as little-endian f32 triples,
/// the input of the Python reference scripts.
pub fn write_positions_f32(cloud: &PointCloud, path: &std::path::Path) {
    let bytes: Vec<u8> = cloud
        .positions()
        .iter()
        .flat_map(|p| [p.x, p.y, p.z])
        .flat_map(f32::to_le_bytes)
        .collect();
    std::fs::write(path, bytes).unwrap();
}

/// Runs `tests/scripts/<script>` with `args` under `python3`, failing the
/// test with its error output unless it succeeds; its standard output.
pub fn run_python_script(script: &str, args: &[&std::ffi::OsStr]) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scripts")
        .join(script);
    let output = std::process::Command::new("python3")
        .arg(path)
        .args(args)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).unwrap()
}

/// The scans, thinned to at most about 20,000 points (registration is
/// judged on the geometry, not on the point count), positions only.
pub fn registration_scenes() -> Vec<(String, PointCloud)> {
    let thinned = |cloud: PointCloud| {
        let step = cloud.len().div_ceil(20_000).max(1);
        PointCloud::new(cloud.every_nth(step).unwrap().positions().to_vec())
    };
    let mut scenes = Vec::new();
    for name in [
        "assimp/pond.0.ply",
        "lidar/small_gicp_source.ply",
        "lidar/small_gicp_target.ply",
        "open3d/frag_115.ply",
        "open3d/livingroom1_fragment_002.ply",
        "pcl_table/table_remove_plane.ply",
        "pcl_table/table_voxel_down.ply",
        "stanford_bunny/bun000.ply",
        "stanford_bunny/bun045.ply",
        "stanford_bunny/bun_zipper.ply",
        "stanford_bunny/bun_zipper_res4.ply",
    ] {
        if let Some(path) = shared_data(&format!("real/{name}")) {
            scenes.push((
                name.to_string(),
                thinned(vitreous::io::load_point_cloud(path).unwrap()),
            ));
        }
    }
    for (name, cloud) in vitreous::synthetic::sample_scenes() {
        scenes.push((name.to_string(), thinned(cloud)));
    }
    scenes
}
