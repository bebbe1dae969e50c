//! A valid header built from the fuzzer's first bytes, so that the payload
//! readers see well-formed declarations of every shape and type.

/// Scalar type names, both spellings.
const TYPES: [&str; 16] = [
    "char", "uchar", "short", "ushort", "int", "uint", "float", "double", "int8", "uint8", "int16", "uint16",
    "int32", "uint32", "float32", "float64",
];

/// Property names that matter to the reader, and two that do not.
const NAMES: [&str; 12] = ["x", "y", "z", "nx", "ny", "nz", "red", "green", "blue", "alpha", "diffuse_red", "extra"];

/// `(header, payload)`: up to three elements (one named `vertex`) with up to
/// eight properties each, scalar or list, declared counts from the input.
pub fn header_and_payload<'a>(data: &'a [u8], format: &str) -> Option<(Vec<u8>, &'a [u8])> {
    let (&shape, rest) = data.split_first()?;
    let elements = 1 + usize::from(shape % 3);
    let vertex_at = usize::from(shape / 3) % elements;
    let mut rest = rest;
    let mut header = format!("ply\nformat {format} 1.0\n");
    for element in 0..elements {
        let (count_bytes, tail) = rest.split_at_checked(3)?;
        let count = u32::from_le_bytes([count_bytes[0], count_bytes[1], count_bytes[2] & 0x0f, 0]);
        let (&properties, tail) = tail.split_first()?;
        rest = tail;
        let name = if element == vertex_at { "vertex".to_string() } else { format!("e{element}") };
        header += &format!("element {name} {count}\n");
        for property in 0..usize::from(properties % 9) {
            let (&kind, tail) = rest.split_first()?;
            rest = tail;
            let type_name = TYPES[usize::from(kind % 16)];
            let property_name = if element == vertex_at && property < 3 {
                ["x", "y", "z"][property].to_string()
            } else {
                format!("{}{property}", NAMES[usize::from(kind / 16) % NAMES.len()])
            };
            if kind & 0x80 != 0 && property >= 3 {
                let count_type = TYPES[[1, 3, 5, 0, 2, 4][usize::from(kind % 6)]];
                header += &format!("property list {count_type} {type_name} {property_name}\n");
            } else {
                header += &format!("property {type_name} {property_name}\n");
            }
        }
    }
    header += "end_header\n";
    Some((header.into_bytes(), rest))
}

/// A whole file: the generated header with the line ending `selector`
/// chooses (LF, CRLF or CR), then the rest of the input as payload.
pub fn file(selector: u8, data: &[u8], format: &str) -> Option<Vec<u8>> {
    let (header, payload) = header_and_payload(data, format)?;
    let line_end: &[u8] = [b"\n".as_slice(), b"\r\n", b"\r"][usize::from(selector >> 1) % 3];
    let mut file: Vec<u8> =
        header.split(|b| *b == b'\n').filter(|l| !l.is_empty()).flat_map(|l| [l, line_end]).flatten().copied().collect();
    file.extend_from_slice(payload);
    Some(file)
}
