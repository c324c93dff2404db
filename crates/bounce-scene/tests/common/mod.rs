//! Fixtures for the integration tests: tiny files written to a fresh folder per test.
// Each test binary compiles its own copy and uses only some of the helpers.
#![allow(dead_code)]

pub mod gltf;

use std::ops::Deref;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A fresh, empty folder under the system temp dir, removed again when dropped (a failing test
/// leaves it behind for inspection only if it aborts).
pub struct TempDir(PathBuf);

impl Deref for TempDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Unique per process and call: tests run in parallel threads of one process, and several test
/// binaries run at once.
pub fn temp_dir(name: &str) -> TempDir {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("bounce-scene-{}-{name}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create a temp dir");
    TempDir(dir)
}

/// Writes `files` (name, contents) into a fresh folder; returns the folder.
pub fn write_files(name: &str, files: &[(&str, &str)]) -> TempDir {
    let dir = temp_dir(name);
    for (file, text) in files {
        std::fs::write(dir.join(file), text).expect("write a fixture");
    }
    dir
}

/// The workspace's `assets/` folder.
pub fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}
