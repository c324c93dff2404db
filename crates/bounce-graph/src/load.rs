//! Phase 1: read and parse a pipeline file (syntax errors with the file and line:col), then the
//! files it extends, and compose them ([`crate::compose`]).

use crate::compose::{Composed, apply};
use crate::paths;
use crate::{GraphError, GraphErrors, LineCol, Pipeline, PipelineFile, Provenance, SourceFile};
use std::path::{Path, PathBuf};

/// A composed pipeline together with the text of every file it came from (for error locations).
#[derive(Debug, Clone)]
pub struct LoadedPipeline {
    /// The file that was loaded (the last of its `extends` chain).
    pub source: SourceFile,
    pub pipeline: Pipeline,
    /// Every file of the chain and where each declaration is spelled.
    pub provenance: Provenance,
}

impl LoadedPipeline {
    /// Every file this pipeline was composed from, the base of the chain first and the loaded file
    /// last: what a hot reload watches.
    pub fn files(&self) -> Vec<&Path> {
        self.provenance.paths()
    }
}

/// Reads a file of an `extends` chain.
pub type ReadFile<'a> = &'a dyn Fn(&Path) -> std::io::Result<String>;

fn read_from_disk(path: &Path) -> std::io::Result<String> {
    std::fs::read_to_string(path)
}

pub fn load(path: &Path) -> Result<LoadedPipeline, GraphErrors> {
    load_with(path, &read_from_disk)
}

/// [`load`] with files read by `read` (tests compose in-memory files).
pub fn load_with(path: &Path, read: ReadFile<'_>) -> Result<LoadedPipeline, GraphErrors> {
    let text = read(path).map_err(|e| GraphError::Io {
        location: crate::Location {
            path: path.to_owned(),
            at: None,
        },
        reason: e.to_string(),
    })?;
    parse_with(SourceFile::new(path, text), read)
}

/// Parses `source`; the files it extends are read from disk, relative to its path.
pub fn parse(source: SourceFile) -> Result<LoadedPipeline, GraphErrors> {
    parse_with(source, &read_from_disk)
}

pub fn parse_with(source: SourceFile, read: ReadFile<'_>) -> Result<LoadedPipeline, GraphErrors> {
    let top = source.clone();
    // The chain from the loaded file down to the base.
    let mut chain: Vec<(SourceFile, PipelineFile)> = Vec::new();
    let mut next = source;
    loop {
        let file = parse_file(&next)?;
        let extends = file.extends.clone();
        chain.push((next, file));
        let Some(extends) = extends else { break };
        let (including, _) = &chain[chain.len() - 1];
        let location = including.locate_after_field("extends", &extends);
        let path = paths::clean(&including.dir().join(&extends));
        let identity = paths::identity;
        if let Some(first) = chain
            .iter()
            .position(|(f, _)| identity(&f.path) == identity(&path))
        {
            let mut files: Vec<String> = chain[first..]
                .iter()
                .map(|(f, _)| f.path.display().to_string())
                .collect();
            files.push(path.display().to_string());
            return Err(GraphError::ExtendsCycle { location, files }.into());
        }
        let text = read(&path).map_err(|e| GraphError::BadBase {
            location,
            base: path.clone(),
            reason: e.to_string(),
        })?;
        next = SourceFile::new(path, text);
    }

    let mut composed = Composed::empty();
    let mut errors = Vec::new();
    let mut included = Vec::new();
    for (source, mut file) in chain.into_iter().rev() {
        // The passes so far spell their shaders relative to the file they came from; this file
        // reaches that file's folder through the folder of its `extends` path.
        if let Some(dir) = file.extends.as_deref().and_then(|e| Path::new(e).parent()) {
            rebase_shaders(&mut composed.pipeline, dir);
        }
        let includes = std::mem::take(&mut file.include);
        let mut inc = Includes {
            read,
            stack: vec![source.path.clone()],
            done: &mut included,
            errors: &mut errors,
        };
        inc.apply(&mut composed, &source, &includes, Path::new(""))?;
        errors.extend(apply(&mut composed, source, file));
    }
    if !errors.is_empty() {
        return Err(GraphErrors(errors));
    }
    Ok(LoadedPipeline {
        source: top,
        pipeline: composed.pipeline,
        provenance: composed.provenance,
    })
}

