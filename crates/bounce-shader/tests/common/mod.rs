//! What the shader tests share: where a piece of a fixture is, and the assertion that an error
//! names that place (file:line:col) and shows its source line.
// Each test binary compiles its own copy and uses only some of the helpers.
#![allow(dead_code)]

use std::path::Path;

/// 1-based line of the first line of `text` containing `marker`, the 1-based column of `needle`
/// in it, and the line.
pub fn position_in(text: &str, marker: &str, needle: &str) -> (usize, usize, String) {
    let (index, line) = text
        .lines()
        .enumerate()
        .find(|(_, l)| l.contains(marker))
        .unwrap_or_else(|| panic!("no line with `{marker}`"));
    let col = line.find(needle).unwrap_or_else(|| panic!("no `{needle}`")) + 1;
    (index + 1, col, line.to_owned())
}

/// [`position_in`] the text of `file`.
pub fn position(file: &Path, marker: &str, needle: &str) -> (usize, usize, String) {
    let text = std::fs::read_to_string(file)
        .unwrap_or_else(|e| panic!("the fixture {}: {e}", file.display()));
    position_in(&text, marker, needle)
}

/// The message starts with `path:line:col: ` and shows that source line with its number.
pub fn assert_located(message: &str, path: &Path, (line, col, source): (usize, usize, String)) {
    let first = message.lines().next().expect("a message");
    let prefix = format!("{}:{line}:{col}: ", path.display());
    assert!(
        first.starts_with(&prefix),
        "expected `{prefix}`, got:\n{message}"
    );
    let shown = message.lines().skip(1).any(|l| {
        l.trim_end().ends_with(source.trim_end()) && l.trim_start().starts_with(&line.to_string())
    });
    assert!(shown, "expected line {line} `{source}` in:\n{message}");
}
