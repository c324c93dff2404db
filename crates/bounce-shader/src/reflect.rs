//! Parse and validate WGSL with naga, then reflect what a pipeline needs to know about it.

use crate::ShaderError;
use crate::diagnostic;
use crate::import::{Composed, Origin};
use naga::valid::{Capabilities, ModuleInfo, ValidationFlags, Validator};
use naga::{AddressSpace, ImageClass, ScalarKind, ShaderStage, TypeInner};
use std::path::{Path, PathBuf};

/// A validated shader and its reflection.
#[derive(Debug, Clone)]
pub struct Shader {
    pub path: PathBuf,
    /// The composed WGSL (the file with its imports expanded): what naga validated, what the
    /// reflection's offsets refer to, and what the GPU compiles. A copy of `composed.text`.
    pub source: String,
    /// The files `source` was composed from and where each of its lines came from.
    pub composed: Composed,
    pub module: naga::Module,
    pub info: ModuleInfo,
    pub bindings: Vec<ReflectedBinding>,
    /// Its pipeline-overridable constants (`override`), which the engine sets from
    /// [`crate::contract::FRAME_FACTS`].
    pub overrides: Vec<ReflectedOverride>,
}

/// A WGSL `override` declaration.
#[derive(Debug, Clone, PartialEq)]
pub struct ReflectedOverride {
    pub name: String,
    pub is_bool: bool,
    /// Byte offset of the declaration in the source (for error locations).
    pub offset: u32,
    /// The entry points that use it (a pass compiles variants only for the facts its entry
    /// point reads: a shared module's declaration does not multiply its importers' pipelines).
    pub used_by: Vec<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ReflectedBinding {
    pub name: String,
    pub group: u32,
    pub binding: u32,
    pub kind: BindingKind,
    /// Byte offset of the declaration in the source (for error locations).
    pub offset: u32,
    /// The entry points that use it (naga's analysis): a pass binds what its entry points use,
    /// so one module can serve passes that bind different resources.
    pub used_by: Vec<String>,
}

impl ReflectedBinding {
    /// Whether one of `entries` uses it.
    pub fn used_by_any(&self, entries: &[&str]) -> bool {
        self.used_by.iter().any(|e| entries.contains(&e.as_str()))
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum BindingKind {
    Uniform {
        members: Vec<Member>,
        size: u32,
    },
    Texture {
        sample: TextureSample,
        dim: TextureDim,
    },
    StorageTexture {
        format: naga::StorageFormat,
        write: bool,
        read: bool,
        /// `texture_storage_2d_array`: the six faces of a cube, written by layer.
        arrayed: bool,
    },
    Sampler {
        comparison: bool,
    },
    /// `var<storage, read> NAME: array<vec4<f32>>` (`vec4_array`) or another storage buffer.
    StorageBuffer {
        read_only: bool,
        vec4_array: bool,
    },
    /// Anything else (storage buffers, arrays): reported as unsupported by the checks.
    Other(String),
}

/// The shape a sampled texture is declared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextureDim {
    /// `texture_2d`, `texture_depth_2d`
    D2,
    /// `texture_2d_array`, `texture_depth_2d_array`: a cube's six faces as layers, to load texels
    D2Array,
    /// `texture_cube`, `texture_depth_cube`: a cube sampled by direction
    Cube,
}

impl TextureDim {
    pub fn wgsl(self, depth: bool) -> &'static str {
        match (self, depth) {
            (TextureDim::D2, false) => "texture_2d<f32>",
            (TextureDim::D2, true) => "texture_depth_2d",
            (TextureDim::D2Array, false) => "texture_2d_array<f32>",
            (TextureDim::D2Array, true) => "texture_depth_2d_array",
            (TextureDim::Cube, false) => "texture_cube<f32>",
            (TextureDim::Cube, true) => "texture_depth_cube",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextureSample {
    Float,
    Depth,
    Sint,
    Uint,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    pub name: String,
    pub ty: FieldType,
    pub offset: u32,
}

/// The types a uniform member may have: what the engine knows how to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldType {
    F32,
    I32,
    U32,
    Vec2,
    Vec3,
    Vec4,
    Mat4,
    Unsupported,
}

impl FieldType {
    pub fn wgsl(self) -> &'static str {
        match self {
            FieldType::F32 => "f32",
            FieldType::I32 => "i32",
            FieldType::U32 => "u32",
            FieldType::Vec2 => "vec2<f32>",
            FieldType::Vec3 => "vec3<f32>",
            FieldType::Vec4 => "vec4<f32>",
            FieldType::Mat4 => "mat4x4<f32>",
            FieldType::Unsupported => "an unsupported type",
        }
    }
}

/// The capabilities naga validates with: those wgpu grants for these features, through wgpu's
/// own bridge, so that naga never accepts what the device then rejects.
pub fn capabilities(
    features: wgpu_types::Features,
    downlevel: wgpu_types::DownlevelFlags,
) -> Capabilities {
    wgpu_naga_bridge::features_to_naga_capabilities(features, downlevel)
}

/// The capabilities for checking without a device: no optional features, a compliant device.
pub fn baseline_capabilities() -> Capabilities {
    capabilities(
        wgpu_types::Features::empty(),
        wgpu_types::DownlevelFlags::compliant(),
    )
}

impl Shader {
    /// Reads, composes (expands `#import`s), parses and validates the shader at `path`.
    pub fn load(path: &Path, pass: &str, caps: Capabilities) -> Result<Shader, ShaderError> {
        let source = std::fs::read_to_string(path).map_err(|e| ShaderError::Io {
            path: path.to_owned(),
            pass: pass.to_owned(),
            reason: e.to_string(),
        })?;
        Shader::from_source(path, source, caps)
    }

