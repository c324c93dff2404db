//! Change-driven execution, the compiler's half: what each planned pass depends on, its
//! *signature*, and which textures must keep their contents from one frame to the next.
//!
//! The executor skips a pass when nothing it depends on changed since it last ran and reuses
//! what it wrote last time. That is only sound if those outputs are still there, so this module
//! also decides which textures pooling may share.
//!
//! ## Dependencies
//!
//! Derived from the declaration, never written by hand (except `depends_on`):
//! - [`Dependency::Camera`]: binds a `Builtin(Camera)` block or rasterises from the camera;
//! - [`Dependency::Light`]: binds a `Builtin(Light)` block or rasterises from a light (the index
//!   of the scene light; `None` is "the scene's first light");
//! - [`Dependency::Geometry`]: any raster pass from a view draws the scene's meshes and materials;
//! - [`Dependency::Params`]: the parameters of the `Uniform` blocks it binds. Parameters that only
//!   appear in conditions are compile-time: changing them changes the plan itself;
//! - [`Dependency::ViewSettings`]: binds `Builtin(View)` (view mode, scene bounds);
//! - [`Dependency::Frame`]: binds `Builtin(Frame)` or reads a texture's previous frame
//!   (`NAME@last_frame`): it changes with every frame of a history until the history is full;
//! - [`Dependency::Always`]: declared with `depends_on: [Always]` (a pass fed by time, say);
//! - [`Dependency::Inputs`]: the passes producing the textures it reads, after culling and
//!   forwarding (a texture a fallback clears has no producing pass: it is constant).
//!
//! The **signature** of a pass is the set of its external dependencies (everything but
//! `Inputs`), united with the signatures of the passes it reads from: everything whose change
//! can make it run.
//!
//! ## Persistent and transient textures
//!
//! A reader of texture `T` may run in a frame where `T`'s producer is skipped; it then reads the
//! producer's output of an earlier frame, so `T`'s contents must survive. Pooling would break
//! that by handing `T`'s physical texture to another resource in between. The rule:
//!
//! > `T` is **transient** iff it is not exported (read after the frame: the view, the output,
//! > side-effect outputs) and every reader of `T` has the same signature as `T`'s producer.
//! > Otherwise `T` is **persistent** and gets a physical texture of its own.
//!
//! Why it is enough: a reader's signature always contains its producer's (through `Inputs`). When
//! they are equal, every change that makes the reader run also makes the producer run earlier in
//! the same frame, so `T` is rewritten before it is read and its contents never need to outlive
//! the frame. A reader with more dependencies (the display pass, which also depends on the
//! exposure) can run alone, so its input must persist. An exported texture is read by someone
//! outside the frame at any time, so it persists too.
//!
//! The executor compares the uniform bytes each pass actually writes, which is finer than these
//! dependencies (two camera passes may bind different camera fields). It therefore also re-runs
//! the producer of a *shared* physical texture whenever a reader of it runs, so a misjudged
//! signature costs work, never a wrong image.

use crate::cull::Step;
use crate::graph::{BindTarget, Graph, PassId, PassKind, PassNode, ResourceId, ResourceKind};
use crate::handles::{IdVec, StepId};
use crate::{Builtin, Pass, RasterView};
use serde::Deserialize;
use std::collections::BTreeSet;

/// What a pass may declare in `depends_on`, beyond what its declaration implies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Deserialize)]
pub enum DeclaredDependency {
    /// Run every frame (its inputs are not visible to the engine, e.g. time).
    Always,
}

/// One reason a pass may have to run again.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dependency {
    Camera,
    /// The scene light, by index; `None`: the scene's first light.
    Light(Option<usize>),
    Geometry,
    /// Parameters of the uniform blocks it binds, in binding order, each once.
    Params(Vec<String>),
    ViewSettings,
    /// The frame clock: the history's frame index and seed, the previous frame's camera.
    Frame,
    Always,
    /// The passes producing the textures it reads, in plan order.
    Inputs(Vec<PassId>),
}

