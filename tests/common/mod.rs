//! Helpers shared by the native integration tests.

use std::path::{Path, PathBuf};

fn test_data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

/// The real soundings the tests use, copied into the repository (`tests/data/soundings`, sources
/// in its SOURCES.md) so that a clone anywhere runs the tests with nothing outside it.
pub fn soundings_dir() -> PathBuf {
    test_data().join("soundings")
}

/// Real wind samples in further formats (`tests/data/wind-formats`, sources in its SOURCES.md).
#[allow(dead_code)]
pub fn wind_formats_dir() -> PathBuf {
    test_data().join("wind-formats")
}

/// A sample file by name: the sounding set, then the further formats, then the single files of
/// `tests/data` (excerpts made for one test), so that no sample is stored twice.
#[allow(dead_code)]
pub fn sample_path(name: &str) -> PathBuf {
    [soundings_dir(), wind_formats_dir(), test_data()]
        .into_iter()
        .map(|dir| dir.join(name))
        .find(|p| p.is_file())
        .unwrap_or_else(|| panic!("no test sample named {name} under tests/data"))
}
