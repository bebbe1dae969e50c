//! Binary files loaded from a path are streamed block by block: the result
//! must equal the in-memory parse, whatever the file's shape.

use nalgebra::Vector3;
use vitreous::io::{self, LoadOptions, PlyFormat};

const RAW: LoadOptions = LoadOptions::new()
    .remove_nan_points(false)
    .remove_infinite_points(false)
    .remove_duplicated_points(false);

#[test]
fn multi_block_files_stream_to_the_same_cloud() {
    let dir = tempfile::tempdir().unwrap();
    let n = 2_600_000;
    let cloud = vitreous::synthetic::tabletop_cans(n, 4)
        .with_normals(vec![Vector3::new(0.0, 0.6, 0.8); n])
        .unwrap();
    for format in [PlyFormat::BinaryLittleEndian, PlyFormat::BinaryBigEndian] {
        let path = dir.path().join("big.ply");
        io::save_point_cloud_with_options(&cloud, &path, format).unwrap();
        assert!(
            io::load_point_cloud_with_options(&path, &RAW).unwrap() == cloud,
            "{format:?}"
        );
    }
}

#[test]
fn headers_that_end_near_a_read_boundary_stream_correctly() {
    let dir = tempfile::tempdir().unwrap();
    let body = "format binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    for padding in 65_500..65_540 {
        let mut file = format!("ply\ncomment {}\n{body}", "a".repeat(padding)).into_bytes();
        for v in [1f32, 2.0, 3.0, 10.0, 11.0, 12.0] {
            file.extend_from_slice(&v.to_le_bytes());
        }
        let path = dir.path().join("boundary.ply");
        std::fs::write(&path, &file).unwrap();
        let streamed = io::load_point_cloud_with_options(&path, &RAW).unwrap();
        assert_eq!(
            streamed,
            io::parse_point_cloud(&file, &RAW).unwrap(),
            "padding {padding}"
        );
        assert_eq!(streamed.positions()[1].z, 12.0);
    }
}

#[test]
fn elements_around_the_vertices_are_skipped_and_checked() {
    let dir = tempfile::tempdir().unwrap();
    let mut file = b"ply\nformat binary_little_endian 1.0\nelement origin 1\nproperty double x\n\
        element vertex 2\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n\
        property uchar green\nproperty uchar blue\nelement face 1\nproperty list uchar int v\nend_header\n"
        .to_vec();
    file.extend_from_slice(&7f64.to_le_bytes());
    for (xyz, rgb) in [([1f32, 2.0, 3.0], [9u8, 8, 7]), ([4.0, 5.0, 6.0], [1, 2, 3])] {
        xyz.iter().for_each(|v| file.extend_from_slice(&v.to_le_bytes()));
        file.extend_from_slice(&rgb);
    }
    file.push(2);
    [0i32, 1]
        .iter()
        .for_each(|v| file.extend_from_slice(&v.to_le_bytes()));
    let path = dir.path().join("mesh.ply");
    std::fs::write(&path, &file).unwrap();
    let cloud = io::load_point_cloud_with_options(&path, &RAW).unwrap();
    assert_eq!(cloud, io::parse_point_cloud(&file, &RAW).unwrap());
    assert_eq!(cloud.colors().unwrap(), &[[9, 8, 7], [1, 2, 3]]);
    std::fs::write(&path, &file[..file.len() - 2]).unwrap();
    let error = io::load_point_cloud_with_options(&path, &RAW)
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("element 'face' row 0: property 'v': payload ends early"),
        "{error}"
    );
    let header_len = file.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    std::fs::write(&path, &file[..header_len + 8 + 20]).unwrap();
    let error = io::load_point_cloud_with_options(&path, &RAW)
        .unwrap_err()
        .to_string();
    assert!(error.contains("element 'vertex' declares 2 rows"), "{error}");
}