    /// As [`Shader::load`] for the text of `path` given in memory (its imports are read from
    /// disk, relative to `path`).
    pub fn from_source(
        path: &Path,
        source: String,
        caps: Capabilities,
    ) -> Result<Shader, ShaderError> {
        Shader::from_composed(path, Composed::from_disk(path, source)?, caps)
    }

    /// Parses and validates an already composed shader.
    pub fn from_composed(
        path: &Path,
        composed: Composed,
        caps: Capabilities,
    ) -> Result<Shader, ShaderError> {
        let source = composed.text.clone();
        let module = naga::front::wgsl::parse_str(&source).map_err(|e| {
            let labels: Vec<(naga::Span, String)> =
                e.labels().map(|(s, m)| (s, m.to_owned())).collect();
            let notes = e.notes().map(|n| format!("note: {n}")).collect();
            ShaderError::Naga {
                rendered: diagnostic::render(&composed, e.message(), &labels, notes),
            }
        })?;
        let info = Validator::new(ValidationFlags::all(), caps)
            .validate(&module)
            .map_err(|e| {
                // The headline ("Function [0] 'main' is invalid") and its causes, on one line
                // (and each cause again as a note under the excerpt, as naga renders it).
                let mut message = e.as_inner().to_string();
                let mut notes = Vec::new();
                let mut cause: Option<&dyn std::error::Error> =
                    std::error::Error::source(e.as_inner());
                while let Some(c) = cause {
                    message = format!("{message}: {c}");
                    notes.push(c.to_string());
                    cause = c.source();
                }
                let labels: Vec<(naga::Span, String)> = e.spans().cloned().collect();
                ShaderError::Naga {
                    rendered: diagnostic::render(&composed, &message, &labels, notes),
                }
            })?;
        let bindings = reflect_bindings(&module, &info);
        let overrides = reflect_overrides(&module);
        Ok(Shader {
            path: path.to_owned(),
            source,
            composed,
            module,
            info,
            bindings,
            overrides,
        })
    }

    /// Every file this shader was composed from: its own first, then the modules it imports
    /// (what hot reload watches).
    pub fn files(&self) -> impl Iterator<Item = &Path> {
        self.composed.files.iter().map(|f| f.path.as_path())
    }

    /// The frame facts ([`crate::contract::FRAME_FACTS`]) entry point `entry` reads.
    pub fn frame_facts<'a>(&'a self, entry: &'a str) -> impl Iterator<Item = &'a str> {
        self.overrides
            .iter()
            .filter(move |o| o.used_by.iter().any(|e| e == entry))
            .map(|o| o.name.as_str())
    }

