//! Malformed PLY input: every case gives an `Error` naming where it went
//! wrong, never a panic, and never reserves what the file cannot hold.

mod common;

use vitreous::io::{self, LoadOptions};

fn error_of(bytes: &[u8]) -> String {
    io::parse_point_cloud(bytes, &LoadOptions::default())
        .unwrap_err()
        .to_string()
}

const XYZ: &str = "property float x\nproperty float y\nproperty float z\n";

#[test]
fn header_errors_name_the_line() {
    let cases: [(String, &str); 8] = [
        (String::new(), "empty input"),
        ("plx\n".into(), "line 1: not a PLY file"),
        (
            "ply\nformat binary_middle_endian 1.0\nend_header\n".into(),
            "line 2: cannot parse 'format binary_middle_endian 1.0'",
        ),
        (
            "ply\nformat ascii 2.0\nelement vertex 0\nend_header\n".into(),
            "unsupported PLY version 2.0",
        ),
        (
            format!("ply\nformat ascii 1.0\nelement vertex 1\n{XYZ}"),
            "line 7: header ends without 'end_header'",
        ),
        ("ply\nelement vertex 1\nend_header\n".into(), "no format line"),
        (
            format!(
                "ply\nformat ascii 1.0\nelement vertex 1\n{XYZ}property list uchar list int bad\nend_header\n"
            ),
            "line 7: cannot parse",
        ),
        (
            format!("ply\nformat ascii 1.0\n{XYZ}end_header\n"),
            "line 3: cannot parse 'property float x'",
        ),
    ];
    for (text, expected) in cases {
        let error = error_of(text.as_bytes());
        assert!(error.contains(expected), "{text:?}: {error}");
    }
}

#[test]
fn missing_coordinates_and_vertex_element_are_named() {
    let no_z =
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n";
    assert_eq!(
        error_of(no_z.as_bytes()),
        "<bytes>: element 'vertex' has no property z"
    );
    let no_vertex = "ply\nformat ascii 1.0\nelement point 1\nproperty float x\nend_header\n1\n";
    assert_eq!(error_of(no_vertex.as_bytes()), "<bytes>: no 'vertex' element");
}

#[test]
fn ascii_row_errors_name_element_row_and_property() {
    let head = format!(
        "ply\nformat ascii 1.0\nelement vertex 2\n{XYZ}property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n"
    );
    let cases = [
        (
            "1 2 3 4 5 6\n1 2 3 4 5\n",
            "element 'vertex' row 1: property 'blue': early end of line",
        ),
        (
            "1 2 3 4 5 6\n1 2 x 4 5 6\n",
            "element 'vertex' row 1: property 'z': 'x' is not a valid float",
        ),
        (
            "1 2 3 4 5 256\n1 2 3 4 5 6\n",
            "element 'vertex' row 0: property 'blue': '256' is not a valid uchar",
        ),
        (
            "1 2 3 4 5 6 7\n1 2 3 4 5 6\n",
            "element 'vertex' row 0: more values than the 6 properties declared",
        ),
        (
            "1 2 3 4 5 6\n",
            "element 'vertex' row 1: file ends early (2 rows declared)",
        ),
    ];
    for (body, expected) in cases {
        let error = error_of(format!("{head}{body}").as_bytes());
        assert!(error.contains(expected), "{body:?}: {error}");
    }
}

#[test]
fn open3d_short_row_file_is_rejected_at_its_row() {
    let Some(path) = common::shared_data("ply-corpus/open3d/test_sample_wrong_format_v1_short_row.ply")
    else {
        return;
    };
    let error = io::load_point_cloud(path).unwrap_err().to_string();
    assert!(
        error.contains("element 'vertex' row 1: property 'nz': early end of line"),
        "{error}"
    );
}

#[test]
fn huge_declared_counts_fail_before_reserving_memory() {
    for format in ["ascii", "binary_little_endian", "binary_big_endian"] {
        let text = format!("ply\nformat {format} 1.0\nelement vertex 4000000000\n{XYZ}end_header\n1 2 3\n");
        let expected = if format == "ascii" {
            "row 1: file ends early (4000000000 rows declared)"
        } else {
            "declares 4000000000 rows"
        };
        let error = error_of(text.as_bytes());
        assert!(error.contains(expected), "{format}: {error}");
        let max = format!("ply\nformat {format} 1.0\nelement vertex 18446744073709551615\n{XYZ}end_header\n");
        assert!(error_of(max.as_bytes()).contains("18446744073709551615 rows"));
    }
}

#[test]
fn negative_binary_list_length_is_rejected() {
    let mut bytes = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex 1\n{XYZ}element face 1\nproperty list char int v\nend_header\n"
    )
    .into_bytes();
    bytes.extend_from_slice(&[0; 12]);
    bytes.push(0xff);
    let error = error_of(&bytes);
    assert!(
        error.ends_with("element 'face' row 0: property 'v': negative list length -1"),
        "{error}"
    );
}

#[test]
fn every_truncation_of_binary_and_ascii_files_is_an_error_or_a_prefix() {
    let cloud = vitreous::synthetic::engine_parts(40, 4);
    for format in [io::PlyFormat::Ascii, io::PlyFormat::BinaryLittleEndian] {
        let mut bytes = Vec::new();
        io::write_point_cloud(&cloud, &mut bytes, format).unwrap();
        for cut in 0..bytes.len() {
            let raw = LoadOptions::new()
                .remove_nan_points(false)
                .remove_infinite_points(false)
                .remove_duplicated_points(false);
            match io::parse_point_cloud(&bytes[..cut], &raw) {
                Err(error) => assert!(!error.to_string().is_empty()),
                // A cut ascii file whose last row lost only digits still parses, as a different number.
                Ok(partial) => assert!(
                    format == io::PlyFormat::Ascii && partial.len() == cloud.len() && cut > bytes.len() - 30,
                    "cut at {cut} of {} read {} points",
                    bytes.len(),
                    partial.len()
                ),
            }
        }
    }
}
