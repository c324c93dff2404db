//! The checked form of a pipeline: names resolved to indices, reads derived from bindings.
//!
//! Produced by [`crate::resolve`]; every later phase can index without failing.

use crate::{Builtin, Condition, Filter, Format, LoadedPipeline, Pass, RasterView, Size, View};

pub type PassId = usize;
pub type ResourceId = usize;

#[derive(Debug, Clone)]
pub struct Graph {
    pub loaded: LoadedPipeline,
    pub passes: Vec<PassNode>,
    pub resources: Vec<ResourceNode>,
    /// The pass that writes each resource (validation guarantees at most one).
    pub writer: Vec<Option<PassId>>,
    pub output: ResourceId,
}

#[derive(Debug, Clone)]
pub struct ResourceNode {
    pub name: String,
    pub kind: ResourceKind,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ResourceKind {
    Texture {
        format: Format,
        size: Size,
        clear: Option<[f64; 4]>,
    },
    Uniform {
        params: Vec<String>,
    },
    Builtin(Builtin),
    Sampler(Filter),
}

impl ResourceKind {
    pub fn is_texture(&self) -> bool {
        matches!(self, ResourceKind::Texture { .. })
    }
}

#[derive(Debug, Clone)]
pub struct PassNode {
    pub name: String,
    pub kind: PassKind,
    pub shader: String,
    /// Colour targets (raster/fullscreen) or storage targets (compute), in declaration order.
    pub writes: Vec<ResourceId>,
    pub depth: Option<ResourceId>,
    /// Textures read, from the bindings and the explicit `reads` list. The `@view` binding is
    /// resolved per compile, so it is not listed here.
    pub reads: Vec<ResourceId>,
    pub bindings: Vec<Binding>,
    pub condition: Option<Condition>,
    pub fallback: Option<ResolvedFallback>,
    pub side_effect: bool,
}

impl PassNode {
    /// True when a binding of this pass takes the texture of the requested view.
    pub fn reads_view(&self) -> bool {
        self.bindings
            .iter()
            .any(|b| matches!(b.target, BindTarget::View))
    }

    /// Every texture this pass writes, colour and depth.
    pub fn all_writes(&self) -> impl Iterator<Item = ResourceId> + '_ {
        self.writes.iter().copied().chain(self.depth)
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum PassKind {
    Raster {
        view: RasterView,
        vertex: String,
        fragment: String,
    },
    Fullscreen {
        vertex: String,
        fragment: String,
    },
    Compute {
        entry: String,
        dispatch: ResolvedDispatch,
    },
}

impl PassKind {
    pub fn describe(&self) -> String {
        match self {
            PassKind::Raster {
                view: RasterView::Camera,
                ..
            } => "raster(camera)".to_owned(),
            PassKind::Raster {
                view: RasterView::Light(kind),
                ..
            } => format!("raster(light {kind:?})").to_lowercase(),
            PassKind::Fullscreen { .. } => "fullscreen".to_owned(),
            PassKind::Compute { .. } => "compute".to_owned(),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum ResolvedDispatch {
    PerTexel(ResourceId),
    Workgroups(u32, u32, u32),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Binding {
    /// The shader variable's name.
    pub variable: String,
    pub target: BindTarget,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BindTarget {
    Resource(ResourceId),
    /// The texture of whichever view was requested.
    View,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ResolvedFallback {
    Clear(ResourceId),
    Forward { from: ResourceId, to: ResourceId },
}

impl Graph {
    pub fn resource_id(&self, name: &str) -> Option<ResourceId> {
        self.resources.iter().position(|r| r.name == name)
    }

    pub fn pass_id(&self, name: &str) -> Option<PassId> {
        self.passes.iter().position(|p| p.name == name)
    }

    pub fn view(&self, name: &str) -> Option<&View> {
        self.loaded.pipeline.views.get(name)
    }

    pub fn default_view(&self) -> Option<&str> {
        self.loaded.pipeline.views.keys().next()
    }

    /// The declaration this node was resolved from (for its file location, say).
    pub fn declared_pass(&self, id: PassId) -> Option<&Pass> {
        self.loaded.pipeline.passes.get(id)
    }
}
