//! The pipeline file format, exactly as a user writes it in RON.
//!
//! These types mirror the file one-to-one; nothing here is resolved or checked beyond what serde
//! does. `resolve` turns them into the checked form the compiler works on.

use crate::OrderedMap;
pub use crate::schema_resource::{Builtin, Filter, Format, Resource, Size};
use serde::Deserialize;

pub use crate::parameter::Parameter;

/// A whole pipeline file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pipeline {
    #[serde(default)]
    pub description: String,
    #[serde(default)]
    pub parameters: OrderedMap<Parameter>,
    pub resources: OrderedMap<Resource>,
    pub passes: Vec<Pass>,
    /// The named outputs a user can ask for (`--view NAME`). The first one is the default.
    pub views: OrderedMap<View>,
    /// The texture the frame ends in; culling walks back from it.
    #[serde(default = "default_output")]
    pub output: String,
    /// Passes (and their textures) declared once and instantiated for every scene light of a
    /// kind; see [`Template`].
    #[serde(default)]
    pub templates: Vec<Template>,
    /// An `Int` parameter: how many frames a still view renders before a frame runs nothing.
    /// A pipeline that accumulates over frames (reads `NAME@last_frame`) converges after this
    /// many; without it a still view renders once, as any change-driven frame does.
    #[serde(default)]
    pub still_frames: Option<String>,
    /// A `Bool` parameter: while it is on, each frame of a history offsets the camera's
    /// projection by a sub-pixel jitter (the Frame block's `jitter`), so the frames a history
    /// accumulates sample the whole of each pixel's footprint, not only its centre.
    #[serde(default)]
    pub jitter: Option<String>,
    /// How the optional effects are chosen when neither the command line nor the scene says
    /// (`Auto(budget_x: 2.5)`; [`crate::EffectsSetting`]).
    #[serde(default)]
    pub effects: crate::EffectsSetting,
    /// Named sets of bindings (shader variable -> resource) a pass takes whole with `use`.
    #[serde(default)]
    pub bind_sets: OrderedMap<OrderedMap<String>>,
}

/// Passes and resources written once and instantiated for each light of the scene of one kind.
///
/// Every name in the template that contains [`LIGHT_PLACEHOLDER`] (`{light}`) is spelled with the
/// light's name in its instance: `rsm.{light}.flux` becomes `rsm.sun.flux`. A template pass that
/// writes a texture of the pipeline itself (a name without the placeholder, declared in the
/// top-level `resources`) *accumulates* into it: it reads the sum of the instances before it as
/// `NAME@previous` and writes the sum including its own light. The compiler chains the instances
/// in template order, then scene order, and the last one writes `NAME`; with no instance at all,
/// `NAME` is cleared. A disabled accumulating pass passes the previous sum through.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Template {
    pub name: String,
    /// The kinds of scene light that get an instance: `Directional`, or several,
    /// `[Directional, Spot]` (a raster pass with `view: Light` then renders from each instance's
    /// own kind).
    #[serde(deserialize_with = "one_or_more_kinds")]
    pub for_each: Vec<LightKind>,
    #[serde(default)]
    pub resources: OrderedMap<Resource>,
    pub passes: Vec<Pass>,
}

/// `for_each: Spot` or `for_each: [Directional, Spot]`.
pub(crate) fn one_or_more_kinds<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<Vec<LightKind>, D::Error> {
    #[derive(Deserialize)]
    #[serde(
        untagged,
        expecting = "a light kind (`Directional`, `Spot`, `Point`) or a list of them"
    )]
    enum OneOrMore {
        One(LightKind),
        More(Vec<LightKind>),
    }
    Ok(match OneOrMore::deserialize(d)? {
        OneOrMore::One(kind) => vec![kind],
        OneOrMore::More(kinds) => kinds,
    })
}

/// Stands for the light's name in a template's names.
pub const LIGHT_PLACEHOLDER: &str = "{light}";

/// Stands for the instance's light kind (`directional`, `spot`, `point`) in the parameter of a
/// template texture's size, so a template serving several kinds sizes each kind's maps by its own
/// parameter: `size: Param("shadow.size_{kind}")`.
pub const KIND_PLACEHOLDER: &str = "{kind}";

