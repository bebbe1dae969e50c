//! The binary payload reader behind a well-formed header made from the input.
#![no_main]

#[path = "common.rs"]
mod common;

use libfuzzer_sys::fuzz_target;
use vitreous::io::{LoadOptions, parse_point_cloud};

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else { return };
    let Some(file) = common::file(selector, rest, ["binary_little_endian", "binary_big_endian"][usize::from(selector & 1)]) else { return };
    let raw = LoadOptions::new().remove_nan_points(false).remove_infinite_points(false).remove_duplicated_points(false);
    let _ = parse_point_cloud(&file, &raw);
});
