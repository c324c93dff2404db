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

    /// Locates the declaration of pass `pass` (its `name: "pass"`), or nothing.
    ///
    /// A pass may share its name with a resource, a view or a binding (`direct` in rsm.ron), so
    /// the first quoted occurrence of the name is not necessarily the pass.
    pub fn locate_pass(&self, pass: &str) -> Location {
        self.location(self.pass_offset(pass, 0).map(|o| self.line_col(o)))
    }

    /// The offset of the first declaration `name: "pass"` at or after byte `from` (the
    /// declaration of a template, so that two templates' passes of one name are told apart).
    pub fn pass_offset_after(&self, pass: &str, from: usize) -> Option<usize> {
        let quoted = format!("\"{pass}\"");
        self.string_fields("name")
            .find(|&q| q >= from && self.text[q..].starts_with(&quoted))
    }

    /// Locates `"name"` inside the declaration of pass `pass`; with `field`, preferably inside
    /// that field of the pass (`writes`, `fallback`, ...). Falls back to the first occurrence of
    /// `name` anywhere, then to the pass itself.
    pub fn locate_in_pass(&self, name: &str, pass: &str, field: Option<&str>) -> Location {
        self.locate_in_pass_after(name, pass, field, 0)
    }

    /// [`Self::locate_in_pass`] for the first declaration of `pass` at or after byte `from`.
    pub fn locate_in_pass_after(
        &self,
        name: &str,
        pass: &str,
        field: Option<&str>,
        from: usize,
    ) -> Location {
        let offset = self.pass_offset_after(pass, from).and_then(|anchor| {
            let end = self
                .string_fields("name")
                .find(|&q| q > anchor)
                .unwrap_or(self.text.len());
            let in_field = field
                .and_then(|f| self.find_field(f, anchor, end))
                .and_then(|from| self.find_quoted_from(name, from));
            in_field
                .or_else(|| self.find_quoted_from(name, anchor + 1))
                .filter(|&o| o < end)
        });
        match offset.or_else(|| self.find_quoted_from(name, 0)) {
            Some(o) => self.location(Some(self.line_col(o))),
            None => self.location(self.pass_offset_after(pass, from).map(|o| self.line_col(o))),
        }
    }

    /// The offset of `"name"` strictly inside `start..end`; with `field`, preferably inside that
    /// field. `None` when the region does not spell it (the caller looks elsewhere).
    pub fn find_in_region(
        &self,
        name: &str,
        start: usize,
        end: usize,
        field: Option<&str>,
    ) -> Option<usize> {
        let in_field = field
            .and_then(|f| self.find_field(f, start, end))
            .and_then(|from| self.find_quoted_from(name, from));
        in_field
            .filter(|&o| o < end)
            .or_else(|| self.find_quoted_from(name, start).filter(|&o| o < end))
    }

    /// The offset of the first bracket that closes a bracket opened before `from` (the end of
    /// the declaration `from` is inside), skipping strings and comments.
    pub fn enclosing_end(&self, from: usize) -> usize {
        let bytes = self.text.as_bytes();
        let (mut i, mut depth) = (from.min(bytes.len()), 0usize);
        while i < bytes.len() {
            match bytes[i] {
                b'"' => i = self.skip_string(i),
                b'/' if bytes.get(i + 1) == Some(&b'/') => {
                    while i < bytes.len() && bytes[i] != b'\n' {
                        i += 1;
                    }
                }
                b'(' | b'[' | b'{' => depth += 1,
                b')' | b']' | b'}' if depth == 0 => return i,
                b')' | b']' | b'}' => depth -= 1,
                _ => {}
            }
            i += 1;
        }
        bytes.len()
    }

    /// The offset of the closing quote of the string that opens at `open`.
    fn skip_string(&self, open: usize) -> usize {
        let bytes = self.text.as_bytes();
        let mut i = open + 1;
        while i < bytes.len() && bytes[i] != b'"' {
            i += if bytes[i] == b'\\' { 2 } else { 1 };
        }
        i
    }

    /// The region of the entry `"key": (...)` of a `section: { ... }` map anywhere in the file
    /// (a pass changed under `patch`): from the key to the end of its value.
    pub fn entry_region(&self, section: &str, key: &str) -> Option<(usize, usize)> {
        let at = self.any_key_offset(section, key, 0)?;
        let after_key = at + key.len() + 2;
        let colon = after_key + self.text[after_key..].find(':')?;
        Some((at, self.value_end(colon + 1)))
    }

    /// The end of the bracketed value that starts after `from` (white space first): the offset of
    /// its closing bracket; for an unbracketed value, the end of the declaration it is in.
    fn value_end(&self, from: usize) -> usize {
        let rest = &self.text[from.min(self.text.len())..];
        let open = from + (rest.len() - rest.trim_start().len());
        match self.text.as_bytes().get(open) {
            Some(b'(' | b'[' | b'{') => self.enclosing_end(open + 1),
            _ => self.enclosing_end(open),
        }
    }

    /// The first `"name"` after the first `field:` (a name under `remove` or `insert`); falls
    /// back to the first occurrence anywhere, then to the file alone.
    pub fn locate_after_field(&self, field: &str, name: &str) -> Location {
        let offset = self
            .find_field(field, 0, self.text.len())
            .and_then(|from| self.find_quoted_from(name, from))
            .or_else(|| self.find_quoted_from(name, 0));
        self.location(offset.map(|o| self.line_col(o)))
    }

    /// Where the value of the field `field` of the declaration of pass `pass` (after `from`)
    /// starts: `view:` of a raster pass, say.
    pub fn locate_field_of_pass(&self, field: &str, pass: &str, from: usize) -> Location {
        let offset = self.pass_offset_after(pass, from).and_then(|anchor| {
            let end = self.enclosing_end(anchor);
            self.find_field(field, anchor, end)
                .map(|o| o + self.text[o..].len() - self.text[o..].trim_start().len())
        });
        match offset {
            Some(o) => self.location(Some(self.line_col(o))),
            None => self.location(self.pass_offset_after(pass, from).map(|o| self.line_col(o))),
        }
    }

    /// Where the value of the top-level key `field:` (`effects`) starts, else the file alone.
    pub fn locate_field(&self, field: &str) -> Location {
        let offset = self
            .top_level_field(field)
            .map(|o| o + self.text[o..].len() - self.text[o..].trim_start().len());
        self.location(offset.map(|o| self.line_col(o)))
    }

    /// Locates the key `"key"` of the top-level map `section` (`parameters`, `resources`,
    /// `views`); falls back to the first occurrence of `key` anywhere.
    pub fn locate_key(&self, section: &str, key: &str) -> Location {
        let offset = self
            .key_offset(section, key)
            .or_else(|| self.find_quoted_from(key, 0));
        self.location(offset.map(|o| self.line_col(o)))
    }

    /// Locates `"name"` in the entry `key` of the top-level map `section` (a parameter named in a
    /// resource's uniform block, the texture a view shows).
    pub fn locate_in_key(&self, section: &str, key: &str, name: &str) -> Location {
        let offset = self
            .key_offset(section, key)
            .and_then(|k| self.find_quoted_from(name, k + key.len() + 2))
            .or_else(|| self.find_quoted_from(name, 0));
        self.location(offset.map(|o| self.line_col(o)))
    }

    /// The offset of the opening quote of the `nth` (0-based) declaration `name: "pass"`.
    pub fn pass_offset(&self, pass: &str, nth: usize) -> Option<usize> {
        let quoted = format!("\"{pass}\"");
        self.string_fields("name")
            .filter(|&q| self.text[q..].starts_with(&quoted))
            .nth(nth)
    }

    /// The opening quote of the string value of every `field: "..."`, in order.
    fn string_fields<'s>(&'s self, field: &'s str) -> impl Iterator<Item = usize> + 's {
        self.text.match_indices(field).filter_map(move |(i, _)| {
            let after = self.after_field_colon(i, field)?;
            let value = self.text[after..].trim_start();
            value
                .starts_with('"')
                .then(|| self.text.len() - value.len())
        })
    }

    /// The offset just past `field:` when an identifier `field` starts at `i` and a colon
    /// follows it.
    fn after_field_colon(&self, i: usize, field: &str) -> Option<usize> {
        let ident = |c: char| c.is_alphanumeric() || c == '_';
        if self.text[..i].chars().next_back().is_some_and(ident)
            || self.text[i + field.len()..]
                .chars()
                .next()
                .is_some_and(ident)
        {
            return None;
        }
        let rest = self.text[i + field.len()..].trim_start();
        rest.strip_prefix(':').map(|r| self.text.len() - r.len())
    }

    /// The offset just past the first `field:` in `from..to`.
    fn find_field(&self, field: &str, from: usize, to: usize) -> Option<usize> {
        self.text
            .get(from..to)?
            .match_indices(field)
            .find_map(|(i, _)| self.after_field_colon(from + i, field))
    }

    /// The offset of `"key"` used as a key (followed by a colon) in the top-level map `section`.
    fn key_offset(&self, section: &str, key: &str) -> Option<usize> {
        let start = self.top_level_field(section);
        start
            .and_then(|start| self.map_key_from(key, start))
            .or_else(|| self.any_key_offset(section, key, 0))
    }

    /// `"key"` used as a key after `from`.
    fn map_key_from(&self, key: &str, from: usize) -> Option<usize> {
        let needle = format!("\"{key}\"");
        self.text
            .get(from..)?
            .match_indices(&needle)
            .find_map(|(i, _)| {
                let at = from + i;
                let rest = self.text[at + needle.len()..].trim_start();
                rest.starts_with(':').then_some(at)
            })
    }

    /// `"key"` as a key of a map in any field `section:` at or after `from` (nested ones too:
    /// `replace: (resources: {..})`, a template's `resources`).
    pub fn any_key_offset(&self, section: &str, key: &str, from: usize) -> Option<usize> {
        self.text
            .match_indices(section)
            .filter(|&(i, _)| i >= from)
            .filter_map(|(i, _)| self.after_field_colon(i, section))
            .find_map(|after| {
                let end = self.value_end(after);
                self.map_key_from(key, after).filter(|&o| o < end)
            })
    }

    /// The offset just past `field:` directly inside `Pipeline(...)`, skipping strings and
    /// comments, so a section is found whatever order the file declares them in.
    fn top_level_field(&self, field: &str) -> Option<usize> {
        let bytes = self.text.as_bytes();
        let ident = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
        let (mut i, mut depth) = (0, 0usize);
        while i < bytes.len() {
            match bytes[i] {
                b'"' => {
                    i += 1;
                    while i < bytes.len() && bytes[i] != b'"' {
                        i += if bytes[i] == b'\\' { 2 } else { 1 };
                    }
                }
                b'/' if bytes.get(i + 1) == Some(&b'/') => {
                    while i < bytes.len() && bytes[i] != b'\n' {
                        i += 1;
                    }
                }
                b'/' if bytes.get(i + 1) == Some(&b'*') => {
                    i = self.text[i + 2..]
                        .find("*/")
                        .map_or(bytes.len(), |e| i + 2 + e + 1);
                }
                b'(' | b'[' | b'{' => depth += 1,
                b')' | b']' | b'}' => depth = depth.saturating_sub(1),
                b if depth == 1 && ident(b) && (i == 0 || !ident(bytes[i - 1])) => {
                    let start = i;
                    while i < bytes.len() && ident(bytes[i]) {
                        i += 1;
                    }
                    if &self.text[start..i] == field
                        && let Some(after) = self.after_field_colon(start, field)
                    {
                        return Some(after);
                    }
                    continue;
                }
                _ => {}
            }
            i += 1;
        }
        None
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

    #[test]
    fn locates_a_pass_that_shares_its_name_with_a_resource() {
        let text = r#"// passes: "b" is named in a comment
Pipeline(
    resources: { "b": Texture(format: R16Float, size: Output(1.0)) },
    passes: [
        Compute(name: "a", writes: ["x"], bind: { "v": "b" }),
        Compute(name: "b", dispatch: PerTexel("b"),
            writes: ["b"], bind: { "v": "b" }),
    ],
    views: { "b": (resource: "b") },
)"#;
        let src = SourceFile::new("p.ron", text);
        assert_eq!(src.locate_pass("b").to_string(), "p.ron:6:23");
        assert_eq!(src.locate_in_pass("v", "b", None).to_string(), "p.ron:7:36");
        assert_eq!(
            src.locate_in_pass("b", "b", Some("writes")).to_string(),
            "p.ron:7:22"
        );
        assert_eq!(src.locate_in_pass("b", "b", None).to_string(), "p.ron:6:47");
        // Not in the pass: the first occurrence anywhere, then the pass itself.
        assert_eq!(src.locate_in_pass("x", "b", None).to_string(), "p.ron:5:37");
        assert_eq!(
            src.locate_in_pass("zz", "b", None).to_string(),
            "p.ron:6:23"
        );
        assert_eq!(src.locate_key("resources", "b").to_string(), "p.ron:3:18");
        assert_eq!(src.locate_key("views", "b").to_string(), "p.ron:9:14");
        assert_eq!(
            src.locate_in_key("views", "b", "b").to_string(),
            "p.ron:9:30"
        );
        assert_eq!(src.pass_offset("b", 1), None);
    }
}