/// `NAME@previous` in a template pass is the accumulated value of `NAME` before this instance.
pub const PREVIOUS_SUFFIX: &str = "@previous";

/// `NAME@last_frame` is the texture `NAME` as it was at the end of the previous frame (its
/// history). The compiler gives both a physical texture of their own, kept across frames, and
/// the executor copies `NAME` into its history after each frame that wrote it.
pub const HISTORY_SUFFIX: &str = "@last_frame";

fn default_output() -> String {
    "output".to_owned()
}

/// A pass, as declared: the fields every kind has, and what only its kind has.
///
/// A file writes `Raster(name: ..., view: ..., ...)`: [`PassForm`] is that spelling, with
/// unknown fields an error at their line, converted into this one type.
#[derive(Debug, Clone, Deserialize)]
#[serde(from = "PassForm")]
pub struct Pass {
    pub name: String,
    pub shader: String,
    pub writes: Vec<String>,
    pub reads: Vec<String>,
    /// The binding sets (`bind_sets`) the pass uses (`use: ["gbuffer"]`); composition expands
    /// them into `bind`, before the pass's own bindings, and leaves this empty.
    pub sets: Vec<String>,
    pub bind: OrderedMap<String>,
    pub enabled_if: Option<Condition>,
    pub fallback: Option<Fallback>,
    pub side_effect: bool,
    /// Extra reasons to run, beyond what the declaration implies (see [`crate::depends`]).
    pub depends_on: Vec<crate::depends::DeclaredDependency>,
    pub kind: DeclaredKind,
}

/// What one kind of pass declares beyond the fields all kinds share.
#[derive(Debug, Clone, PartialEq)]
pub enum DeclaredKind {
    /// Draws the scene's geometry from a view into colour targets (in location order) and depth.
    Raster {
        view: DeclaredView,
        vertex: String,
        fragment: String,
        depth: Option<String>,
    },
    /// One full-screen triangle into colour targets.
    Fullscreen { vertex: String, fragment: String },
    /// A compute dispatch; its storage-texture bindings are what it writes.
    Compute { entry: String, dispatch: Dispatch },
    /// A kernel the runtime runs on the CPU: its `bind` names the kernel's images (the inputs
    /// it reads back, the output it uploads), `params` maps the kernel's settings to pipeline
    /// parameters. The graph knows kernels only by name; the runtime keeps the registry.
    Host {
        kernel: String,
        params: OrderedMap<String>,
        /// A Bool parameter: while it is on, the kernel runs only in the frame a still view
        /// settles (see [`crate::graph::PassKind::Host`]).
        once_settled: Option<String>,
    },
}

impl DeclaredKind {
    /// How an error message names the kind.
    pub fn noun(&self) -> &'static str {
        match self {
            DeclaredKind::Raster { .. } => "raster",
            DeclaredKind::Fullscreen { .. } => "fullscreen",
            DeclaredKind::Compute { .. } => "compute",
            DeclaredKind::Host { .. } => "host",
        }
    }
}