/// The external dependencies of a pass and of everything it reads from.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Signature {
    pub camera: bool,
    pub lights: BTreeSet<Option<usize>>,
    pub geometry: bool,
    pub params: BTreeSet<String>,
    pub view_settings: bool,
    pub frame: bool,
    pub always: bool,
}

impl Signature {
    fn add(&mut self, dependency: &Dependency) {
        match dependency {
            Dependency::Camera => self.camera = true,
            Dependency::Light(l) => {
                self.lights.insert(*l);
            }
            Dependency::Geometry => self.geometry = true,
            Dependency::Params(p) => self.params.extend(p.iter().cloned()),
            Dependency::ViewSettings => self.view_settings = true,
            Dependency::Frame => self.frame = true,
            Dependency::Always => self.always = true,
            Dependency::Inputs(_) => {}
        }
    }

    fn union(&mut self, other: &Signature) {
        self.camera |= other.camera;
        self.lights.extend(other.lights.iter().copied());
        self.geometry |= other.geometry;
        self.params.extend(other.params.iter().cloned());
        self.view_settings |= other.view_settings;
        self.frame |= other.frame;
        self.always |= other.always;
    }

    /// Nothing can make it change: it runs on the first frame only.
    pub fn is_empty(&self) -> bool {
        *self == Signature::default()
    }

    /// The signature as dependencies, in a fixed order (no `Inputs`).
    pub fn dependencies(&self) -> Vec<Dependency> {
        let mut out = Vec::new();
        if self.camera {
            out.push(Dependency::Camera);
        }
        out.extend(self.lights.iter().map(|l| Dependency::Light(*l)));
        if self.geometry {
            out.push(Dependency::Geometry);
        }
        if !self.params.is_empty() {
            out.push(Dependency::Params(self.params.iter().cloned().collect()));
        }
        if self.view_settings {
            out.push(Dependency::ViewSettings);
        }
        if self.frame {
            out.push(Dependency::Frame);
        }
        if self.always {
            out.push(Dependency::Always);
        }
        out
    }
}

/// A texture a step reads, and the step of the plan that produces it this frame: a pass, or the
/// clear standing in for a disabled one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepInput {
    pub resource: ResourceId,
    pub producer: StepId,
}

/// What one planned step depends on. A clear has no dependencies: its texture is constant.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StepDependencies {
    /// Its own dependencies, in the order of [`Dependency`]'s variants.
    pub direct: Vec<Dependency>,
    pub signature: Signature,
    /// The textures it reads with their producing steps, in plan order of the producers.
    pub inputs: Vec<StepInput>,
}

impl StepDependencies {
    pub fn always(&self) -> bool {
        self.direct.contains(&Dependency::Always)
    }
}

/// The scene light a pass renders for: its template instance's light (`None` outside templates:
/// the scene's first light).
fn light_of_pass(pass: &PassNode) -> Option<usize> {
    pass.light
}

/// The scene light a `Builtin(Light)` resource describes (`None` outside templates: the first
/// light).
fn light_of_resource(graph: &Graph, resource: ResourceId) -> Option<usize> {
    graph.resources[resource].light
}

/// What `pass` declared in `depends_on`.
pub fn declared(pass: &Pass) -> &[DeclaredDependency] {
    &pass.depends_on
}

/// The textures a pass reads as its readers see them: explicit and bound reads after forwarding,
/// and the requested view's texture for `@view` bindings.
pub fn pass_reads(
    graph: &Graph,
    pass: PassId,
    alias: &IdVec<ResourceId, ResourceId>,
    view_resource: ResourceId,
) -> Vec<ResourceId> {
    let node = &graph.passes[pass];
    let view_reads = node
        .bindings
        .iter()
        .filter(|b| b.target == BindTarget::View)
        .map(|_| view_resource);
    let mut reads: Vec<ResourceId> = Vec::new();
    for r in node.reads.iter().copied().chain(view_reads) {
        let r = alias[r];
        if !reads.contains(&r) && !node.all_writes().any(|w| w == r) {
            reads.push(r);
        }
    }
    reads
}

