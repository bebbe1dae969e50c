//! vitreous' PLY output read by an independent reader, Python's plyfile.
//! `.ci/run` installs plyfile, so under CI this test must run; elsewhere it
//! skips with a message when Python or plyfile is missing.

use std::process::Command;

mod common;

use serde_json::Value;
use vitreous::PointCloud;
use vitreous::io::{self, PlyFormat};

fn plyfile_available() -> bool {
    common::python_has("plyfile, numpy")
}

fn column(columns: &Value, name: &str) -> Vec<u64> {
    columns[name]
        .as_array()
        .unwrap_or_else(|| panic!("no column {name}"))
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect()
}

#[test]
fn plyfile_reads_what_vitreous_writes_bit_for_bit() {
    if !plyfile_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let mut cloud = vitreous::synthetic::engine_parts(3_000, 21);
    let (mut positions, normals, colors) = cloud.into_parts();
    positions[0].x = f32::MIN_POSITIVE / 8.0;
    positions[1].y = -3.0e38;
    positions[2].z = 1.0e-38;
    cloud = PointCloud::from_parts(positions, normals, colors).unwrap();
    let formats = [
        PlyFormat::Ascii,
        PlyFormat::BinaryLittleEndian,
        PlyFormat::BinaryBigEndian,
    ];
    let paths: Vec<String> = formats
        .iter()
        .enumerate()
        .map(|(i, format)| {
            let path = dir.path().join(format!("out{i}.ply"));
            io::save_point_cloud_with_options(&cloud, &path, *format).unwrap();
            path.display().to_string()
        })
        .collect();
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/scripts/plyfile_dump.py");
    let output = Command::new("python3").arg(script).args(&paths).output().unwrap();
    assert!(
        output.status.success(),
        "plyfile failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let dumped: Value = serde_json::from_slice(&output.stdout).unwrap();
    for path in &paths {
        let columns = &dumped[path];
        let floats = |name: &str, values: Vec<f32>| {
            assert_eq!(
                column(columns, name),
                values.iter().map(|v| u64::from(v.to_bits())).collect::<Vec<_>>(),
                "{path} {name}"
            );
        };
        for (axis, name) in ["x", "y", "z"].into_iter().enumerate() {
            floats(name, cloud.positions().iter().map(|p| p[axis]).collect());
        }
        for (axis, name) in ["nx", "ny", "nz"].into_iter().enumerate() {
            floats(name, cloud.normals().unwrap().iter().map(|n| n[axis]).collect());
        }
        for (channel, name) in ["red", "green", "blue"].into_iter().enumerate() {
            let expected: Vec<u64> = cloud
                .colors()
                .unwrap()
                .iter()
                .map(|c| u64::from(c[channel]))
                .collect();
            assert_eq!(column(columns, name), expected, "{path} {name}");
        }
    }
}
