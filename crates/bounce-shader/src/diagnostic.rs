//! naga's errors rendered against the original files of a composed shader.
//!
//! naga reports spans of the composed text it parsed; rendered as they are, an error in an
//! imported module would show a line number of the composed string. Each span is mapped back
//! through [`Composed`] to its file, and the report is rendered by codespan-reporting (what naga
//! itself uses, so a shader without imports reads exactly as before) with one source per file.

use crate::import::Composed;
use codespan_reporting::diagnostic::{Diagnostic, Label};
use codespan_reporting::files::SimpleFiles;
use codespan_reporting::term;

/// `path:line:col: MESSAGE` on the first line (a tool reading stderr's first line finds the place
/// there), then the excerpts of every label, each in its own file, then the notes.
pub(crate) fn render(
    composed: &Composed,
    message: &str,
    labels: &[(naga::Span, String)],
    notes: Vec<String>,
) -> String {
    let mut files = SimpleFiles::new();
    for file in &composed.files {
        files.add(file.path.display().to_string(), file.text.as_str());
    }
    let mut header = None;
    let mut mapped = Vec::new();
    for (span, text) in labels {
        let Some(range) = span.to_range() else {
            continue;
        };
        if header.is_none() {
            let at = composed.locate(range.start);
            header = Some(format!(
                "{}:{}:{}: {message}",
                at.file.path.display(),
                at.line,
                at.col
            ));
        }
        let (file, range) = composed.map_range(range);
        mapped.push(Label::primary(file, range).with_message(text.clone()));
    }
    let header =
        header.unwrap_or_else(|| format!("{}: {message}", composed.files[0].path.display()));
    let diagnostic = Diagnostic::error()
        .with_message(message)
        .with_labels(mapped)
        .with_notes(notes);
    let report = term::emit_into_string(&term::Config::default(), &files, &diagnostic)
        .unwrap_or_else(|e| format!("(the source excerpt cannot be shown: {e})"));
    // codespan starts with `error: MESSAGE`, which the header already says.
    let excerpt = report
        .split_once('\n')
        .filter(|(first, _)| first.starts_with("error"))
        .map_or(report.as_str(), |(_, rest)| rest);
    format!("{header}\n{}", excerpt.trim_end())
}
