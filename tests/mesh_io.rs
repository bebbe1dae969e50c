//! Mesh files: PLY round trips bit-exact in the three formats, polygons
//! fanned into triangles, faults named by face row, the faces read back by
//! an independent reader (Python's plyfile, when present), and OBJ and STL
//! files keeping the geometry.

use nalgebra::Point3;
use proptest::prelude::*;
use vitreous::io::{self, PlyErrorKind, PlyFormat};
use vitreous::{Error, TriangleMesh};

mod common;

const FORMATS: [PlyFormat; 3] = [
    PlyFormat::Ascii,
    PlyFormat::BinaryLittleEndian,
    PlyFormat::BinaryBigEndian,
];

/// A torus with vertex normals and colours.
fn coloured_torus() -> TriangleMesh {
    let mut ring = TriangleMesh::torus(3.0, 1.0, 30, 12).unwrap();
    ring.compute_vertex_normals();
    let colors = (0..ring.len())
        .map(|i| [(i * 7) as u8, (i * 13) as u8, (i * 29) as u8])
        .collect();
    TriangleMesh::from_parts(
        ring.vertices().to_vec(),
        ring.triangles().to_vec(),
        ring.vertex_normals().map(<[_]>::to_vec),
        Some(colors),
    )
    .unwrap()
}

/// The kind of the PLY fault of `result`, with its message.
fn ply_fault(result: vitreous::Result<TriangleMesh>) -> (PlyErrorKind, String) {
    match result {
        Err(Error::Ply(error)) => (error.kind, error.to_string()),
        other => panic!("{other:?}"),
    }
}

/// An ascii file of `vertices` unit-square corners and the face lines
/// `faces`, its face element declared by `face_properties`.
fn ascii_mesh(face_properties: &str, faces: &[&str]) -> Vec<u8> {
    let mut text = String::from(
        "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n",
    );
    text += &format!("element face {}\n{face_properties}end_header\n", faces.len());
    text += "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 1.5 0\n";
    for face in faces {
        text += face;
        text += "\n";
    }
    text.into_bytes()
}

