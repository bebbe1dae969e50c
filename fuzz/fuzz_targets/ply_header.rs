//! Whole files as they come: mostly the header parser (line splitting,
//! declarations, counts), then whatever payload follows.
#![no_main]

use libfuzzer_sys::fuzz_target;
use vitreous::io::{LoadOptions, parse_point_cloud};

fuzz_target!(|data: &[u8]| {
    let _ = parse_point_cloud(data, &LoadOptions::default());
});
