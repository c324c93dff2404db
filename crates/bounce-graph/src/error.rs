//! Everything that can be wrong with a pipeline, each naming the culprit and where it is written.

use crate::Location;
use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum GraphError {
    #[error("{location}: cannot read the pipeline file: {reason}")]
    Io { location: Location, reason: String },

    #[error("{location}: malformed pipeline: {message}")]
    Parse { location: Location, message: String },

    #[error("{location}: pass `{pass}` uses `{resource}`, which is not a declared resource")]
    UnknownResource {
        location: Location,
        pass: String,
        resource: String,
    },

    #[error("{location}: pass `{pass}` reads `{resource}`, but no pass writes it")]
    NoProducer {
        location: Location,
        pass: String,
        resource: String,
    },

    #[error("{location}: `{resource}` is written by both `{first}` and `{second}`")]
    DuplicateWriter {
        location: Location,
        resource: String,
        first: String,
        second: String,
    },

    #[error("{location}: cycle detected: {}", passes.join(" -> "))]
    Cycle {
        location: Location,
        passes: Vec<String>,
    },

    #[error("{location}: {what}: `{a}` is {a_desc} but `{b}` is {b_desc}")]
    Mismatch {
        location: Location,
        what: String,
        a: String,
        a_desc: String,
        b: String,
        b_desc: String,
    },

    #[error("{location}: `{name}` is not a declared parameter{context}")]
    UnknownParameter {
        location: Location,
        name: String,
        context: String,
    },

    #[error("{location}: parameter `{name}` {problem}")]
    BadParameter {
        location: Location,
        name: String,
        problem: String,
    },

    #[error("{location}: `{feature}` is not a scene feature (known: {})", crate::SCENE_FEATURES.join(", "))]
    UnknownFeature { location: Location, feature: String },

    #[error("{location}: pass `{pass}`: {problem}")]
    BadPass {
        location: Location,
        pass: String,
        problem: String,
    },

    #[error("{location}: resource `{resource}`: {problem}")]
    BadResource {
        location: Location,
        resource: String,
        problem: String,
    },

    #[error("{location}: cannot read `{}`, the pipeline this file extends: {reason}", base.display())]
    BadBase {
        location: Location,
        base: std::path::PathBuf,
        reason: String,
    },

    #[error("{location}: `extends` makes a cycle: {}", files.join(" -> "))]
    ExtendsCycle {
        location: Location,
        files: Vec<String>,
    },

    #[error("{location}: cannot read `{}`, which this file includes: {reason}", file.display())]
    BadInclude {
        location: Location,
        file: std::path::PathBuf,
        reason: String,
    },

    #[error("{location}: `include` makes a cycle: {}", files.join(" -> "))]
    IncludeCycle {
        location: Location,
        files: Vec<String>,
    },

    /// A change by name that cannot apply: adding a name that exists, replacing, removing or
    /// patching one that does not.
    #[error("{location}: {what} {problem}")]
    Compose {
        location: Location,
        what: String,
        problem: String,
    },

    #[error("{location}: view `{view}` is not declared (views: {})", known.join(", "))]
    UnknownView {
        location: Location,
        view: String,
        known: Vec<String>,
    },
}

impl GraphError {
    pub fn location(&self) -> &Location {
        match self {
            GraphError::Io { location, .. }
            | GraphError::Parse { location, .. }
            | GraphError::UnknownResource { location, .. }
            | GraphError::NoProducer { location, .. }
            | GraphError::DuplicateWriter { location, .. }
            | GraphError::Cycle { location, .. }
            | GraphError::Mismatch { location, .. }
            | GraphError::UnknownParameter { location, .. }
            | GraphError::BadParameter { location, .. }
            | GraphError::UnknownFeature { location, .. }
            | GraphError::BadPass { location, .. }
            | GraphError::BadResource { location, .. }
            | GraphError::UnknownView { location, .. }
            | GraphError::BadBase { location, .. }
            | GraphError::ExtendsCycle { location, .. }
            | GraphError::BadInclude { location, .. }
            | GraphError::IncludeCycle { location, .. }
            | GraphError::Compose { location, .. } => location,
        }
    }
}

/// All the errors found in one pipeline: validation reports every problem, not just the first.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{}", .0.iter().map(|e| e.to_string()).collect::<Vec<_>>().join("\n"))]
pub struct GraphErrors(pub Vec<GraphError>);

impl From<GraphError> for GraphErrors {
    fn from(e: GraphError) -> Self {
        GraphErrors(vec![e])
    }
}