    pub fn binding(&self, name: &str) -> Option<&ReflectedBinding> {
        self.bindings.iter().find(|b| b.name == name)
    }

    pub fn entry_point(&self, name: &str) -> Option<&naga::EntryPoint> {
        self.module.entry_points.iter().find(|e| e.name == name)
    }

    pub fn entry_stage(&self, name: &str) -> Option<ShaderStage> {
        self.entry_point(name).map(|e| e.stage)
    }

    pub fn workgroup_size(&self, entry: &str) -> Option<[u32; 3]> {
        self.entry_point(entry).map(|e| e.workgroup_size)
    }

    /// The file (the shader's own or an imported module), 1-based line and column and source
    /// line of a byte offset of [`Shader::source`].
    pub fn locate(&self, offset: u32) -> Origin<'_> {
        self.composed.locate(offset as usize)
    }

    /// Vertex inputs of an entry point: (location, type).
    pub fn vertex_inputs(&self, entry: &str) -> Vec<(u32, FieldType)> {
        let Some(ep) = self.entry_point(entry) else {
            return Vec::new();
        };
        let mut out = Vec::new();
        for arg in &ep.function.arguments {
            collect_locations(&self.module, arg.ty, arg.binding.as_ref(), &mut out);
        }
        out
    }

    /// Fragment outputs of an entry point: (location, type).
    pub fn fragment_outputs(&self, entry: &str) -> Vec<(u32, FieldType)> {
        let Some(result) = self
            .entry_point(entry)
            .and_then(|e| e.function.result.as_ref())
        else {
            return Vec::new();
        };
        let mut out = Vec::new();
        collect_locations(&self.module, result.ty, result.binding.as_ref(), &mut out);
        out
    }
}

fn collect_locations(
    module: &naga::Module,
    ty: naga::Handle<naga::Type>,
    binding: Option<&naga::Binding>,
    out: &mut Vec<(u32, FieldType)>,
) {
    match binding {
        Some(naga::Binding::Location { location, .. }) => {
            out.push((*location, field_type(module, ty)));
        }
        Some(naga::Binding::BuiltIn(_)) => {}
        None => {
            if let TypeInner::Struct { members, .. } = &module.types[ty].inner {
                for m in members {
                    collect_locations(module, m.ty, m.binding.as_ref(), out);
                }
            }
        }
    }
}

pub(crate) fn field_type(module: &naga::Module, ty: naga::Handle<naga::Type>) -> FieldType {
    use naga::VectorSize::{Bi, Quad, Tri};
    let f32_scalar = naga::Scalar::F32;
    match &module.types[ty].inner {
        TypeInner::Scalar(s) if *s == f32_scalar => FieldType::F32,
        TypeInner::Scalar(s) if *s == naga::Scalar::I32 => FieldType::I32,
        TypeInner::Scalar(s) if *s == naga::Scalar::U32 => FieldType::U32,
        TypeInner::Vector { size: Bi, scalar } if *scalar == f32_scalar => FieldType::Vec2,
        TypeInner::Vector { size: Tri, scalar } if *scalar == f32_scalar => FieldType::Vec3,
        TypeInner::Vector { size: Quad, scalar } if *scalar == f32_scalar => FieldType::Vec4,
        TypeInner::Matrix {
            columns: Quad,
            rows: Quad,
            scalar,
        } if *scalar == f32_scalar => FieldType::Mat4,
        _ => FieldType::Unsupported,
    }
}

// Whole: one match from naga's variable types to binding kinds, a case per kind.
fn reflect_overrides(module: &naga::Module) -> Vec<ReflectedOverride> {
    if module.overrides.is_empty() {
        return Vec::new();
    }
    // What each entry point keeps of them once the module is compacted down to it.
    let kept: Vec<(String, Vec<String>)> = module
        .entry_points
        .iter()
        .map(|ep| {
            let mut alone = module.clone();
            alone.entry_points.retain(|e| e.name == ep.name);
            naga::compact::compact(&mut alone, naga::compact::KeepUnused::No);
            let names = alone.overrides.iter().filter_map(|(_, o)| o.name.clone());
            (ep.name.clone(), names.collect())
        })
        .collect();
    module
        .overrides
        .iter()
        .map(|(handle, o)| ReflectedOverride {
            name: o.name.clone().unwrap_or_default(),
            is_bool: matches!(
                module.types[o.ty].inner,
                TypeInner::Scalar(naga::Scalar::BOOL)
            ),
            offset: module
                .overrides
                .get_span(handle)
                .to_range()
                .map_or(0, |r| r.start) as u32,
            used_by: kept
                .iter()
                .filter(|(_, names)| o.name.as_ref().is_some_and(|n| names.contains(n)))
                .map(|(entry, _)| entry.clone())
                .collect(),
        })
        .collect()
}

fn reflect_bindings(module: &naga::Module, info: &ModuleInfo) -> Vec<ReflectedBinding> {
    let mut out = Vec::new();
    for (handle, var) in module.global_variables.iter() {
        let Some(rb) = &var.binding else { continue };
        let ty = &module.types[var.ty];
        let kind = match (&var.space, &ty.inner) {
            (AddressSpace::Uniform, TypeInner::Struct { members, span }) => BindingKind::Uniform {
                members: members
                    .iter()
                    .map(|m| Member {
                        name: m.name.clone().unwrap_or_default(),
                        ty: field_type(module, m.ty),
                        offset: m.offset,
                    })
                    .collect(),
                size: *span,
            },
            (
                _,
                TypeInner::Image {
                    class,
                    dim,
                    arrayed,
                    ..
                },
            ) if matches!(
                (dim, arrayed, class),
                (naga::ImageDimension::D2, _, _) | (naga::ImageDimension::Cube, false, _)
            ) && !(matches!(class, ImageClass::Storage { .. })
                && *dim != naga::ImageDimension::D2) =>
            {
                let dim = match (dim, arrayed) {
                    (naga::ImageDimension::Cube, _) => TextureDim::Cube,
                    (_, true) => TextureDim::D2Array,
                    _ => TextureDim::D2,
                };
                match class {
                    ImageClass::Sampled { kind, multi: false } => BindingKind::Texture {
                        sample: match kind {
                            ScalarKind::Sint => TextureSample::Sint,
                            ScalarKind::Uint => TextureSample::Uint,
                            _ => TextureSample::Float,
                        },
                        dim,
                    },
                    ImageClass::Depth { multi: false } => BindingKind::Texture {
                        sample: TextureSample::Depth,
                        dim,
                    },
                    ImageClass::Storage { format, access } => BindingKind::StorageTexture {
                        format: *format,
                        write: access.contains(naga::StorageAccess::STORE),
                        read: access.contains(naga::StorageAccess::LOAD),
                        arrayed: *arrayed,
                    },
                    other => BindingKind::Other(format!("{other:?}")),
                }
            }
            (_, TypeInner::Sampler { comparison }) => BindingKind::Sampler {
                comparison: *comparison,
            },
            (AddressSpace::Storage { access }, inner) => BindingKind::StorageBuffer {
                read_only: !access.contains(naga::StorageAccess::STORE),
                vec4_array: matches!(inner, TypeInner::Array { base, size: naga::ArraySize::Dynamic, .. }
                    if field_type(module, *base) == FieldType::Vec4),
            },
            (space, inner) => BindingKind::Other(format!("{space:?} {inner:?}")),
        };
        out.push(ReflectedBinding {
            name: var.name.clone().unwrap_or_default(),
            group: rb.group,
            binding: rb.binding,
            kind,
            offset: module
                .global_variables
                .get_span(handle)
                .to_range()
                .map_or(0, |r| r.start as u32),
            used_by: module
                .entry_points
                .iter()
                .enumerate()
                .filter(|(i, _)| !info.get_entry_point(*i)[handle].is_empty())
                .map(|(_, e)| e.name.clone())
                .collect(),
        });
    }
    out.sort_by_key(|b| (b.group, b.binding));
    out
}
