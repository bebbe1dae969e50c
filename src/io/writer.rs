//! The PLY writer: every attribute the cloud has, in any of the three formats.

use std::io::Write;

use super::PlyFormat;
use crate::cloud::PointCloud;

/// Writes `cloud` as PLY to `out` (buffer it: the writer makes many small writes).
pub(crate) fn write_ply(cloud: &PointCloud, format: PlyFormat, out: &mut impl Write) -> std::io::Result<()> {
    let format_name = match format {
        PlyFormat::Ascii => "ascii",
        PlyFormat::BinaryLittleEndian => "binary_little_endian",
        PlyFormat::BinaryBigEndian => "binary_big_endian",
    };
    write!(
        out,
        "ply\nformat {format_name} 1.0\ncomment written by vitreous\n"
    )?;
    writeln!(out, "element vertex {}", cloud.len())?;
    out.write_all(b"property float x\nproperty float y\nproperty float z\n")?;
    if cloud.normals().is_some() {
        out.write_all(b"property float nx\nproperty float ny\nproperty float nz\n")?;
    }
    if cloud.colors().is_some() {
        out.write_all(b"property uchar red\nproperty uchar green\nproperty uchar blue\n")?;
    }
    out.write_all(b"end_header\n")?;
    let mut row = Vec::with_capacity(64);
    for index in 0..cloud.len() {
        row.clear();
        let position = cloud.positions()[index];
        let normal = cloud.normals().map(|normals| normals[index]);
        let color = cloud.colors().map(|colors| colors[index]);
        let floats = position.iter().chain(normal.iter().flat_map(|n| n.iter()));
        match format {
            PlyFormat::Ascii => {
                let mut fields: Vec<String> = floats.map(|v| format_float(*v)).collect();
                fields.extend(color.iter().flatten().map(u8::to_string));
                row.extend_from_slice(fields.join(" ").as_bytes());
                row.push(b'\n');
            }
            PlyFormat::BinaryLittleEndian => {
                floats.for_each(|v| row.extend_from_slice(&v.to_le_bytes()));
                row.extend(color.iter().flatten());
            }
            PlyFormat::BinaryBigEndian => {
                floats.for_each(|v| row.extend_from_slice(&v.to_be_bytes()));
                row.extend(color.iter().flatten());
            }
        }
        out.write_all(&row)?;
    }
    out.flush()
}

/// The shortest decimal text that parses back to the same f32 (Rust's
/// `Display` guarantees the round trip), with non-finite values spelled
/// `nan`, `inf` and `-inf` as peer readers expect.
fn format_float(value: f32) -> String {
    if value.is_nan() {
        "nan".into()
    } else if value.is_infinite() {
        if value > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        value.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_print_shortest_and_round_trip() {
        for value in [0.1f32, -0.0, 1e-45, 3.4028235e38, 123456.79, f32::MIN_POSITIVE] {
            let text = format_float(value);
            assert_eq!(text.parse::<f32>().unwrap().to_bits(), value.to_bits(), "{text}");
        }
        assert_eq!(format_float(f32::NEG_INFINITY), "-inf");
    }
}
