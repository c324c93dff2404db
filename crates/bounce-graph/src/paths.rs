//! Paths as the messages show them and as files are told apart: shared by the pipeline files'
//! `extends` chains and the shader crate's `#import`s.

use std::path::{Component, Path, PathBuf};

/// `a/./b/../c` is `a/c`, without touching the file system, so that a file reached through `..`
/// is named as a user would name it.
pub fn clean(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir
                if matches!(out.components().next_back(), Some(Component::Normal(_))) =>
            {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

/// The identity of a file: two spellings of one file (or a link to it) are one file. A path that
/// does not exist is its cleaned spelling.
pub fn identity(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| clean(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_through_parent_folders_are_cleaned() {
        assert_eq!(
            clean(Path::new("pipelines/user/../rsm.ron")),
            Path::new("pipelines/rsm.ron")
        );
        assert_eq!(clean(Path::new("../a/./b.ron")), Path::new("../a/b.ron"));
    }
}
