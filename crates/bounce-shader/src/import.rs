//! `#import "path"` for WGSL: a line-based preprocessor that expands a shader and the modules it
//! imports into one WGSL string, with a map from every line of that string back to the file and
//! line it came from.
//!
//! A preprocessor rather than naga_oil: naga_oil composes naga IR and renames what a module
//! declares (`pcg_hash` becomes a mangled name), so naga's messages, the reflection (binding
//! names are how a pipeline binds) and the text wgpu compiles would all speak of names the user
//! never wrote. Here the composed text is the user's own text, line for line, so every name is
//! unchanged and a span of it maps back to a file and a line by a table lookup. WGSL declarations
//! are order-independent at module scope, which is what makes textual inclusion sufficient.
//!
//! Rules (docs/shaders.md): a directive is a line `#import "relative/path.wgsl"` (leading blanks
//! and a trailing `//` comment allowed); the path is relative to the directory of the file that
//! imports it; each file is included once per composed shader (the first import expands it, later
//! ones expand to nothing), so diamond imports are fine; an import cycle and a missing file are
//! errors at the directive's file:line:col.

use bounce_graph::paths::{clean, identity};
use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// One file of a composition, with its original text.
#[derive(Debug, Clone, PartialEq)]
pub struct ShaderFile {
    /// As the importer named it: the shader's own path as given, an imported one joined to its
    /// importer's directory and cleaned of `.` and `..`.
    pub path: PathBuf,
    pub text: String,
    /// The path it was read from: `path` before cleaning (`..` after a symbolic link is the
    /// link target's parent, so only the file system may resolve it).
    read_from: PathBuf,
    /// Byte offset of each line's start.
    line_starts: Vec<usize>,
}

impl ShaderFile {
    fn new(path: PathBuf, read_from: PathBuf, text: String) -> ShaderFile {
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        ShaderFile {
            path,
            text,
            read_from,
            line_starts,
        }
    }

    /// The number of lines (a final line break ends the last line; it does not start another).
    pub fn line_count(&self) -> usize {
        let starts = self.line_starts.len();
        if self.text.ends_with('\n') {
            starts - 1
        } else {
            starts
        }
    }

    /// The text of 0-based line `line`, without its line break.
    pub fn line(&self, line: usize) -> &str {
        let start = self
            .line_starts
            .get(line)
            .copied()
            .unwrap_or(self.text.len());
        let end = self
            .line_starts
            .get(line + 1)
            .copied()
            .unwrap_or(self.text.len());
        self.text[start..end].trim_end_matches(['\n', '\r'])
    }
}

/// A place in one of the files of a composition.
#[derive(Debug, Clone, PartialEq)]
pub struct Origin<'a> {
    pub file: &'a ShaderFile,
    /// Index of `file` in [`Composed::files`].
    pub file_index: usize,
    /// 1-based.
    pub line: u32,
    /// 1-based, in characters.
    pub col: u32,
    /// Byte offset in `file.text`.
    pub offset: usize,
}

impl Origin<'_> {
    pub fn source_line(&self) -> &str {
        self.file.line(self.line as usize - 1)
    }
}

/// A shader with its imports expanded.
#[derive(Debug, Clone, PartialEq)]
pub struct Composed {
    /// The WGSL naga validates and the GPU compiles.
    pub text: String,
    /// Every file the text was composed from, the shader itself first, then in import order.
    pub files: Vec<ShaderFile>,
    /// Per line of `text`: its start in `text`, the file it came from and its 0-based line there.
    lines: Vec<(usize, usize, usize)>,
}

#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub struct ImportError {
    pub path: PathBuf,
    /// 1-based line and column (characters) of the directive's path.
    pub line: u32,
    pub col: u32,
    pub source_line: String,
    pub kind: ImportErrorKind,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ImportErrorKind {
    /// The imported file cannot be read.
    Missing {
        import: String,
        resolved: PathBuf,
        reason: String,
    },
    /// The chain of files from the one that is imported again back to itself.
    Cycle(Vec<PathBuf>),
    /// `#import` not followed by one quoted path.
    Syntax,
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}: ", self.path.display(), self.line, self.col)?;
        match &self.kind {
            ImportErrorKind::Missing {
                import,
                resolved,
                reason,
            } => write!(
                f,
                "cannot import `{import}` ({}): {reason}",
                resolved.display()
            )?,
            ImportErrorKind::Cycle(chain) => {
                let names: Vec<String> = chain.iter().map(|p| p.display().to_string()).collect();
                write!(f, "import cycle: {}", names.join(" -> "))?;
            }
            ImportErrorKind::Syntax => {
                write!(f, "expected `#import \"path\"` (one quoted path)")?;
            }
        }
        crate::error::write_excerpt(f, self.line, self.col, &self.source_line)
    }
}

/// What a line is to the preprocessor.
enum Directive<'a> {
    None,
    /// The quoted path and the byte column of its opening quote.
    Import(&'a str, usize),
    Malformed(usize),
}

fn directive(line: &str) -> Directive<'_> {
    let body = line.trim_start();
    let Some(rest) = body.strip_prefix("#import") else {
        return Directive::None;
    };
    let indent = line.len() - body.len();
    let after = rest.trim_start();
    let quote = line.len() - after.len();
    if !rest.starts_with([' ', '\t']) || !after.starts_with('"') {
        return Directive::Malformed(indent);
    }
    let Some(end) = after[1..].find('"') else {
        return Directive::Malformed(quote);
    };
    let path = &after[1..1 + end];
    let tail = after[end + 2..].trim();
    if path.is_empty() || !(tail.is_empty() || tail.starts_with("//")) {
        return Directive::Malformed(quote);
    }
    Directive::Import(path, quote)
}

