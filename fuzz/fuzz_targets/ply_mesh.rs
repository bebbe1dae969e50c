//! The mesh reader (vertices, then the face lists) behind a well-formed
//! header of the input's counts and list types, in the format it selects.
#![no_main]

use libfuzzer_sys::fuzz_target;
use vitreous::io::parse_mesh;

/// Integer types a face list may count and index with.
const INTEGERS: [&str; 6] = ["uchar", "char", "ushort", "short", "uint", "int"];

fuzz_target!(|data: &[u8]| {
    let Some((head, payload)) = data.split_at_checked(5) else { return };
    let format = ["ascii", "binary_little_endian", "binary_big_endian"][usize::from(head[0] % 3)];
    let vertices = u16::from_le_bytes([head[1], head[2]]);
    let faces = u16::from(head[3]);
    let count = INTEGERS[usize::from(head[4] % 6)];
    let index = INTEGERS[usize::from(head[4] / 6) % 6];
    let mut file = format!(
        "ply\nformat {format} 1.0\nelement vertex {vertices}\nproperty float x\nproperty float y\nproperty float z\n\
         element face {faces}\nproperty list {count} {index} vertex_indices\nend_header\n"
    )
    .into_bytes();
    file.extend_from_slice(payload);
    let _ = parse_mesh(&file);
});
