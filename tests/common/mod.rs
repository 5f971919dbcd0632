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

/// Every profile of every file of the sounding set (`tests/data/soundings`), files in name order.
#[allow(dead_code)]
pub fn sounding_profiles() -> Vec<parafoil_planner::wind::profile::WindProfile> {
    let mut files: Vec<_> = std::fs::read_dir(soundings_dir())
        .expect("tests/data/soundings")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x != "md"))
        .collect();
    files.sort();
    files
        .iter()
        .flat_map(|p| {
            parafoil_planner::scenario::wind_source::all_profiles(
                &std::fs::read_to_string(p).unwrap(),
            )
        })
        .collect()
}
