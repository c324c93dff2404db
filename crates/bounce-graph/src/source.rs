//! The text of a pipeline file and the locations of names inside it.
//!
//! `ron` gives positions for syntax errors only. Semantic errors ("pass `x` reads `y`, which nobody
//! writes") must still point at the file, so we locate the quoted name in the text, searching after
//! the position of the pass or resource that mentions it.

use std::fmt;
use std::path::{Path, PathBuf};

/// A 1-based line and column in a source file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default)]
pub struct LineCol {
    pub line: usize,
    pub col: usize,
}

/// A place in a named file, as printed in every error message: `path:line:col`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Location {
    pub path: PathBuf,
    pub at: Option<LineCol>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.at {
            Some(at) => write!(f, "{}:{}:{}", self.path.display(), at.line, at.col),
            None => write!(f, "{}", self.path.display()),
        }
    }
}

/// A pipeline file held in memory with its path, so that every error can name both.
#[derive(Debug, Clone)]
pub struct SourceFile {
    pub path: PathBuf,
    pub text: String,
}

impl SourceFile {
    pub fn new(path: impl Into<PathBuf>, text: impl Into<String>) -> Self {
        SourceFile {
            path: path.into(),
            text: text.into(),
        }
    }

    /// The folder that relative paths in this file (shaders) are resolved against.
    pub fn dir(&self) -> &Path {
        self.path.parent().unwrap_or(Path::new("."))
    }

    pub fn location(&self, at: Option<LineCol>) -> Location {
        Location {
            path: self.path.clone(),
            at,
        }
    }

    /// The position of the first `"name"` (quoted, as RON writes strings) at or after byte `from`.
    pub fn find_quoted_from(&self, name: &str, from: usize) -> Option<usize> {
        let needle = format!("\"{name}\"");
        self.text
            .get(from..)
            .and_then(|rest| rest.find(&needle))
            .map(|i| i + from)
    }

    /// Locates `"name"`; with `after`, the first occurrence that follows the first `"after"`.
    /// Falls back to the first occurrence of `name` anywhere, then to no position at all.
    pub fn locate(&self, name: &str, after: Option<&str>) -> Location {
        let anchor = after.and_then(|a| self.find_quoted_from(a, 0));
        let offset = anchor
            .and_then(|a| self.find_quoted_from(name, a + 1))
            .or_else(|| self.find_quoted_from(name, 0));
        self.location(offset.map(|o| self.line_col(o)))
    }

    /// Converts a byte offset into a 1-based line and a 1-based column counted in characters.
    pub fn line_col(&self, offset: usize) -> LineCol {
        let offset = offset.min(self.text.len());
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        LineCol {
            line,
            col: before[line_start..].chars().count() + 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locates_a_name_after_its_anchor() {
        let src = SourceFile::new("p.ron", "a: \"x\",\nb: \"pass\", c: \"x\"");
        assert_eq!(src.locate("x", None).to_string(), "p.ron:1:4");
        assert_eq!(src.locate("x", Some("pass")).to_string(), "p.ron:2:15");
        assert_eq!(src.locate("nowhere", None).to_string(), "p.ron");
    }
}