struct Composer<'l> {
    read: &'l mut dyn FnMut(&Path) -> std::io::Result<String>,
    out: Composed,
    /// Identities of the files included so far, by index in `out.files`.
    included: Vec<PathBuf>,
    /// Indices of the files being expanded, outermost first.
    stack: Vec<usize>,
}

impl Composer<'_> {
    fn expand(&mut self, file: usize) -> Result<(), Box<ImportError>> {
        self.stack.push(file);
        let line_count = self.out.files[file].line_count();
        for line in 0..line_count {
            let text = self.out.files[file].line(line).to_owned();
            match directive(&text) {
                Directive::None => self.push_line(file, line, &text),
                Directive::Malformed(col) => {
                    return Err(self.error(file, line, col, ImportErrorKind::Syntax));
                }
                Directive::Import(import, col) => {
                    let importer = &self.out.files[file].read_from;
                    let read_from = importer.parent().unwrap_or(Path::new("")).join(import);
                    let path = clean(&read_from);
                    let id = identity(&read_from);
                    if let Some(pos) = self.stack.iter().position(|&f| self.included[f] == id) {
                        let mut chain: Vec<PathBuf> = self.stack[pos..]
                            .iter()
                            .map(|&f| self.out.files[f].path.clone())
                            .collect();
                        chain.push(path);
                        return Err(self.error(file, line, col, ImportErrorKind::Cycle(chain)));
                    }
                    // Already in this shader (a diamond): the directive expands to nothing.
                    self.push_line(file, line, "");
                    if self.included.contains(&id) {
                        continue;
                    }
                    let module = (self.read)(&read_from).map_err(|e| {
                        let kind = ImportErrorKind::Missing {
                            import: import.to_owned(),
                            resolved: path.clone(),
                            reason: e.to_string(),
                        };
                        self.error(file, line, col, kind)
                    })?;
                    self.out
                        .files
                        .push(ShaderFile::new(path, read_from, module));
                    self.included.push(id);
                    self.expand(self.out.files.len() - 1)?;
                }
            }
        }
        self.stack.pop();
        Ok(())
    }

    fn push_line(&mut self, file: usize, line: usize, text: &str) {
        self.out.lines.push((self.out.text.len(), file, line));
        self.out.text.push_str(text);
        self.out.text.push('\n');
    }

    fn error(
        &self,
        file: usize,
        line: usize,
        byte_col: usize,
        kind: ImportErrorKind,
    ) -> Box<ImportError> {
        let source = &self.out.files[file];
        let text = source.line(line);
        Box::new(ImportError {
            path: source.path.clone(),
            line: line as u32 + 1,
            col: text[..byte_col.min(text.len())].chars().count() as u32 + 1,
            source_line: text.to_owned(),
            kind,
        })
    }
}

impl Composed {
    /// Expands the imports of the shader at `path` whose text is `text`; imported files are read
    /// with `read` (the file system in [`Composed::load`], anything in tests).
    pub fn compose(
        path: &Path,
        text: String,
        read: &mut dyn FnMut(&Path) -> std::io::Result<String>,
    ) -> Result<Composed, Box<ImportError>> {
        let mut composer = Composer {
            read,
            out: Composed {
                text: String::with_capacity(text.len()),
                files: vec![ShaderFile::new(path.to_owned(), path.to_owned(), text)],
                lines: Vec::new(),
            },
            included: vec![identity(path)],
            stack: Vec::new(),
        };
        composer.expand(0)?;
        Ok(composer.out)
    }

    /// [`Composed::compose`] reading imported files from disk.
    pub fn from_disk(path: &Path, text: String) -> Result<Composed, Box<ImportError>> {
        Composed::compose(path, text, &mut |p| std::fs::read_to_string(p))
    }

    /// The file, line and column a byte offset of [`Composed::text`] came from.
    pub fn locate(&self, offset: usize) -> Origin<'_> {
        let offset = offset.min(self.text.len());
        let index = self
            .lines
            .partition_point(|&(start, _, _)| start <= offset)
            .saturating_sub(1);
        let (start, file_index, line) = self.lines.get(index).copied().unwrap_or((0, 0, 0));
        let file = &self.files[file_index];
        let text = file.line(line);
        // Lines are copied verbatim, so the offset within the line is the same in both texts
        // (past a directive's empty line it clamps to the line's end).
        let mut within = (offset - start).min(text.len());
        while !text.is_char_boundary(within) {
            within -= 1;
        }
        Origin {
            file,
            file_index,
            line: line as u32 + 1,
            col: text[..within].chars().count() as u32 + 1,
            offset: file.line_starts.get(line).copied().unwrap_or(0) + within,
        }
    }

    /// A byte range of [`Composed::text`] as a range of one original file: the file of its start,
    /// cut at the end of the line its start is on when it runs into another file.
    pub fn map_range(&self, range: Range<usize>) -> (usize, Range<usize>) {
        let start = self.locate(range.start);
        let end = self.locate(range.end.max(range.start));
        let end_offset = if end.file_index == start.file_index && end.offset >= start.offset {
            end.offset
        } else {
            start.file.line_starts[start.line as usize - 1] + start.source_line().len()
        };
        (start.file_index, start.offset..end_offset)
    }
}
