//! PLY writing and reading: bit-exact round trips in every format, every
//! scalar type and colour spelling, load options, and an independent reader.

mod common;

use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use vitreous::PointCloud;
use vitreous::io::{self, LoadOptions, PlyFormat};

const RAW: LoadOptions = LoadOptions::new()
    .remove_nan_points(false)
    .remove_infinite_points(false)
    .remove_duplicated_points(false);
const FORMATS: [PlyFormat; 3] = [
    PlyFormat::Ascii,
    PlyFormat::BinaryLittleEndian,
    PlyFormat::BinaryBigEndian,
];

/// Any f32 bit pattern but NaN (whose payload need not survive text).
fn any_float() -> impl Strategy<Value = f32> {
    prop_oneof![
        any::<u32>()
            .prop_map(f32::from_bits)
            .prop_filter("not NaN", |v| !v.is_nan()),
        Just(f32::MIN_POSITIVE / 3.0),
        Just(-f32::MAX),
        Just(f32::INFINITY),
        -1.0f32..1.0,
    ]
}

fn any_cloud() -> impl Strategy<Value = PointCloud> {
    let point = || (any_float(), any_float(), any_float());
    (
        prop::collection::vec((point(), point(), any::<[u8; 3]>()), 0..40),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(rows, with_normals, with_colors)| {
            let positions = rows
                .iter()
                .map(|((x, y, z), _, _)| Point3::new(*x, *y, *z))
                .collect();
            let normals = with_normals.then(|| {
                rows.iter()
                    .map(|(_, (x, y, z), _)| Vector3::new(*x, *y, *z))
                    .collect()
            });
            let colors = with_colors.then(|| rows.iter().map(|(_, _, c)| *c).collect());
            PointCloud::from_parts(positions, normals, colors).unwrap()
        })
}

fn bits(cloud: &PointCloud) -> Vec<u32> {
    common::cloud_bytes(cloud)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn every_format_round_trips_bit_exactly(cloud in any_cloud()) {
        for format in FORMATS {
            let mut bytes = Vec::new();
            io::write_point_cloud(&cloud, &mut bytes, format).unwrap();
            let back = io::parse_point_cloud(&bytes, &RAW).unwrap();
            prop_assert_eq!(bits(&back), bits(&cloud), "{:?}", format);
            prop_assert_eq!(back.normals().is_some(), cloud.normals().is_some());
            prop_assert_eq!(back.colors().is_some(), cloud.colors().is_some());
        }
    }
}

#[test]
fn nan_positions_round_trip_when_kept() {
    let cloud = PointCloud::new(vec![Point3::new(f32::NAN, 1.0, f32::NEG_INFINITY)]);
    for format in FORMATS {
        let mut bytes = Vec::new();
        io::write_point_cloud(&cloud, &mut bytes, format).unwrap();
        let back = io::parse_point_cloud(&bytes, &RAW).unwrap();
        assert!(back.positions()[0].x.is_nan() && back.positions()[0].z == f32::NEG_INFINITY);
        assert!(
            io::parse_point_cloud(&bytes, &LoadOptions::default())
                .unwrap()
                .is_empty()
        );
    }
}

#[test]
fn save_and_load_through_files() {
    let dir = tempfile::tempdir().unwrap();
    let cloud = vitreous::synthetic::engine_parts(2_000, 5);
    for (format, name) in FORMATS.iter().zip(["a.ply", "le.ply", "be.ply"]) {
        let path = dir.path().join(name);
        io::save_point_cloud_with_options(&cloud, &path, *format).unwrap();
        assert_eq!(io::load_point_cloud_with_options(&path, &RAW).unwrap(), cloud);
    }
    let default_path = dir.path().join("default.ply");
    io::save_point_cloud(&cloud, &default_path).unwrap();
    assert!(
        std::fs::read(&default_path)
            .unwrap()
            .starts_with(b"ply\nformat binary_little_endian 1.0\n")
    );
}

#[test]
fn load_options_drop_nan_infinite_and_duplicates_keeping_order() {
    let text =
        b"ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\n\
                 property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n\
                 3 0 0 1 1 1\nnan 0 0 2 2 2\n1 0 0 3 3 3\n3 0 0 4 4 4\ninf 0 0 5 5 5\n-0 0 0 6 6 6\n";
    let default = io::parse_point_cloud(text, &LoadOptions::default()).unwrap();
    assert_eq!(default.colors().unwrap(), &[[1, 1, 1], [3, 3, 3], [6, 6, 6]]);
    let keep_duplicates = LoadOptions::new().remove_duplicated_points(false);
    assert_eq!(io::parse_point_cloud(text, &keep_duplicates).unwrap().len(), 4);
    let keep_nan = LoadOptions::new().remove_nan_points(false);
    assert_eq!(io::parse_point_cloud(text, &keep_nan).unwrap().len(), 4);
    assert_eq!(io::parse_point_cloud(text, &RAW).unwrap().len(), 6);
}

