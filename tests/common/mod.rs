//! Helpers shared by the native integration tests.

use std::path::{Path, PathBuf};

/// The real soundings the tests use, copied into the repository (`tests/data/soundings`, sources
/// in its SOURCES.md) so that a clone anywhere runs the tests without `../shared`.
pub fn soundings_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/soundings")
}

/// Real wind samples in further formats (`tests/data/wind-formats`, sources in its SOURCES.md).
#[allow(dead_code)]
pub fn wind_formats_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/wind-formats")
}
