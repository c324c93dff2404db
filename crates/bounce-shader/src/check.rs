//! Checks a shader's reflection against the pass that uses it.
//!
//! Every mismatch that wgpu would reject at pipeline or bind-group creation, and several it would
//! not (a format that silently converts, a parameter bound to the wrong member), is caught here
//! with the location of the shader declaration or of the pipeline's binding.

use crate::contract::{
    FRAME_FACTS, MATERIAL_GROUP, MATERIAL_SAMPLER, MATERIAL_TEXTURE, MATERIAL_UNIFORM,
    MODEL_ATTRIBUTES, VERTEX_ATTRIBUTES,
};
use crate::{BindingError, BindingKind, FieldType, Shader, ShaderError, TextureSample};
use bounce_graph::Format;
use bounce_graph::graph::{BindTarget, Graph, PassId, PassKind, ResourceKind};
use naga::ShaderStage;

/// The naga spelling of a pipeline format, for storage textures.
pub fn storage_format(format: Format) -> Option<naga::StorageFormat> {
    use naga::StorageFormat as S;
    Some(match format {
        Format::Rgba8Unorm => S::Rgba8Unorm,
        Format::Rgba16Float => S::Rgba16Float,
        Format::Rgba32Float => S::Rgba32Float,
        Format::Rg16Float => S::Rg16Float,
        Format::R16Float => S::R16Float,
        Format::R32Float => S::R32Float,
        Format::Depth32Float => return None,
    })
}

pub(crate) struct Checker<'a> {
    pub(crate) graph: &'a Graph,
    pub(crate) pass: PassId,
    pub(crate) shader: &'a Shader,
    pub(crate) errors: Vec<ShaderError>,
}

