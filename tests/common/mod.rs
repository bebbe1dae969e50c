//! Helpers shared by the integration tests.

#![allow(dead_code)]

use std::path::PathBuf;

/// `../shared/data/<relative>`, or `None` (with a message) when the shared
/// data is not beside the repository. Under CI (`CI` set) its absence fails
/// the test instead.
pub fn shared_data(relative: &str) -> Option<PathBuf> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/data").join(relative);
    if path.exists() {
        return Some(path);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "{} is missing: CI must have ../shared/data beside the repository",
        path.display()
    );
    eprintln!("skipping: {} is not present", path.display());
    None
}