#[test]
fn meshes_round_trip_bit_for_bit_in_every_format() {
    let ring = coloured_torus();
    for format in FORMATS {
        let mut bytes = Vec::new();
        io::write_mesh(&ring, &mut bytes, format).unwrap();
        assert_eq!(io::parse_mesh(&bytes).unwrap(), ring, "{format:?}");
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ring.PLY");
    io::save_mesh(&ring, &path).unwrap();
    assert_eq!(io::load_mesh(&path).unwrap(), ring);
    assert!(matches!(
        io::save_mesh(&ring, dir.path().join("ring.step")),
        Err(Error::InvalidParameter { name: "path", .. })
    ));
}

#[test]
fn polygons_are_fanned_and_other_properties_skipped() {
    let bytes = ascii_mesh(
        "property uchar flags\nproperty list uchar int vertex_indices\nproperty list uchar float texcoord\n",
        &["7 4 0 1 2 3 2 0.5 0.5", "1 3 3 2 4 0"],
    );
    let mesh = io::parse_mesh(&bytes).unwrap();
    assert_eq!(mesh.triangles(), &[[0, 1, 2], [0, 2, 3], [3, 2, 4]]);
    let named = ascii_mesh("property list uint short vertex_index\n", &["3 0 1 2"]);
    assert_eq!(io::parse_mesh(&named).unwrap().triangle_count(), 1);
    let cloud_only = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n";
    let points = io::parse_mesh(cloud_only).unwrap();
    assert_eq!((points.len(), points.triangle_count()), (1, 0));
}

#[test]
fn bad_faces_are_named_by_row() {
    let list = "property list uchar int vertex_indices\n";
    let (kind, message) = ply_fault(io::parse_mesh(&ascii_mesh(list, &["3 0 1 2", "3 0 1 9"])));
    assert_eq!(kind, PlyErrorKind::BadValue);
    assert!(
        message.contains("'face' row 1") && message.contains("vertex index 9"),
        "{message}"
    );
    let (_, message) = ply_fault(io::parse_mesh(&ascii_mesh(list, &["3 0 -1 2"])));
    assert!(message.contains("vertex index -1"), "{message}");
    let (_, message) = ply_fault(io::parse_mesh(&ascii_mesh(list, &["2 0 1"])));
    assert!(message.contains("2 corners"), "{message}");
    let (_, message) = ply_fault(io::parse_mesh(&ascii_mesh(list, &["3 0 x 2"])));
    assert!(message.contains("'x' is not a valid int"), "{message}");
    let (kind, _) = ply_fault(io::parse_mesh(&ascii_mesh(
        "property list uchar float vertex_indices\n",
        &["3 0 1 2"],
    )));
    assert_eq!(kind, PlyErrorKind::BadValue);
    let (kind, _) = ply_fault(io::parse_mesh(&ascii_mesh(
        "property list uchar int corners\n",
        &["3 0 1 2"],
    )));
    assert_eq!(kind, PlyErrorKind::MissingProperty);
    let whole = ascii_mesh(list, &["3 0 1 2"]);
    let (kind, _) = ply_fault(io::parse_mesh(&whole[..whole.len() - 4]));
    assert_eq!(kind, PlyErrorKind::Truncated);
}

#[test]
fn truncated_and_oversized_binary_faces_are_refused() {
    let mut bytes = Vec::new();
    io::write_mesh(
        &TriangleMesh::cuboid(1.0, 1.0, 1.0).unwrap(),
        &mut bytes,
        PlyFormat::BinaryLittleEndian,
    )
    .unwrap();
    for cut in [bytes.len() - 1, bytes.len() - 13, bytes.len() - 100] {
        let (kind, _) = ply_fault(io::parse_mesh(&bytes[..cut]));
        assert!(
            matches!(kind, PlyErrorKind::Truncated | PlyErrorKind::CountExceedsBytes),
            "{kind:?}"
        );
    }
    // A face count far beyond the bytes is refused before anything is reserved.
    let text = String::from_utf8_lossy(&bytes).replacen("element face 12", "element face 4000000000", 1);
    let header_end = text.find("end_header\n").unwrap() + "end_header\n".len();
    let mut huge = text.as_bytes()[..header_end].to_vec();
    huge.extend_from_slice(&bytes[bytes.len() - (bytes.len() - header_end + 2)..]);
    let (kind, _) = ply_fault(io::parse_mesh(&huge));
    assert!(
        matches!(kind, PlyErrorKind::CountExceedsBytes | PlyErrorKind::Truncated),
        "{kind:?}"
    );
}

#[test]
fn plyfile_reads_the_faces_vitreous_writes() {
    if !common::python_has("plyfile, numpy") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let ring = coloured_torus();
    for (i, format) in FORMATS.into_iter().enumerate() {
        let path = dir.path().join(format!("mesh{i}.ply"));
        io::save_mesh_with_options(&ring, &path, format).unwrap();
        let output = common::run_python_script("plyfile_faces.py", &[path.as_os_str()]);
        let dumped: serde_json::Value = serde_json::from_str(&output).unwrap();
        let faces: Vec<[u32; 3]> = dumped["faces"]
            .as_array()
            .unwrap()
            .iter()
            .map(|face| {
                let corners: Vec<u32> = face
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|c| c.as_u64().unwrap() as u32)
                    .collect();
                [corners[0], corners[1], corners[2]]
            })
            .collect();
        assert_eq!(faces, ring.triangles(), "{format:?}");
        let xs: Vec<f32> = dumped["x"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap() as f32)
            .collect();
        let expected: Vec<f32> = ring.vertices().iter().map(|v| v.x).collect();
        assert_eq!(xs, expected, "{format:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn random_meshes_round_trip(
        vertices in prop::collection::vec(prop::array::uniform3(-1e6f32..1e6), 3..50),
        corners in prop::collection::vec(prop::array::uniform3(0usize..1000), 0..80),
        format in 0usize..3,
    ) {
        let len = vertices.len();
        let triangles = corners.iter().map(|c| c.map(|i| (i % len) as u32)).collect();
        let mesh = TriangleMesh::new(vertices.into_iter().map(Point3::from).collect(), triangles).unwrap();
        let mut bytes = Vec::new();
        io::write_mesh(&mesh, &mut bytes, FORMATS[format]).unwrap();
        prop_assert_eq!(io::parse_mesh(&bytes).unwrap(), mesh);
    }
}

/// The corner positions of every triangle, in order: the geometry, whatever
/// the vertex numbering.
fn corner_positions(mesh: &TriangleMesh) -> Vec<[f32; 3]> {
    mesh.triangles()
        .iter()
        .flatten()
        .map(|&corner| mesh.vertices()[corner as usize].coords.into())
        .collect()
}

#[test]
fn obj_and_stl_files_keep_the_geometry() {
    let dir = tempfile::tempdir().unwrap();
    let ring = coloured_torus();
    let obj = dir.path().join("ring.obj");
    io::save_mesh(&ring, &obj).unwrap();
    let from_obj = io::load_mesh(&obj).unwrap();
    assert_eq!(corner_positions(&from_obj), corner_positions(&ring));
    assert_eq!(from_obj.vertex_normals().map(<[_]>::len), Some(from_obj.len()));
    for (triangle, original) in from_obj.triangles().iter().zip(ring.triangles()) {
        for (&corner, &expected) in triangle.iter().zip(original) {
            assert_eq!(
                from_obj.vertex_normals().unwrap()[corner as usize],
                ring.vertex_normals().unwrap()[expected as usize]
            );
        }
    }
    let stl = dir.path().join("ring.STL");
    io::save_mesh(&ring, &stl).unwrap();
    let from_stl = io::load_mesh(&stl).unwrap();
    assert_eq!(corner_positions(&from_stl), corner_positions(&ring));
    assert_eq!(
        from_stl.len(),
        ring.len(),
        "equal corners merged back into shared vertices"
    );
    assert!(from_stl.is_watertight());
}

#[test]
fn obj_polygons_and_objects_join_and_bad_files_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("parts.obj");
    std::fs::write(
        &path,
        "o square\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1 4/1\no tri\nv 5 5 5\nv 6 5 5\nv 5 6 5\nf 5 6 7\n",
    )
    .unwrap();
    let parts = io::load_mesh(&path).unwrap();
    assert_eq!(parts.triangle_count(), 3);
    assert_eq!(parts.len(), 7);
    assert!(parts.vertex_normals().is_none());
    std::fs::write(&path, "v 0 0 0\nf 1 2 3\n").unwrap();
    assert!(matches!(
        io::load_mesh(&path),
        Err(Error::InvalidParameter { name: "path", .. })
    ));
    let stl = dir.path().join("cut.stl");
    io::save_mesh(
        &TriangleMesh::cuboid(1.0, 1.0, 1.0).unwrap(),
        dir.path().join("whole.stl"),
    )
    .unwrap();
    let mut bytes = std::fs::read(dir.path().join("whole.stl")).unwrap();
    std::fs::write(&stl, &bytes[..bytes.len() - 20]).unwrap();
    assert!(matches!(
        io::load_mesh(&stl),
        Err(Error::InvalidParameter { name: "path", .. })
    ));
    bytes[80..84].copy_from_slice(&u32::MAX.to_le_bytes());
    std::fs::write(&stl, &bytes).unwrap();
    assert!(io::load_mesh(&stl).is_err());
    let ascii = dir.path().join("ascii.stl");
    std::fs::write(
        &ascii,
        "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n",
    )
    .unwrap();
    let triangle = io::load_mesh(&ascii).unwrap();
    assert_eq!((triangle.len(), triangle.triangles()), (3, &[[0, 1, 2]][..]));
}
