//! Hostile headers and truncated files: every one gives an `Error` promptly,
//! and no load reserves more than a small multiple of the input's size
//! (measured with a counting global allocator).

mod common;
#[path = "common/counting_allocator.rs"]
mod counting_allocator;

use std::sync::Mutex;
use std::time::{Duration, Instant};

use vitreous::io::{LoadOptions, parse_point_cloud};

/// One test at a time: the tests of this file share the counters, and one
/// test's inputs must not count against another's measurement.
static MEASURING: Mutex<()> = Mutex::new(());

/// Takes the measuring lock and warms the thread pool up (its first use
/// allocates a few MB once), so that measurements see only the load.
fn exclusive() -> std::sync::MutexGuard<'static, ()> {
    let guard = MEASURING.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let warm_up = format!("ply\nformat ascii 1.0\nelement vertex 1\n{XYZ}end_header\n1 2 3\n");
    parse_point_cloud(warm_up.as_bytes(), &LoadOptions::default()).unwrap();
    guard
}

/// Parses `bytes`, returning the result's error text (if any), the peak of
/// bytes allocated meanwhile above what was live before, and the time taken.
fn measure(bytes: &[u8]) -> (Option<String>, usize, Duration) {
    let start = Instant::now();
    let (result, peak) = counting_allocator::peak_during(|| {
        parse_point_cloud(bytes, &LoadOptions::default())
            .err()
            .map(|e| e.to_string())
    });
    (result, peak, start.elapsed())
}

/// The budget: a small multiple of the input plus a fixed allowance for the
/// thread pool and header bookkeeping.
fn budget(input_len: usize) -> usize {
    8 * input_len + (1 << 20)
}

const XYZ: &str = "property float x\nproperty float y\nproperty float z\n";

#[test]
fn hostile_headers_fail_promptly_within_budget() {
    let _alone = exclusive();
    let header =
        |format: &str, body: &str| format!("ply\nformat {format} 1.0\n{body}end_header\n").into_bytes();
    let mut cases: Vec<(&str, Vec<u8>)> = Vec::new();
    for format in ["ascii", "binary_little_endian", "binary_big_endian"] {
        cases.push((
            "4e9 vertices",
            header(format, &format!("element vertex 4000000000\n{XYZ}")),
        ));
        cases.push((
            "count above u64",
            header(format, &format!("element vertex 99999999999999999999999\n{XYZ}")),
        ));
        cases.push((
            "negative count",
            header(format, &format!("element vertex -5\n{XYZ}")),
        ));
        cases.push((
            "list of a list",
            header(
                format,
                &format!("element vertex 1\n{XYZ}property list uchar list uchar int l\n"),
            ),
        ));
        let mut list = header(
            format,
            &format!("element vertex 1\n{XYZ}element face 1\nproperty list uint int v\n"),
        );
        list.extend_from_slice(if format == "ascii" {
            b"0 0 0\n4294967295 1 2 3\n".as_slice()
        } else {
            &[0; 12]
        });
        list.extend_from_slice(if format == "binary_big_endian" {
            &[0xff, 0xff, 0xff, 0xff]
        } else {
            &[0xff; 4]
        });
        cases.push(("list of 2^32-1 items", list));
        let mut zero_size = header(
            format,
            &format!("element nothing 4000000000\nelement vertex 1\n{XYZ}"),
        );
        zero_size.extend_from_slice(if format == "ascii" {
            b"1 2 3\n".as_slice()
        } else {
            &[0; 12]
        });
        cases.push(("billions of zero-size rows", zero_size));
    }
    let mut long_line = b"ply\nformat ascii 1.0\ncomment ".to_vec();
    long_line.resize(64 << 20, b'a');
    long_line.extend_from_slice(b"\nelement vertex 0\nend_header\n");
    cases.push(("a 64 MB header line", long_line));
    for (name, bytes) in &cases {
        let (error, peak, elapsed) = measure(bytes);
        assert!(elapsed < Duration::from_secs(2), "{name}: took {elapsed:?}");
        assert!(
            peak <= budget(bytes.len()),
            "{name}: {peak} bytes for a {}-byte input",
            bytes.len()
        );
        if *name != "billions of zero-size rows" {
            assert!(error.is_some(), "{name}: no error");
        }
    }
}

#[test]
fn every_truncation_of_corpus_files_is_handled_within_budget() {
    let _alone = exclusive();
    let names = [
        "ply-rs-fork/tetrahedron_little_endian.ply",
        "ply-rs-fork/colors_normals_cameras.ply",
        "tinyply/icosahedron_ascii.ply",
        "assimp/cube_binary.ply",
        "draco/test_pos_color_big_endian.ply",
    ];
    for name in names {
        let Some(path) = common::shared_data(&format!("ply-corpus/{name}")) else {
            return;
        };
        let bytes = std::fs::read(path).unwrap();
        for cut in 0..bytes.len() {
            let (_, peak, elapsed) = measure(&bytes[..cut]);
            assert!(
                elapsed < Duration::from_secs(1),
                "{name} cut at {cut}: {elapsed:?}"
            );
            assert!(peak <= budget(cut), "{name} cut at {cut}: {peak} bytes");
        }
    }
}

#[test]
fn a_real_scan_loads_within_a_small_multiple_of_its_size() {
    let _alone = exclusive();
    let Some(path) = common::shared_data("real/open3d/frag_115.ply") else {
        return;
    };
    let bytes = std::fs::read(path).unwrap();
    let (error, peak, _) = measure(&bytes);
    assert!(error.is_none(), "{error:?}");
    assert!(
        peak <= 3 * bytes.len(),
        "{peak} bytes for a {}-byte file",
        bytes.len()
    );
}

#[test]
fn hostile_mesh_files_fail_within_budget_and_real_meshes_load_in_a_small_multiple() {
    let _alone = exclusive();
    let measure_mesh = |bytes: &[u8]| {
        counting_allocator::peak_during(|| vitreous::io::parse_mesh(bytes).err().map(|e| e.to_string()))
    };
    for format in ["ascii", "binary_little_endian", "binary_big_endian"] {
        for faces in ["element face 4000000000", "element face 3"] {
            let mut file = format!(
                "ply\nformat {format} 1.0\nelement vertex 3\n{XYZ}{faces}\nproperty list uint int vertex_indices\nend_header\n"
            )
            .into_bytes();
            // Three vertices, then one face claiming 2^32 - 1 corners.
            file.extend_from_slice(if format == "ascii" {
                b"0 0 0\n1 0 0\n0 1 0\n4294967295 0 1 2\n"
            } else {
                &[0; 36]
            });
            file.extend_from_slice(&[0xff; 16]);
            let (error, peak) = measure_mesh(&file);
            assert!(error.is_some(), "{format} {faces}");
            assert!(peak <= budget(file.len()), "{format} {faces}: {peak} bytes");
        }
    }
    let mut ring = vitreous::TriangleMesh::torus(3.0, 1.0, 300, 200).unwrap();
    ring.compute_vertex_normals();
    for format in [
        vitreous::io::PlyFormat::Ascii,
        vitreous::io::PlyFormat::BinaryLittleEndian,
    ] {
        let mut bytes = Vec::new();
        vitreous::io::write_mesh(&ring, &mut bytes, format).unwrap();
        let (error, peak) = measure_mesh(&bytes);
        assert!(error.is_none(), "{error:?}");
        assert!(
            peak <= 3 * bytes.len(),
            "{peak} bytes for a {}-byte {format:?} file",
            bytes.len()
        );
    }
}
