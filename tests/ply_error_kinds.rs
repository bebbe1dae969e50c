//! Every PLY fault carries a kind a caller can match and the position it was
//! found at, on both the in-memory and the streamed (file) paths.

use vitreous::Error;
use vitreous::io::{self, LoadOptions, PlyError, PlyErrorKind};

const XYZ: &str = "property float x\nproperty float y\nproperty float z\n";

fn ply_error(result: vitreous::Result<vitreous::PointCloud>) -> PlyError {
    match result {
        Err(Error::Ply(error)) => *error,
        other => panic!("expected a PLY error, got {other:?}"),
    }
}

fn parsed(bytes: &[u8]) -> PlyError {
    ply_error(io::parse_point_cloud(bytes, &LoadOptions::default()))
}

fn binary_header(rows: u64) -> Vec<u8> {
    format!("ply\nformat binary_little_endian 1.0\nelement vertex {rows}\n{XYZ}end_header\n").into_bytes()
}

#[test]
fn header_faults_have_their_kind_and_line() {
    let cases: [(String, PlyErrorKind, Option<usize>); 7] = [
        (String::new(), PlyErrorKind::HeaderSyntax, None),
        ("plx\n".into(), PlyErrorKind::HeaderSyntax, Some(1)),
        (
            "ply\nformat binary_middle_endian 1.0\nend_header\n".into(),
            PlyErrorKind::UnsupportedFormat,
            Some(2),
        ),
        (
            "ply\nformat ascii 2.0\nelement vertex 0\nend_header\n".into(),
            PlyErrorKind::UnsupportedFormat,
            None,
        ),
        (
            format!("ply\nformat ascii 1.0\nelement vertex 1\n{XYZ}"),
            PlyErrorKind::HeaderSyntax,
            Some(7),
        ),
        (
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header\n"
                .into(),
            PlyErrorKind::HeaderSyntax,
            Some(5),
        ),
        (
            format!(
                "ply\nformat ascii 1.0\nelement vertex 1\n{XYZ}property list float int bad\nend_header\n"
            ),
            PlyErrorKind::HeaderSyntax,
            None,
        ),
    ];
    for (text, kind, line) in cases {
        let error = parsed(text.as_bytes());
        assert_eq!((error.kind, error.line), (kind, line), "{text:?}: {error}");
        assert_eq!(error.source_name, "<bytes>");
        assert!(error.to_string().starts_with("<bytes>: header "), "{error}");
    }
}

#[test]
fn a_header_past_the_limit_is_too_large() {
    let mut text = b"ply\nformat ascii 1.0\n".to_vec();
    while text.len() <= 17 << 20 {
        text.extend_from_slice(b"comment padding padding padding padding padding padding\n");
    }
    assert_eq!(parsed(&text).kind, PlyErrorKind::TooLarge);
}

#[test]
fn missing_properties_name_the_element_and_property() {
    let no_z =
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n";
    let error = parsed(no_z.as_bytes());
    assert_eq!(error.kind, PlyErrorKind::MissingProperty);
    assert_eq!(
        (error.element.as_deref(), error.property.as_deref()),
        (Some("vertex"), Some("z"))
    );
    let no_vertex = "ply\nformat ascii 1.0\nelement point 1\nproperty float x\nend_header\n1\n";
    assert_eq!(parsed(no_vertex.as_bytes()).kind, PlyErrorKind::MissingProperty);
    let list_x = "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\nproperty float y\n\
                  property float z\nend_header\n1 0 0 0\n";
    let error = parsed(list_x.as_bytes());
    assert_eq!(
        (error.kind, error.property.as_deref()),
        (PlyErrorKind::MissingProperty, Some("x"))
    );
}

#[test]
fn ascii_payload_faults_name_element_row_and_property() {
    let header = format!("ply\nformat ascii 1.0\nelement vertex 3\n{XYZ}end_header\n");
    let bad = parsed(format!("{header}0 0 0\n1 2 oops\n3 3 3\n").as_bytes());
    assert_eq!(bad.kind, PlyErrorKind::BadValue);
    assert_eq!(
        (
            bad.element.as_deref(),
            bad.row,
            bad.property.as_deref(),
            bad.offset
        ),
        (Some("vertex"), Some(1), Some("z"), None)
    );
    let short_row = parsed(format!("{header}0 0 0\n1 2\n3 3 3\n").as_bytes());
    assert_eq!(
        (short_row.kind, short_row.row),
        (PlyErrorKind::Truncated, Some(1))
    );
    let extra = parsed(format!("{header}0 0 0 9\n1 2 3\n3 3 3\n").as_bytes());
    assert_eq!((extra.kind, extra.row), (PlyErrorKind::BadValue, Some(0)));
    let early_end = parsed(format!("{header}0 0 0\n").as_bytes());
    assert_eq!(
        (early_end.kind, early_end.row),
        (PlyErrorKind::Truncated, Some(1))
    );
}

#[test]
fn binary_counts_beyond_the_bytes_are_caught_with_their_offset() {
    let mut bytes = binary_header(1_000_000_000);
    let payload_start = bytes.len() as u64;
    bytes.extend_from_slice(&[0; 24]);
    let error = parsed(&bytes);
    assert_eq!(error.kind, PlyErrorKind::CountExceedsBytes);
    assert_eq!(
        (error.element.as_deref(), error.offset),
        (Some("vertex"), Some(payload_start))
    );
}

#[test]
fn binary_lists_that_run_past_the_end_are_truncated_at_their_offset() {
    let mut bytes = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex 1\n{XYZ}element face 1\n\
         property list uchar int vertex_indices\nend_header\n"
    )
    .into_bytes();
    bytes.extend_from_slice(&[0; 12]);
    let list_start = bytes.len() as u64;
    bytes.extend_from_slice(&[200, 1, 0, 0, 0]);
    let error = parsed(&bytes);
    assert_eq!(error.kind, PlyErrorKind::Truncated);
    assert_eq!(
        (
            error.element.as_deref(),
            error.row,
            error.property.as_deref(),
            error.offset
        ),
        (Some("face"), Some(0), Some("vertex_indices"), Some(list_start))
    );
}

#[test]
fn streamed_files_report_the_same_kinds_with_their_path() {
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("short.ply");
    let mut bytes = binary_header(3);
    bytes.extend_from_slice(&[0; 30]);
    std::fs::write(&path, &bytes).unwrap();
    let error = ply_error(io::load_point_cloud(&path));
    assert_eq!(error.kind, PlyErrorKind::CountExceedsBytes);
    assert_eq!(error.source_name, path.display().to_string());
    let header_path = folder.path().join("header.ply");
    std::fs::write(&header_path, b"ply\nformat ascii 1.0\nelement vertex 1\n").unwrap();
    let error = ply_error(io::load_point_cloud(&header_path));
    assert_eq!((error.kind, error.line), (PlyErrorKind::HeaderSyntax, Some(4)));
}
