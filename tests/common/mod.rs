//! Helpers shared by the native integration tests.

use std::path::{Path, PathBuf};

/// The shared soundings: shared/ lives next to the repository (CI) or two levels up (a worktree
/// under /work/wt).
pub fn soundings_dir() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for c in [root.join("../shared"), root.join("../../shared")] {
        let d = c.join("data/soundings");
        if d.is_dir() {
            return d;
        }
    }
    panic!("shared/data/soundings not found next to the crate; these tests need it");
}
