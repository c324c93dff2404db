//! The checked form of a pipeline: names resolved to indices, reads derived from bindings.
//!
//! Produced by [`crate::resolve`]; every later phase can index without failing.

use crate::handles::IdVec;
pub use crate::handles::{PassId, ResourceId};
use crate::{
    Builtin, Condition, Filter, Format, LightKind, LoadedPipeline, Pass, RasterView, Size, View,
};
use std::collections::BTreeSet;

#[derive(Debug, Clone)]
pub struct Graph {
    pub loaded: LoadedPipeline,
    pub passes: IdVec<PassId, PassNode>,
    pub resources: IdVec<ResourceId, ResourceNode>,
    /// The pass that writes each resource (validation guarantees at most one).
    pub writer: IdVec<ResourceId, Option<PassId>>,
    pub output: ResourceId,
    /// The scene's lights the templates were instantiated for, in scene order.
    pub lights: Vec<SceneLight>,
    /// Templates with no instance, because the scene has no light of their kind.
    pub absent: Vec<AbsentTemplate>,
    /// How a name an instance made is spelled in the file (`rsm.sun` -> `rsm.{light}`).
    pub origin: std::collections::BTreeMap<String, String>,
    /// The template that made an instance's pass or resource.
    pub template_of: std::collections::BTreeMap<String, String>,
}

/// What the compiler needs to know of one light of the scene.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct SceneLight {
    /// Unique in the scene; part of the instanced passes' and textures' names.
    pub name: String,
    pub kind: LightKind,
    /// The parts of its light the scene gives it, by name, which a template's passes test with
    /// `LightHas("name")`: the pipeline names them, the scene decides (a scene light written
    /// with `indirect: false` lacks `"indirect"`).
    pub parts: BTreeSet<String>,
}

impl SceneLight {
    pub fn new(name: &str, kind: LightKind, parts: &[&str]) -> Self {
        SceneLight {
            name: name.to_owned(),
            kind,
            parts: parts.iter().map(|&p| p.to_owned()).collect(),
        }
    }

    pub fn has(&self, part: &str) -> bool {
        self.parts.contains(part)
    }

    /// One light of each kind (`directional0`, `spot0`, `point0`), so that validating a pipeline
    /// without a scene (`bounce check`) instantiates, and so checks, every template. They have
    /// no parts: validation checks every pass whatever its condition.
    pub fn probe() -> Vec<SceneLight> {
        LightKind::ALL
            .iter()
            .map(|&kind| SceneLight::new(&format!("{}0", kind.as_str()), kind, &[]))
            .collect()
    }
}

/// A template that produced no pass for this scene.
#[derive(Debug, Clone, PartialEq)]
pub struct AbsentTemplate {
    pub template: String,
    /// The kind the scene has no light of.
    pub kind: LightKind,
    /// Every kind the template serves (its `for_each`).
    pub serves: Vec<LightKind>,
    /// Its passes as spelled in the template (`rsm.{light}`).
    pub passes: Vec<String>,
}

impl AbsentTemplate {
    /// The plan dump's line: `shadow.{light}, ...: template `point` has no instance: the scene
    /// has no point light`; a template for several kinds names the kind it has no instance of.
    pub fn describe(&self) -> String {
        let which = if self.serves.len() > 1 {
            format!(" {}", self.kind.as_str())
        } else {
            String::new()
        };
        format!(
            "{}: template `{}` has no{which} instance: the scene has no {} light",
            self.passes.join(", "),
            self.template,
            self.kind.as_str()
        )
    }
}

#[derive(Debug, Clone)]
pub struct ResourceNode {
    pub name: String,
    pub kind: ResourceKind,
    /// For resources of a template instance: the index of its light in [`Graph::lights`]. A
    /// `Builtin(Light)` block is filled from that light (`None`: the scene's first light).
    pub light: Option<usize>,
    /// Set on a texture no pass writes that the frame clears instead, and why: the value of an
    /// accumulation before its first instance, or an accumulation no light contributes to.
    pub cleared: Option<String>,
    /// `NAME@last_frame`: the texture `NAME` as the previous frame left it
    /// ([`crate::HISTORY_SUFFIX`]); no pass writes it.
    pub history_of: Option<ResourceId>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ResourceKind {
    Texture {
        format: Format,
        size: Size,
        clear: Option<[f64; 4]>,
        cube: bool,
    },
    Uniform {
        params: Vec<String>,
    },
    Builtin(Builtin),
    Sampler(Filter),
    /// The scene's triangles in a BVH (a storage buffer the engine builds from the geometry).
    SceneBvh,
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
    /// For a pass of a template instance: the index of its light in [`Graph::lights`].
    pub light: Option<usize>,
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
    /// Runs `kernel` on the CPU; `params` are (the kernel's setting, the pipeline parameter).
    Host {
        kernel: String,
        params: Vec<(String, String)>,
        /// A Bool parameter (`once_settled` in the file): while it is on, the kernel runs only
        /// in the frame a still view settles (its history full, or the caller's last frame) and
        /// the frames before copy its `color` input through, so a still view pays the kernel
        /// once rather than in every frame of its history.
        once_settled: Option<String>,
    },
}

impl PassKind {
    /// A pass with no shader: the runtime runs it on the CPU.
    pub fn is_host(&self) -> bool {
        matches!(self, PassKind::Host { .. })
    }

