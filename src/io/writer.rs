//! The PLY writer: every attribute the cloud has, in any of the three formats.
//! Rows are encoded in parallel work units, a batch at a time, and written in
//! order, so memory stays bounded by one batch.

use std::io::Write;

use super::PlyFormat;
use super::faces;
use crate::cloud::PointCloud;
use crate::kernel::parallel::{self, CHUNK_LEN};

/// Work units encoded before each write.
const UNITS_PER_BATCH: usize = 8;

/// Writes `cloud` as PLY to `out`.
pub(crate) fn write_ply(cloud: &PointCloud, format: PlyFormat, out: &mut impl Write) -> std::io::Result<()> {
    write_ply_with_faces(cloud, None, format, out)
}

/// Writes `cloud` as PLY to `out`, its points as the vertices of the
/// `triangles` if given (a `face` element after the vertices).
pub(crate) fn write_ply_with_faces(
    cloud: &PointCloud,
    triangles: Option<&[[u32; 3]]>,
    format: PlyFormat,
    out: &mut impl Write,
) -> std::io::Result<()> {
    let format_name = match format {
        PlyFormat::Ascii => "ascii",
        PlyFormat::BinaryLittleEndian => "binary_little_endian",
        PlyFormat::BinaryBigEndian => "binary_big_endian",
    };
    let mut header = format!("ply\nformat {format_name} 1.0\ncomment written by vitreous\n");
    header += &format!("element vertex {}\n", cloud.len());
    header += "property float x\nproperty float y\nproperty float z\n";
    if cloud.normals().is_some() {
        header += "property float nx\nproperty float ny\nproperty float nz\n";
    }
    if cloud.colors().is_some() {
        header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    }
    if let Some(triangles) = triangles {
        header += &faces::face_header(triangles.len());
    }
    header += "end_header\n";
    out.write_all(header.as_bytes())?;
    let units: Vec<usize> = (0..cloud.len().div_ceil(CHUNK_LEN)).collect();
    for batch in units.chunks(UNITS_PER_BATCH) {
        let encoded = parallel::map_parts(batch.to_vec(), |_, unit| {
            let start = unit * CHUNK_LEN;
            encode_rows(cloud, format, start..(start + CHUNK_LEN).min(cloud.len()))
        });
        for bytes in encoded {
            out.write_all(&bytes)?;
        }
    }
    for batch in triangles.unwrap_or_default().chunks(CHUNK_LEN * UNITS_PER_BATCH) {
        let big_endian = format == PlyFormat::BinaryBigEndian;
        out.write_all(&faces::encode_faces(
            batch,
            format == PlyFormat::Ascii,
            big_endian,
        ))?;
    }
    out.flush()
}

/// The payload bytes of rows `rows`.
fn encode_rows(cloud: &PointCloud, format: PlyFormat, rows: std::ops::Range<usize>) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(rows.len() * if format == PlyFormat::Ascii { 96 } else { 27 });
    let mut text = ryu::Buffer::new();
    for index in rows {
        let position = cloud.positions()[index];
        let normal = cloud.normals().map(|normals| normals[index]);
        let floats = position.iter().chain(normal.iter().flat_map(|n| n.iter()));
        let color = cloud.colors().map(|colors| colors[index]);
        match format {
            PlyFormat::Ascii => {
                for (k, value) in floats.enumerate() {
                    if k > 0 {
                        bytes.push(b' ');
                    }
                    bytes.extend_from_slice(format_float(*value, &mut text).as_bytes());
                }
                for channel in color.iter().flatten() {
                    bytes.push(b' ');
                    bytes.extend_from_slice(itoa_u8(*channel, &mut [0; 3]));
                }
                bytes.push(b'\n');
            }
            PlyFormat::BinaryLittleEndian => {
                floats.for_each(|v| bytes.extend_from_slice(&v.to_le_bytes()));
                bytes.extend(color.iter().flatten());
            }
            PlyFormat::BinaryBigEndian => {
                floats.for_each(|v| bytes.extend_from_slice(&v.to_be_bytes()));
                bytes.extend(color.iter().flatten());
            }
        }
    }
    bytes
}

/// The shortest decimal text that parses back to the same f32 (`ryu`), with
/// non-finite values spelled `nan`, `inf` and `-inf` as peer readers expect.
fn format_float(value: f32, text: &mut ryu::Buffer) -> &str {
    if value.is_nan() {
        "nan"
    } else if value.is_infinite() {
        if value > 0.0 { "inf" } else { "-inf" }
    } else {
        text.format_finite(value)
    }
}

/// The decimal digits of `value`, in `digits`.
fn itoa_u8(value: u8, digits: &mut [u8; 3]) -> &[u8] {
    let [hundreds, tens, ones] = [value / 100, value / 10 % 10, value % 10].map(|d| b'0' + d);
    *digits = [hundreds, tens, ones];
    let skip = if value >= 100 {
        0
    } else if value >= 10 {
        1
    } else {
        2
    };
    &digits[skip..]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_print_shortest_and_round_trip() {
        let mut text = ryu::Buffer::new();
        for value in [0.1f32, -0.0, 1e-45, 3.4028235e38, 123456.79, f32::MIN_POSITIVE] {
            let printed = format_float(value, &mut text).to_string();
            assert_eq!(
                printed.parse::<f32>().unwrap().to_bits(),
                value.to_bits(),
                "{printed}"
            );
        }
        assert_eq!(format_float(f32::NEG_INFINITY, &mut text), "-inf");
        assert_eq!(format_float(0.1, &mut text), "0.1");
    }

    #[test]
    fn bytes_print_in_decimal() {
        for value in [0u8, 7, 10, 99, 100, 255] {
            assert_eq!(itoa_u8(value, &mut [0; 3]), value.to_string().as_bytes());
        }
    }
}