/// A pass as the file spells it: one variant per kind, each with every field it accepts. The
/// shared fields are spelled in each variant because serde's `flatten` would turn off
/// `deny_unknown_fields` (a misspelt field must stay an error at its line).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "Pass")]
pub enum PassForm {
    Raster {
        name: String,
        view: DeclaredView,
        shader: String,
        #[serde(default = "default_vertex")]
        vertex: String,
        #[serde(default = "default_fragment")]
        fragment: String,
        writes: Vec<String>,
        #[serde(default)]
        depth: Option<String>,
        #[serde(default)]
        reads: Vec<String>,
        #[serde(default, rename = "use")]
        sets: Vec<String>,
        #[serde(default)]
        bind: OrderedMap<String>,
        #[serde(default)]
        enabled_if: Option<Condition>,
        #[serde(default)]
        fallback: Option<Fallback>,
        #[serde(default)]
        side_effect: bool,
        #[serde(default)]
        depends_on: Vec<crate::depends::DeclaredDependency>,
    },
    Fullscreen {
        name: String,
        shader: String,
        #[serde(default = "default_vertex")]
        vertex: String,
        #[serde(default = "default_fragment")]
        fragment: String,
        writes: Vec<String>,
        #[serde(default)]
        reads: Vec<String>,
        #[serde(default, rename = "use")]
        sets: Vec<String>,
        #[serde(default)]
        bind: OrderedMap<String>,
        #[serde(default)]
        enabled_if: Option<Condition>,
        #[serde(default)]
        fallback: Option<Fallback>,
        #[serde(default)]
        side_effect: bool,
        #[serde(default)]
        depends_on: Vec<crate::depends::DeclaredDependency>,
    },
    Compute {
        name: String,
        shader: String,
        #[serde(default = "default_entry")]
        entry: String,
        dispatch: Dispatch,
        writes: Vec<String>,
        #[serde(default)]
        reads: Vec<String>,
        #[serde(default, rename = "use")]
        sets: Vec<String>,
        #[serde(default)]
        bind: OrderedMap<String>,
        #[serde(default)]
        enabled_if: Option<Condition>,
        #[serde(default)]
        fallback: Option<Fallback>,
        #[serde(default)]
        side_effect: bool,
        #[serde(default)]
        depends_on: Vec<crate::depends::DeclaredDependency>,
    },
    /// No shader: `kernel` names what the runtime runs on the CPU.
    Host {
        name: String,
        kernel: String,
        writes: Vec<String>,
        #[serde(default)]
        reads: Vec<String>,
        #[serde(default, rename = "use")]
        sets: Vec<String>,
        #[serde(default)]
        bind: OrderedMap<String>,
        #[serde(default)]
        params: OrderedMap<String>,
        #[serde(default)]
        once_settled: Option<String>,
        #[serde(default)]
        enabled_if: Option<Condition>,
        #[serde(default)]
        fallback: Option<Fallback>,
        #[serde(default)]
        side_effect: bool,
        #[serde(default)]
        depends_on: Vec<crate::depends::DeclaredDependency>,
    },
}
/// Moves the fields every variant of [`PassForm`] shares into [`Pass`], and the others, by name,
/// into its kind.
macro_rules! from_form {
    ($form:expr, $($variant:ident { $($own:ident),* } => $kind:expr),* ; $($rest:tt)*) => {
        match $form {
            $($rest)*
            $(PassForm::$variant {
                name, shader, writes, reads, sets, bind, enabled_if, fallback, side_effect,
                depends_on, $($own),*
            } => Pass {
                name, shader, writes, reads, sets, bind, enabled_if, fallback, side_effect,
                depends_on, kind: $kind,
            }),*
        }
    };
}

impl From<PassForm> for Pass {
    fn from(form: PassForm) -> Pass {
        from_form!(form,
            Raster { view, vertex, fragment, depth } =>
                DeclaredKind::Raster { view, vertex, fragment, depth },
            Fullscreen { vertex, fragment } => DeclaredKind::Fullscreen { vertex, fragment },
            Compute { entry, dispatch } => DeclaredKind::Compute { entry, dispatch };
            PassForm::Host {
                name, kernel, writes, reads, sets, bind, params, once_settled, enabled_if,
                fallback, side_effect, depends_on,
            } => Pass {
                name, shader: String::new(), writes, reads, sets, bind, enabled_if, fallback,
                side_effect, depends_on, kind: DeclaredKind::Host { kernel, params, once_settled },
            },
        )
    }
}

fn default_vertex() -> String {
    "vs_main".to_owned()
}
fn default_fragment() -> String {
    "fs_main".to_owned()
}
fn default_entry() -> String {
    "main".to_owned()
}

/// Where a raster pass looks from, as declared: `Camera`, `Light(Spot)`, or, in a template,
/// `Light`: the kind of the instance's light (a template for several kinds renders each light
/// from its own kind).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
#[serde(
    untagged,
    expecting = "a view: `Camera`, `Light` (in a template) or `Light(Directional | Spot | Point)`"
)]
pub enum DeclaredView {
    Explicit(RasterView),
    /// `Light` without a kind.
    InstanceLight(InstanceLight),
}

/// The bare word `Light` of [`DeclaredView::InstanceLight`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
pub enum InstanceLight {
    Light,
}