/// A binary file with one vertex whose x, y, z (and the colour) have the given type.
fn typed_file(type_name: &str, big_endian: bool, value: &[u8], color: &str, color_bytes: &[u8]) -> Vec<u8> {
    let order = if big_endian {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let mut bytes = format!(
        "ply\nformat {order} 1.0\nelement vertex 1\nproperty {type_name} x\nproperty {type_name} y\n\
         property {type_name} z\nproperty {color} red\nproperty {color} green\nproperty {color} blue\nend_header\n"
    )
    .into_bytes();
    for _ in 0..3 {
        bytes.extend_from_slice(value);
    }
    for _ in 0..3 {
        bytes.extend_from_slice(color_bytes);
    }
    bytes
}

#[test]
fn every_scalar_type_under_both_spellings_and_byte_orders() {
    let cases: [(&str, &str, Vec<u8>, f32); 8] = [
        ("char", "int8", (-5i8).to_le_bytes().to_vec(), -5.0),
        ("uchar", "uint8", 200u8.to_le_bytes().to_vec(), 200.0),
        ("short", "int16", (-300i16).to_le_bytes().to_vec(), -300.0),
        ("ushort", "uint16", 60000u16.to_le_bytes().to_vec(), 60000.0),
        ("int", "int32", (-70000i32).to_le_bytes().to_vec(), -70000.0),
        ("uint", "uint32", 4_000_000_000u32.to_le_bytes().to_vec(), 4.0e9),
        ("float", "float32", 1.25f32.to_le_bytes().to_vec(), 1.25),
        ("double", "float64", 0.1f64.to_le_bytes().to_vec(), 0.1),
    ];
    for (classic, sized, little, expected) in cases {
        let big: Vec<u8> = little.iter().rev().copied().collect();
        for name in [classic, sized] {
            for (big_endian, value) in [(false, &little), (true, &big)] {
                let bytes = typed_file(name, big_endian, value, "uchar", &[7]);
                let cloud = io::parse_point_cloud(&bytes, &RAW).unwrap();
                assert_eq!(
                    cloud.positions()[0],
                    Point3::new(expected, expected, expected),
                    "{name} {big_endian}"
                );
                assert_eq!(cloud.colors().unwrap()[0], [7, 7, 7]);
            }
        }
    }
}

#[test]
fn doubles_are_rounded_once_to_f32() {
    // 1 + 2^-24 + 2^-40 lies just above the halfway point between two f32s:
    // rounded once it goes up; a reader that truncated or rounded the double
    // through a coarser step first would give 1.
    let value = 1.0f64 + 2f64.powi(-24) + 2f64.powi(-40);
    let bytes = typed_file("double", false, &value.to_le_bytes(), "uchar", &[0]);
    let cloud = io::parse_point_cloud(&bytes, &RAW).unwrap();
    assert_eq!(cloud.positions()[0].x, 1.0 + f32::EPSILON);
}

#[test]
fn float_colours_are_scaled_from_unit_range() {
    let bytes = typed_file(
        "float",
        false,
        &0f32.to_le_bytes(),
        "float",
        &0.5f32.to_le_bytes(),
    );
    assert_eq!(
        io::parse_point_cloud(&bytes, &RAW).unwrap().colors().unwrap()[0],
        [128, 128, 128]
    );
    let text =
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n\
                 property uchar diffuse_red\nproperty uchar diffuse_green\nproperty uchar diffuse_blue\n\
                 property uchar alpha\nend_header\n1 2 3 10 20 30 255\n";
    assert_eq!(
        io::parse_point_cloud(text, &RAW).unwrap().colors().unwrap()[0],
        [10, 20, 30]
    );
}

#[test]
fn elements_before_and_after_the_vertices_are_skipped_exactly() {
    let mut bytes = b"ply\r\nformat binary_little_endian 1.0\r\ncomment first\r\nelement camera 2\r\n\
        property float f\r\nproperty list uchar int ids\r\nobj_info between\r\nelement vertex 2\r\n\
        property float x\r\nproperty float y\r\nproperty float z\r\nproperty float nx\r\nproperty float ny\r\n\
        property float nz\r\nelement face 1\r\nproperty list uchar int vertex_indices\r\ncomment late\r\nend_header\r\n"
        .to_vec();
    for ids in [&[1i32, 2, 3][..], &[]] {
        bytes.extend_from_slice(&9f32.to_le_bytes());
        bytes.push(ids.len() as u8);
        ids.iter()
            .for_each(|id| bytes.extend_from_slice(&id.to_le_bytes()));
    }
    for v in [1f32, 2.0, 3.0, 0.0, 0.0, 1.0, 4.0, 5.0, 6.0, 0.0, 1.0, 0.0] {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    bytes.push(3);
    [0i32, 1, 1]
        .iter()
        .for_each(|id| bytes.extend_from_slice(&id.to_le_bytes()));
    let cloud = io::parse_point_cloud(&bytes, &RAW).unwrap();
    assert_eq!(
        cloud.positions(),
        &[Point3::new(1.0, 2.0, 3.0), Point3::new(4.0, 5.0, 6.0)]
    );
    assert_eq!(cloud.normals().unwrap()[1], Vector3::new(0.0, 1.0, 0.0));
    let truncated = &bytes[..bytes.len() - 1];
    let error = io::parse_point_cloud(truncated, &RAW).unwrap_err().to_string();
    assert!(
        error.contains("element 'face' row 0: property 'vertex_indices'"),
        "{error}"
    );
}

#[test]
fn cr_only_ascii_file_reads() {
    let text =
        b"ply\rformat ascii 1.0\relement vertex 2\rproperty float x\rproperty float y\rproperty float z\r\
                 end_header\r1 2 3\r4 5 6\r";
    let cloud = io::parse_point_cloud(text, &RAW).unwrap();
    assert_eq!(cloud.positions()[1], Point3::new(4.0, 5.0, 6.0));
}

#[test]
fn read_point_cloud_takes_any_reader() {
    let cloud = vitreous::synthetic::tabletop_cans(500, 2);
    let mut bytes = Vec::new();
    io::write_point_cloud(&cloud, &mut bytes, PlyFormat::BinaryBigEndian).unwrap();
    let back = io::read_point_cloud(std::io::Cursor::new(bytes), &RAW).unwrap();
    assert_eq!(back, cloud);
}

#[test]
fn large_ascii_files_parse_across_work_units_identically() {
    let cloud = vitreous::synthetic::engine_parts(70_000, 8);
    let mut bytes = Vec::new();
    io::write_point_cloud(&cloud, &mut bytes, PlyFormat::Ascii).unwrap();
    let one = common::with_threads(1, || io::parse_point_cloud(&bytes, &RAW).unwrap());
    let two = common::with_threads(2, || io::parse_point_cloud(&bytes, &RAW).unwrap());
    assert_eq!(one, cloud);
    assert_eq!(two, cloud);
}

/// How one row of an ascii payload is spelled: leading and trailing blanks,
/// separators, line end, and blank lines after it.
fn row_spelling() -> impl Strategy<Value = (String, String, String, &'static str, String)> {
    let blanks = || prop::collection::vec(prop::sample::select(vec![' ', '\t', '\x0c']), 0..3);
    let separator = prop::collection::vec(prop::sample::select(vec![' ', '\t', '\x0b', '\x0c']), 1..3);
    let blank_lines = prop::collection::vec(
        prop::sample::select(vec!["\n", "\r\n", "\r", " \n", "\t\r\n"]),
        0..2,
    );
    (
        blanks().prop_map(String::from_iter),
        separator.prop_map(String::from_iter),
        blanks().prop_map(String::from_iter),
        prop::sample::select(vec!["\n", "\r\n", "\r"]),
        blank_lines.prop_map(|lines| lines.concat()),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The fast row parser and the general one read the same rows, whatever
    /// the blanks, separators and line ends around them.
    #[test]
    fn ascii_rows_read_the_same_however_they_are_spaced(
        rows in prop::collection::vec((any::<[i16; 3]>(), any::<u8>(), row_spelling()), 1..60),
    ) {
        let mut text = format!(
            "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty double y\n\
             property int z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n",
            rows.len()
        );
        let mut expected = Vec::new();
        for ([x, y, z], red, (lead, separator, trail, end, blank_lines)) in &rows {
            let (x, y) = (f32::from(*x) / 8.0, f64::from(*y) / 4.0);
            let values = [x.to_string(), y.to_string(), z.to_string(), red.to_string(), "7".into(), "255".into()];
            text += &format!("{lead}{}{trail}{end}{blank_lines}", values.join(separator));
            expected.push((Point3::new(x, y as f32, f32::from(*z)), [*red, 7, 255]));
        }
        let cloud = io::parse_point_cloud(text.as_bytes(), &RAW).unwrap();
        let positions: Vec<_> = expected.iter().map(|(p, _)| *p).collect();
        let colors: Vec<_> = expected.iter().map(|(_, c)| *c).collect();
        prop_assert_eq!(cloud.positions(), &positions[..]);
        prop_assert_eq!(cloud.colors(), Some(&colors[..]));
    }
}
