//! Shader errors: every one names the file, line and column, and shows the source line.

use crate::import::ImportError;
use std::fmt;
use std::path::PathBuf;
use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum ShaderError {
    #[error("{path}: cannot read the shader (named by pass `{pass}`): {reason}")]
    Io {
        path: PathBuf,
        pass: String,
        reason: String,
    },
    /// An `#import` that cannot be expanded (a missing file, a cycle), at the directive.
    #[error("{0}")]
    Import(Box<ImportError>),
    /// naga's own report, already rendered with file:line:col and the source line (of the file
    /// the error is in, an imported module included).
    #[error("{rendered}")]
    Naga { rendered: String },
    #[error("{0}")]
    Binding(Box<BindingError>),
}

/// A mismatch between a shader and the pipeline that uses it.
#[derive(Debug, Clone, PartialEq)]
pub struct BindingError {
    /// The file the offending declaration is in (an imported module's, if it is there).
    pub path: PathBuf,
    /// 1-based; `None` when the problem has no place in the shader (a missing variable).
    pub line: Option<u32>,
    pub col: Option<u32>,
    pub source_line: Option<String>,
    pub pass: String,
    pub message: String,
}

impl fmt::Display for BindingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.path.display())?;
        if let (Some(line), Some(col)) = (self.line, self.col) {
            write!(f, ":{line}:{col}")?;
        }
        write!(f, ": pass `{}`: {}", self.pass, self.message)?;
        if let (Some(text), Some(line), Some(col)) = (&self.source_line, self.line, self.col) {
            write_excerpt(f, line, col, text)?;
        }
        Ok(())
    }
}

/// The source line under a message, with a caret at the column:
/// ```text
///    |
/// 12 | let x = y;
///    |         ^
/// ```
pub(crate) fn write_excerpt(
    f: &mut fmt::Formatter<'_>,
    line: u32,
    col: u32,
    text: &str,
) -> fmt::Result {
    let gutter = line.to_string().len();
    write!(
        f,
        "\n{:gutter$} |\n{line} | {text}\n{:gutter$} | {:>col$}",
        "",
        "",
        "^",
        col = col as usize
    )
}

impl ShaderError {
    pub fn binding(e: BindingError) -> Self {
        ShaderError::Binding(Box::new(e))
    }
}

impl From<Box<ImportError>> for ShaderError {
    fn from(e: Box<ImportError>) -> Self {
        ShaderError::Import(e)
    }
}
