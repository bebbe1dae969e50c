//! The binary payload reader behind a well-formed header made from the input.
#![no_main]

#[path = "common.rs"]
mod common;

use libfuzzer_sys::fuzz_target;
use vitreous::io::{LoadOptions, parse_point_cloud};

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else { return };
    let format = ["binary_little_endian", "binary_big_endian"][usize::from(selector & 1)];
    let Some((header, payload)) = common::header_and_payload(rest, format) else { return };
    let line_end: &[u8] = [b"\n".as_slice(), b"\r\n", b"\r"][usize::from(selector >> 1) % 3];
    let mut file: Vec<u8> = header.split(|b| *b == b'\n').filter(|l| !l.is_empty()).flat_map(|l| [l, line_end]).flatten().copied().collect();
    file.extend_from_slice(payload);
    let raw = LoadOptions { remove_nan_points: false, remove_infinite_points: false, remove_duplicated_points: false };
    let _ = parse_point_cloud(&file, &raw);
});