    /// The shader entry points the pass runs (a fragment entry the shader lacks is a depth-only
    /// pass's and runs nothing).
    pub fn entry_points(&self) -> Vec<&str> {
        match self {
            PassKind::Raster {
                vertex, fragment, ..
            }
            | PassKind::Fullscreen { vertex, fragment } => vec![vertex, fragment],
            PassKind::Compute { entry, .. } => vec![entry],
            PassKind::Host { .. } => Vec::new(),
        }
    }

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
            PassKind::Host { kernel, .. } => format!("host {kernel}"),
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
    /// `(from, to)` pairs, in declaration order: readers of `to` read `from` (one for
    /// `Fallback::Forward`, several for `Fallback::Forwards`).
    Forward(Vec<(ResourceId, ResourceId)>),
}

impl ResolvedFallback {
    /// The `(from, to)` pairs it forwards (none for a clear).
    pub fn forwards(&self) -> &[(ResourceId, ResourceId)] {
        match self {
            ResolvedFallback::Clear(_) => &[],
            ResolvedFallback::Forward(pairs) => pairs,
        }
    }
}

impl Graph {
    /// How the plan dump names a light: its kind, and each part the passes' conditions test
    /// that it lacks (`bulb (point, no indirect)`).
    pub fn describe_light(&self, light: &SceneLight) -> String {
        let mut tested = BTreeSet::new();
        for c in self.passes.iter().filter_map(|p| p.condition.as_ref()) {
            crate::conditions::light_parts(c, &mut tested);
        }
        let lacks: String = tested
            .iter()
            .filter(|p| !light.has(p))
            .map(|p| format!(", no {p}"))
            .collect();
        format!("{} ({}{lacks})", light.name, light.kind.as_str())
    }

    pub fn resource_id(&self, name: &str) -> Option<ResourceId> {
        self.resources.position(|r| r.name == name)
    }

    pub fn pass_id(&self, name: &str) -> Option<PassId> {
        self.passes.position(|p| p.name == name)
    }

    pub fn view(&self, name: &str) -> Option<&View> {
        self.loaded.pipeline.views.get(name)
    }

    pub fn default_view(&self) -> Option<&str> {
        self.loaded.pipeline.views.keys().next()
    }

    /// The declaration this node was resolved from (for its file location, say); for a pass of a
    /// template instance, the instance with the light's name spelled in.
    pub fn declared_pass(&self, id: PassId) -> Option<&Pass> {
        self.loaded.pipeline.passes.get(id.index())
    }

    /// The spelling of `name` in the file: its template form for a name an instance made.
    pub fn spelled<'a>(&'a self, name: &'a str) -> &'a str {
        self.origin.get(name).map_or(name, String::as_str)
    }

    /// The template that made an instance's pass or resource.
    pub fn template_of(&self, name: &str) -> Option<&str> {
        self.template_of.get(name).map(String::as_str)
    }

    /// Where pass `name` is declared (in its template, for an instance's pass), in whichever file
    /// of the pipeline declares it.
    pub fn locate_pass(&self, name: &str) -> crate::Location {
        self.loaded
            .provenance
            .locate_pass(self.template_of(name), self.spelled(name))
    }

    /// Where `name` is spelled in the declaration of pass `pass` (or in a patch of it).
    pub fn locate_in_pass(&self, name: &str, pass: &str) -> crate::Location {
        self.loaded.provenance.locate_in_pass(
            self.template_of(pass),
            self.spelled(pass),
            self.spelled(name),
            None,
        )
    }

    /// Where resource `name` is declared (in its template, for an instance's resource).
    pub fn locate_resource(&self, name: &str) -> crate::Location {
        self.loaded.provenance.locate_key(
            self.template_of(name),
            crate::Section::Resource,
            self.spelled(name),
        )
    }

    /// Where `name` is spelled in the declaration of view `view`.
    pub fn locate_in_view(&self, view: &str, name: &str) -> crate::Location {
        self.loaded
            .provenance
            .locate_in_key(None, crate::Section::View, view, name)
    }

    /// The text of the line a location points at, in whichever file of the pipeline it is.
    pub fn line_text(&self, location: &crate::Location) -> Option<&str> {
        let at = location.at?;
        let file = self
            .loaded
            .provenance
            .files
            .iter()
            .find(|f| f.path == location.path)?;
        file.text.lines().nth(at.line.checked_sub(1)?)
    }

    /// Where pass `id` came from, for the plan dump: `pipelines/rsm.ron:66`, and the files that
    /// copied or patched it.
    pub fn pass_provenance(&self, id: PassId) -> String {
        let name = &self.passes[id].name;
        self.loaded
            .provenance
            .describe_pass(self.template_of(name), self.spelled(name))
    }

    /// The light a pass of a template instance belongs to.
    pub fn pass_light(&self, id: PassId) -> Option<&SceneLight> {
        self.passes.get(id)?.light.map(|l| &self.lights[l])
    }
}