impl Checker<'_> {
    fn pass_name(&self) -> &str {
        &self.graph.passes[self.pass].name
    }

    /// An error at a place in the shader.
    pub(crate) fn in_shader(&mut self, offset: u32, message: String) {
        // The declaration may be in an imported module: name that file.
        let at = self.shader.locate(offset);
        let (path, line, col) = (at.file.path.clone(), at.line, at.col);
        let text = at.source_line().to_owned();
        self.errors.push(ShaderError::binding(BindingError {
            path,
            line: Some(line),
            col: Some(col),
            source_line: Some(text),
            pass: self.pass_name().to_owned(),
            message,
        }));
    }

    /// An error at a place in the pipeline file (`name` quoted, searched in the pass).
    fn in_pipeline(&mut self, name: &str, message: String) {
        // In whichever file of a composed pipeline spells it.
        let location = self.graph.locate_in_pass(name, self.pass_name());
        self.in_pipeline_at(location, message);
    }

    fn in_pipeline_at(&mut self, location: bounce_graph::Location, message: String) {
        let line_text = self.graph.line_text(&location).map(str::to_owned);
        self.errors.push(ShaderError::binding(BindingError {
            path: location.path,
            line: location.at.map(|a| a.line as u32),
            col: location.at.map(|a| a.col as u32),
            source_line: line_text,
            pass: self.pass_name().to_owned(),
            message,
        }));
    }

    fn entry(&mut self, name: &str, stage: ShaderStage, required: bool) -> bool {
        match self.shader.entry_stage(name) {
            Some(s) if s == stage => true,
            Some(s) => {
                let offset = self.shader.source.find(&format!("fn {name}")).unwrap_or(0) as u32;
                self.in_shader(
                    offset,
                    format!(
                        "entry point `{name}` is a {s:?} shader, the pass needs a {stage:?} one"
                    ),
                );
                false
            }
            None if required => {
                let names: Vec<&str> = self
                    .shader
                    .module
                    .entry_points
                    .iter()
                    .map(|e| e.name.as_str())
                    .collect();
                self.in_pipeline(
                    &self.graph.passes[self.pass].shader.clone(),
                    format!(
                        "{} has no {stage:?} entry point `{name}` (it has: {})",
                        self.shader.path.display(),
                        names.join(", ")
                    ),
                );
                false
            }
            None => false,
        }
    }

    fn check(&mut self) {
        let pass = &self.graph.passes[self.pass];
        match &pass.kind {
            PassKind::Raster {
                vertex, fragment, ..
            } => {
                if self.entry(vertex, ShaderStage::Vertex, true) {
                    self.check_vertex_inputs(vertex, true);
                }
                let needs_fragment = !pass.writes.is_empty();
                if self.entry(fragment, ShaderStage::Fragment, needs_fragment) {
                    self.check_fragment_outputs(fragment);
                }
            }
            PassKind::Fullscreen { vertex, fragment } => {
                if self.entry(vertex, ShaderStage::Vertex, true) {
                    self.check_vertex_inputs(vertex, false);
                }
                if self.entry(fragment, ShaderStage::Fragment, true) {
                    self.check_fragment_outputs(fragment);
                }
            }
            PassKind::Compute { entry, .. } => {
                self.entry(entry, ShaderStage::Compute, true);
            }
            // No shader: the runtime checks its kernel's images.
            PassKind::Host { .. } => return,
        }
        let raster_entries = match &pass.kind {
            PassKind::Raster {
                vertex, fragment, ..
            }
            | PassKind::Fullscreen { vertex, fragment } => vec![vertex.clone(), fragment.clone()],
            PassKind::Compute { .. } | PassKind::Host { .. } => Vec::new(),
        };
        self.check_overrides(&raster_entries);
        self.check_bindings();
    }

    /// Every `override` is a frame fact the engine sets, a `bool`, and none is read by a raster
    /// pass's entry points (`raster_entries`): the engine specialises compute passes only.
    fn check_overrides(&mut self, raster_entries: &[String]) {
        let known = || {
            FRAME_FACTS
                .iter()
                .map(|(name, _)| format!("`{name}`"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        for o in self.shader.overrides.clone() {
            let message = if !FRAME_FACTS.iter().any(|(name, _)| *name == o.name) {
                format!(
                    "`override {}` is not a frame fact the engine sets (it sets {})",
                    o.name,
                    known()
                )
            } else if !o.is_bool {
                format!("`override {}` must be a `bool`", o.name)
            } else if o.used_by.iter().any(|e| raster_entries.contains(e)) {
                format!(
                    "`override {}`: frame facts are set for compute passes only",
                    o.name
                )
            } else {
                continue;
            };
            self.in_shader(o.offset, message);
        }
    }

    fn check_vertex_inputs(&mut self, entry: &str, scene_geometry: bool) {
        let offset = self.shader.source.find(&format!("fn {entry}")).unwrap_or(0) as u32;
        let inputs = self.shader.vertex_inputs(entry);
        let reads = |l: u32| inputs.iter().any(|(location, _)| *location == l);
        if scene_geometry && reads(0) && !MODEL_ATTRIBUTES.clone().all(reads) {
            self.in_shader(
                offset,
                format!(
                    "`{entry}` reads the vertex position but not the object's model matrix \
                     (@location({}) to @location({})): every object would be drawn where its \
                     mesh was modelled; take lib/vertex.wgsl's `Instance` and place the vertex \
                     with `world_position`",
                    MODEL_ATTRIBUTES.start,
                    MODEL_ATTRIBUTES.end - 1
                ),
            );
        }
        for (location, ty) in inputs {
            let expected = VERTEX_ATTRIBUTES.iter().find(|(l, _, _)| *l == location);
            match expected {
                Some((_, _, t)) if scene_geometry && *t == ty => {}
                Some((_, name, t)) if scene_geometry => self.in_shader(
                    offset,
                    format!(
                        "vertex input @location({location}) is {}, but the scene's {name} is {}",
                        ty.wgsl(),
                        t.wgsl()
                    ),
                ),
                _ if !scene_geometry => self.in_shader(
                    offset,
                    format!(
                        "a fullscreen pass has no vertex buffers, but `{entry}` reads @location({location})"
                    ),
                ),
                _ => self.in_shader(
                    offset,
                    format!(
                        "vertex input @location({location}) does not exist (scene vertices have: {})",
                        VERTEX_ATTRIBUTES
                            .iter()
                            .map(|(l, n, t)| format!("{l} {n}: {}", t.wgsl()))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ),
            }
        }
    }

    fn check_fragment_outputs(&mut self, entry: &str) {
        let pass = &self.graph.passes[self.pass];
        let outputs = self.shader.fragment_outputs(entry);
        let offset = self.shader.source.find(&format!("fn {entry}")).unwrap_or(0) as u32;
        let targets: Vec<String> = pass
            .writes
            .iter()
            .map(|&r| self.graph.resources[r].name.clone())
            .collect();
        for (i, target) in targets.iter().enumerate() {
            match outputs.iter().find(|(l, _)| *l as usize == i) {
                Some((_, FieldType::Vec4)) => {}
                Some((_, ty)) => self.in_shader(
                    offset,
                    format!(
                        "output @location({i}) is {}, but target `{target}` needs vec4<f32>",
                        ty.wgsl()
                    ),
                ),
                None => self.in_shader(
                    offset,
                    format!("the pass writes `{target}` as target {i}, but `{entry}` has no @location({i}) output"),
                ),
            }
        }
        for (l, _) in outputs {
            if l as usize >= targets.len() {
                self.in_shader(
                    offset,
                    format!(
                        "`{entry}` writes @location({l}), but the pass has only {} colour target(s)",
                        targets.len()
                    ),
                );
            }
        }
    }

    fn check_bindings(&mut self) {
        let pass = self.graph.passes[self.pass].clone();
        let is_raster = matches!(pass.kind, PassKind::Raster { .. });
        let entries = pass.kind.entry_points();
        // What the pass's entry points use must be bound; the module's other entry points may
        // use more (see ReflectedBinding::used_by).
        for b in self.shader.bindings.clone() {
            if !b.used_by_any(&entries) {
                continue;
            }
            if b.group == MATERIAL_GROUP && is_raster {
                self.check_material(&b);
                continue;
            }
            if b.group != 0 {
                let allowed = if is_raster {
                    "0 (pass) or 1 (material)"
                } else {
                    "0"
                };
                self.in_shader(
                    b.offset,
                    format!(
                        "`{}` is in group {}, but this pass uses group {allowed}",
                        b.name, b.group
                    ),
                );
                continue;
            }
            if !pass.bindings.iter().any(|pb| pb.variable == b.name) {
                self.in_shader(
                    b.offset,
                    format!(
                        "`{}` (group 0, binding {}) is not bound by the pipeline: add \"{}\": \"<resource>\" to the pass's `bind`",
                        b.name, b.binding, b.name
                    ),
                );
            }
        }
        for pb in &pass.bindings {
            let Some(b) = self
                .shader
                .bindings
                .iter()
                .find(|b| b.name == pb.variable && b.group == 0)
                .cloned()
            else {
                self.in_pipeline(
                    &pb.variable,
                    format!(
                        "binds `{}`, but {} has no group-0 variable of that name",
                        pb.variable,
                        self.shader.path.display()
                    ),
                );
                continue;
            };
            match pb.target {
                BindTarget::View => self.check_view_binding(&b),
                BindTarget::Resource(r) => self.check_resource_binding(&b, r),
            }
        }
        if matches!(pass.kind, PassKind::Compute { .. }) {
            for &w in &pass.writes {
                let bound_as_storage = pass.bindings.iter().any(|pb| {
                    pb.target == BindTarget::Resource(w)
                        && self.shader.binding(&pb.variable).is_some_and(|b| {
                            matches!(b.kind, BindingKind::StorageTexture { write: true, .. })
                        })
                });
                if !bound_as_storage {
                    let name = self.graph.resources[w].name.clone();
                    self.in_pipeline(
                        &name,
                        format!("writes `{name}`, but binds no writable storage texture to it"),
                    );
                }
            }
        }
    }

    fn check_view_binding(&mut self, b: &crate::ReflectedBinding) {
        if !matches!(
            b.kind,
            BindingKind::Texture {
                sample: TextureSample::Float,
                ..
            }
        ) {
            self.in_shader(
                b.offset,
                format!(
                    "`{}` is bound to the requested view, so it must be a texture_2d<f32>",
                    b.name
                ),
            );
            return;
        }
        for (view, decl) in self.graph.loaded.pipeline.views.iter() {
            let depth = self.graph.resource_id(&decl.resource).is_some_and(|r| {
                matches!(self.graph.resources[r].kind, ResourceKind::Texture { format, .. } if format.is_depth())
            });
            if depth {
                let location = self.graph.locate_in_view(view, &decl.resource);
                self.in_pipeline_at(
                    location,
                    format!("view `{view}` shows a depth texture, which `{}` cannot read as texture_2d<f32>", b.name),
                );
            }
        }
    }

    fn check_material(&mut self, b: &crate::ReflectedBinding) {
        let ok = match (b.binding, &b.kind) {
            (MATERIAL_UNIFORM, BindingKind::Uniform { members, .. }) => members
                .iter()
                .all(|m| m.name == "albedo" && m.ty == FieldType::Vec4),
            (
                MATERIAL_TEXTURE,
                BindingKind::Texture {
                    sample: TextureSample::Float,
                    ..
                },
            ) => true,
            (MATERIAL_SAMPLER, BindingKind::Sampler { comparison: false }) => true,
            _ => false,
        };
        if !ok {
            self.in_shader(
                b.offset,
                format!(
                    "group 1 is the material: binding 0 a uniform {{ albedo: vec4<f32> }}, 1 a texture_2d<f32>, 2 a sampler; `{}` (binding {}) is {}",
                    b.name,
                    b.binding,
                    describe_binding(&b.kind)
                ),
            );
        }
    }
}

pub(crate) fn storage_name(f: naga::StorageFormat) -> String {
    format!("{f:?}").to_lowercase()
}

pub(crate) fn describe_binding(kind: &BindingKind) -> String {
    match kind {
        BindingKind::Uniform { .. } => "a uniform block".to_owned(),
        BindingKind::Texture {
            sample: TextureSample::Depth,
            ..
        } => "a depth texture".to_owned(),
        BindingKind::Texture { .. } => "a sampled texture".to_owned(),
        BindingKind::StorageTexture { .. } => "a storage texture".to_owned(),
        BindingKind::Sampler { .. } => "a sampler".to_owned(),
        BindingKind::StorageBuffer { .. } => "a storage buffer".to_owned(),
        BindingKind::Other(what) => format!("an unsupported binding ({what})"),
    }
}

pub(crate) fn describe_resource(kind: &ResourceKind) -> String {
    match kind {
        ResourceKind::Texture { format, .. } => format!("a {format:?} texture"),
        ResourceKind::Uniform { .. } => "a parameter block".to_owned(),
        ResourceKind::Builtin(b) => format!("the builtin {b:?} block"),
        ResourceKind::Sampler(f) => format!("a {f:?} sampler"),
        ResourceKind::SceneBvh => "the scene's BVH (a storage buffer)".to_owned(),
    }
}

/// All mismatches between `shader` and pass `pass` of `graph`.
pub fn check_pass(graph: &Graph, pass: PassId, shader: &Shader) -> Vec<ShaderError> {
    let mut checker = Checker {
        graph,
        pass,
        shader,
        errors: Vec::new(),
    };
    checker.check();
    checker.errors
}