/// The files of one file's `include`, applied depth first.
struct Includes<'a, 'r> {
    read: ReadFile<'r>,
    /// The files including the one being applied, outermost first (a repeat is a cycle).
    stack: Vec<PathBuf>,
    /// Every file included so far: a second `include` of one (two pieces that both need a
    /// third) applies nothing, as the first already declared its names.
    done: &'a mut Vec<PathBuf>,
    errors: &'a mut Vec<GraphError>,
}

impl Includes<'_, '_> {
    /// Applies the files `names` (spelled in `including`, whose folder is `dir` seen from the
    /// file whose `include` started this) to `composed`.
    fn apply(
        &mut self,
        composed: &mut Composed,
        including: &SourceFile,
        names: &[String],
        dir: &Path,
    ) -> Result<(), GraphError> {
        for name in names {
            let location = including.locate_after_field("include", name);
            let path = paths::clean(&including.dir().join(name));
            let id = paths::identity(&path);
            if let Some(first) = self.stack.iter().position(|p| paths::identity(p) == id) {
                let mut files: Vec<String> = self.stack[first..]
                    .iter()
                    .map(|f| f.display().to_string())
                    .collect();
                files.push(path.display().to_string());
                return Err(GraphError::IncludeCycle { location, files });
            }
            if self.done.iter().any(|p| paths::identity(p) == id) {
                continue;
            }
            let text = (self.read)(&path).map_err(|e| GraphError::BadInclude {
                location: location.clone(),
                file: path.clone(),
                reason: e.to_string(),
            })?;
            let source = SourceFile::new(path.clone(), text);
            let mut file = parse_file(&source)?;
            if let Some(base) = &file.extends {
                return Err(GraphError::Compose {
                    location: source.locate_after_field("extends", base),
                    what: format!("`{}`, an included file,", path.display()),
                    problem: "cannot `extends` another: include that file instead".to_owned(),
                });
            }
            let dir = dir.join(Path::new(name).parent().unwrap_or(Path::new("")));
            self.done.push(path.clone());
            self.stack.push(path);
            let nested = std::mem::take(&mut file.include);
            self.apply(composed, &source, &nested, &dir)?;
            self.stack.pop();
            rebase_file(&mut file, &dir);
            self.errors.extend(apply(composed, source, file));
        }
        Ok(())
    }
}

/// One file, without following its `extends`.
fn parse_file(source: &SourceFile) -> Result<PipelineFile, GraphError> {
    // `enabled_if: Param("x")` reads better than `enabled_if: Some(Param("x"))`.
    let options =
        ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
    options
        .from_str::<PipelineFile>(&source.text)
        .map_err(|e| GraphError::Parse {
            location: source.location(Some(LineCol {
                line: e.span.start.line.max(1),
                col: e.span.start.col.max(1),
            })),
            message: e.code.to_string(),
        })
}

/// Prefixes every relative shader path with `dir` (the base's folder seen from the including
/// file), in the pipeline's passes and its templates'.
fn rebase_shaders(pipeline: &mut Pipeline, dir: &Path) {
    let passes = pipeline.passes.iter_mut().chain(
        pipeline
            .templates
            .iter_mut()
            .flat_map(|t| t.passes.iter_mut()),
    );
    for pass in passes {
        rebase(&mut pass.shader, dir);
    }
}

/// [`rebase_shaders`] for the passes and patches of a file not yet applied (an included file's
/// shaders are spelled relative to it).
fn rebase_file(file: &mut PipelineFile, dir: &Path) {
    file.for_each_pass(&mut |_, pass| rebase(&mut pass.shader, dir));
    file.for_each_patch(&mut |patch| {
        if let Some(shader) = &mut patch.shader {
            rebase(shader, dir);
        }
    });
}

fn rebase(shader: &mut String, dir: &Path) {
    if !dir.as_os_str().is_empty() && Path::new(shader.as_str()).is_relative() {
        *shader = paths::clean(&dir.join(shader.as_str()))
            .display()
            .to_string();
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