impl DeclaredView {
    /// The view for a light of `kind` (a template instance's), or `None` outside a template.
    pub fn for_light(self, kind: Option<LightKind>) -> Option<RasterView> {
        match (self, kind) {
            (DeclaredView::Explicit(view), _) => Some(view),
            (DeclaredView::InstanceLight(_), Some(kind)) => Some(RasterView::Light(kind)),
            (DeclaredView::InstanceLight(_), None) => None,
        }
    }
}

/// Where a raster pass looks from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
pub enum RasterView {
    Camera,
    Light(LightKind),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Deserialize)]
pub enum LightKind {
    /// Parallel rays: an orthographic map fitted to the scene.
    Directional,
    /// A cone from a point: a perspective map.
    Spot,
    /// All directions from a point: a cube map, six perspective faces.
    Point,
}

impl LightKind {
    pub const ALL: [LightKind; 3] = [LightKind::Directional, LightKind::Spot, LightKind::Point];

    pub fn as_str(self) -> &'static str {
        match self {
            LightKind::Directional => "directional",
            LightKind::Spot => "spot",
            LightKind::Point => "point",
        }
    }

    /// The scene feature a condition tests for this kind (`Feature("spot_light")`).
    pub fn feature(self) -> &'static str {
        match self {
            LightKind::Directional => "directional_light",
            LightKind::Spot => "spot_light",
            LightKind::Point => "point_light",
        }
    }

    /// How many faces a raster pass from this light renders.
    pub fn faces(self) -> u32 {
        match self {
            LightKind::Point => 6,
            LightKind::Directional | LightKind::Spot => 1,
        }
    }
}

/// How many invocations a compute pass launches.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
pub enum Dispatch {
    /// One invocation per texel of this texture (rounded up to whole workgroups).
    PerTexel(String),
    /// This many workgroups.
    Workgroups(u32, u32, u32),
}

/// What a disabled pass leaves behind for its readers.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
pub enum Fallback {
    /// The output is cleared to zero: "no indirect light" costs a clear, not a gather.
    Clear(String),
    /// Readers of `to` read `from` instead (an optional pass between two resources).
    Forward { from: String, to: String },
    /// Several `Forward`s at once, for a pass with several outputs: `Forwards([(from: "a", to:
    /// "b"), ...])` (what a disabled template pass that adds to several sums leaves behind).
    Forwards(Vec<ForwardPair>),
}

/// One `from` -> `to` of [`Fallback::Forwards`].
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
pub struct ForwardPair {
    pub from: String,
    pub to: String,
}

/// A condition on parameters and scene features, evaluated at compile time.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
pub enum Condition {
    /// A bool parameter is true.
    Param(String),
    /// An enum parameter has this value.
    Is(String, String),
    /// The scene has this feature (see [`crate::SCENE_FEATURES`]).
    Feature(String),
    Not(Box<Condition>),
    All(Vec<Condition>),
    Any(Vec<Condition>),
    /// In a template: the instance's light has this part (see [`crate::SceneLight::parts`]; a
    /// scene light with `indirect: false` lacks `"indirect"`). False outside templates.
    LightHas(String),
}

/// A named output: which texture, and how the display pass should map it to the screen.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct View {
    pub resource: String,
    #[serde(default)]
    pub mode: ViewMode,
    #[serde(default)]
    pub label: String,
}

/// The mapping from a texture's values to display colours, passed to the display pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Deserialize)]
pub enum ViewMode {
    /// Linear radiance: exposure, then sRGB encoding.
    #[default]
    Radiance,
    /// Linear reflectance in 0..1: sRGB encoding only.
    Color,
    /// A unit vector: `0.5 + 0.5 * v`.
    Signed,
    /// A world position: mapped through the scene bounds to 0..1.
    Position,
}

impl ViewMode {
    /// The value the display shader receives for this mode.
    pub fn index(self) -> u32 {
        match self {
            ViewMode::Radiance => 0,
            ViewMode::Color => 1,
            ViewMode::Signed => 2,
            ViewMode::Position => 3,
        }
    }
}

/// Binding a variable to this name binds the texture of the requested view.
pub const VIEW_BINDING: &str = "@view";