/// The dependencies of every step of `ordered` (the frame's steps in execution order).
pub fn step_dependencies(
    graph: &Graph,
    ordered: &IdVec<StepId, Step>,
    alias: &IdVec<ResourceId, ResourceId>,
    view_resource: ResourceId,
) -> IdVec<StepId, StepDependencies> {
    let producer = |r: ResourceId| {
        ordered.position(|s| match *s {
            Step::Pass(p) => graph.passes[p].all_writes().any(|w| w == r),
            Step::Clear { resource, .. } => resource == r,
        })
    };
    let mut out: IdVec<StepId, StepDependencies> = IdVec::with_capacity(ordered.len());
    for step in ordered {
        let Step::Pass(p) = *step else {
            out.push(StepDependencies::default());
            continue;
        };
        let mut inputs: Vec<StepInput> = pass_reads(graph, p, alias, view_resource)
            .into_iter()
            .filter_map(|resource| {
                producer(resource).map(|producer| StepInput { resource, producer })
            })
            .collect();
        inputs.sort_by_key(|i| (i.producer, i.resource));
        let mut input_passes: Vec<PassId> = Vec::new();
        for i in &inputs {
            if let Step::Pass(q) = ordered[i.producer]
                && !input_passes.contains(&q)
            {
                input_passes.push(q);
            }
        }
        let mut direct = direct_dependencies(graph, p);
        if !input_passes.is_empty() {
            direct.push(Dependency::Inputs(input_passes));
        }

        let mut signature = Signature::default();
        for d in &direct {
            signature.add(d);
        }
        // Producers come earlier in the order, so their signatures are complete already.
        for i in &inputs {
            signature.union(&out[i.producer].signature);
        }
        out.push(StepDependencies {
            direct,
            signature,
            inputs,
        });
    }
    out
}

/// What pass `p` depends on directly besides its inputs: the camera, its lights, the geometry,
/// its parameters, the view settings, the frame, and `Always` where declared, in that order.
fn direct_dependencies(graph: &Graph, p: PassId) -> Vec<Dependency> {
    let node = &graph.passes[p];
    let (mut camera, mut geometry, mut view_settings) = (false, false, false);
    let mut frame = node
        .reads
        .iter()
        .any(|&r| graph.resources[r].history_of.is_some());
    let mut lights: BTreeSet<Option<usize>> = BTreeSet::new();
    let mut params: Vec<String> = Vec::new();
    if let PassKind::Raster { view, .. } = &node.kind {
        geometry = true;
        match view {
            RasterView::Camera => camera = true,
            RasterView::Light(_) => {
                lights.insert(light_of_pass(node));
            }
        }
    }
    if let PassKind::Host {
        params: list,
        once_settled,
        ..
    } = &node.kind
    {
        params.extend(list.iter().map(|(_, p)| p.clone()));
        params.extend(once_settled.iter().cloned());
    }
    for b in &node.bindings {
        let BindTarget::Resource(r) = b.target else {
            continue;
        };
        match &graph.resources[r].kind {
            ResourceKind::Builtin(Builtin::Camera) => camera = true,
            ResourceKind::Builtin(Builtin::Light) => {
                lights.insert(light_of_resource(graph, r));
            }
            ResourceKind::Builtin(Builtin::View) => view_settings = true,
            ResourceKind::Builtin(Builtin::Frame) => frame = true,
            // Its contents are the scene's triangles.
            ResourceKind::SceneBvh => geometry = true,
            ResourceKind::Uniform { params: list } => {
                for name in list {
                    if !params.contains(name) {
                        params.push(name.clone());
                    }
                }
            }
            ResourceKind::Texture { .. } | ResourceKind::Sampler(_) => {}
        }
    }
    let always = graph
        .declared_pass(p)
        .is_some_and(|d| declared(d).contains(&DeclaredDependency::Always));

    let mut direct = Vec::new();
    if camera {
        direct.push(Dependency::Camera);
    }
    direct.extend(lights.into_iter().map(Dependency::Light));
    if geometry {
        direct.push(Dependency::Geometry);
    }
    if !params.is_empty() {
        direct.push(Dependency::Params(params));
    }
    if view_settings {
        direct.push(Dependency::ViewSettings);
    }
    if frame {
        direct.push(Dependency::Frame);
    }
    if always {
        direct.push(Dependency::Always);
    }
    direct
}

