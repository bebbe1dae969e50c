//! Every file in `tests/fuzz-regressions/` (inputs that once crashed, hung or
//! over-allocated) loads to an `Error` or a result, promptly, with either
//! set of load options.

use std::time::{Duration, Instant};

use vitreous::io::{LoadOptions, parse_point_cloud};

#[test]
fn regression_files_load_without_crashing() {
    let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz-regressions");
    let raw = LoadOptions::new()
        .remove_nan_points(false)
        .remove_infinite_points(false)
        .remove_duplicated_points(false);
    let mut checked = 0;
    for entry in std::fs::read_dir(&folder).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "ply") {
            continue;
        }
        let bytes = std::fs::read(&path).unwrap();
        for options in [LoadOptions::default(), raw] {
            let start = Instant::now();
            let result = parse_point_cloud(&bytes, &options);
            assert!(
                start.elapsed() < Duration::from_secs(2),
                "{}: too slow",
                path.display()
            );
            if let Err(error) = result {
                assert!(!error.to_string().is_empty());
            }
        }
        checked += 1;
    }
    assert!(
        checked >= 2,
        "only {checked} regression files in {}",
        folder.display()
    );
}
