//! Phase 1: read and parse a pipeline file, with the file and line:col on every syntax error.

use crate::{GraphError, LineCol, Pipeline, SourceFile};
use std::path::Path;

/// A parsed pipeline together with the text it came from (for error locations).
#[derive(Debug, Clone)]
pub struct LoadedPipeline {
    pub source: SourceFile,
    pub pipeline: Pipeline,
}

pub fn load(path: &Path) -> Result<LoadedPipeline, GraphError> {
    let text = std::fs::read_to_string(path).map_err(|e| GraphError::Io {
        location: crate::Location {
            path: path.to_owned(),
            at: None,
        },
        reason: e.to_string(),
    })?;
    parse(SourceFile::new(path, text))
}

pub fn parse(source: SourceFile) -> Result<LoadedPipeline, GraphError> {
    // `enabled_if: Param("x")` reads better than `enabled_if: Some(Param("x"))`.
    let options =
        ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
    match options.from_str::<Pipeline>(&source.text) {
        Ok(pipeline) => Ok(LoadedPipeline { source, pipeline }),
        Err(e) => Err(GraphError::Parse {
            location: source.location(Some(LineCol {
                line: e.span.start.line.max(1),
                col: e.span.start.col.max(1),
            })),
            message: e.code.to_string(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn syntax_errors_carry_line_and_column() {
        let src = SourceFile::new("bad.ron", "Pipeline(\n  resources: {,\n)");
        let err = parse(src).expect_err("malformed");
        let text = err.to_string();
        assert!(text.starts_with("bad.ron:2:"), "{text}");
    }

    #[test]
    fn a_duplicate_key_is_an_error() {
        let src = SourceFile::new(
            "dup.ron",
            r#"Pipeline(resources: {"a": Sampler(Linear), "a": Sampler(Linear)}, passes: [], views: {})"#,
        );
        let text = parse(src).expect_err("duplicate").to_string();
        assert!(text.contains("`a` is declared twice"), "{text}");
    }
}