/// For every resource, whether it is a persistent texture (see the module documentation).
/// `exported` are the resources read after the frame, as readers see them. Resources that are not
/// textures of this frame are `false`.
pub fn persistent_textures(
    graph: &Graph,
    ordered: &IdVec<StepId, Step>,
    dependencies: &IdVec<StepId, StepDependencies>,
    exported: &[ResourceId],
) -> IdVec<ResourceId, bool> {
    let mut persistent = IdVec::filled(false, graph.resources.len());
    let producers = ordered.enumerate().flat_map(|(i, s)| {
        let written: Vec<ResourceId> = match *s {
            Step::Pass(p) => graph.passes[p].all_writes().collect(),
            Step::Clear { resource, .. } => vec![resource],
        };
        written.into_iter().map(move |r| (i, r))
    });
    for (producer, r) in producers {
        let mixed = dependencies.iter().any(|d| {
            d.inputs
                .iter()
                .any(|i| i.resource == r && i.producer == producer)
                && d.signature != dependencies[producer].signature
        });
        persistent[r] = mixed || exported.contains(&r);
    }
    persistent
}

/// A short text of a step's dependencies for the plan dump:
/// `depends: camera, geometry; inputs: gbuffer`.
pub fn describe(graph: &Graph, dependencies: &StepDependencies) -> String {
    let mut own: Vec<String> = Vec::new();
    let mut inputs = String::new();
    for d in &dependencies.direct {
        match d {
            Dependency::Inputs(passes) => {
                let names: Vec<&str> = passes
                    .iter()
                    .map(|&p| graph.passes[p].name.as_str())
                    .collect();
                inputs = format!("; inputs: {}", names.join(", "));
            }
            other => own.push(name(graph, other)),
        }
    }
    let own = if own.is_empty() {
        "nothing".to_owned()
    } else {
        own.join(", ")
    };
    format!("depends: {own}{inputs}")
}

/// The signature for the plan dump: `signature: camera, geometry, light`.
pub fn describe_signature(graph: &Graph, signature: &Signature) -> String {
    let names: Vec<String> = signature
        .dependencies()
        .iter()
        .map(|d| name(graph, d))
        .collect();
    if names.is_empty() {
        "signature: (none: runs on the first frame only)".to_owned()
    } else {
        format!("signature: {}", names.join(", "))
    }
}

fn name(graph: &Graph, dependency: &Dependency) -> String {
    match dependency {
        Dependency::Camera => "camera".to_owned(),
        Dependency::Light(None) => "light".to_owned(),
        Dependency::Light(Some(i)) => match graph.lights.get(*i) {
            Some(light) => format!("light {}", light.name),
            None => format!("light {i}"),
        },
        Dependency::Geometry => "geometry".to_owned(),
        Dependency::Params(p) => format!("params({})", p.join(", ")),
        Dependency::ViewSettings => "view settings".to_owned(),
        Dependency::Frame => "frame".to_owned(),
        Dependency::Always => "always".to_owned(),
        Dependency::Inputs(p) => format!("inputs({})", p.len()),
    }
}
