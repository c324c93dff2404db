//! The check of one binding of a pass against the resource the pipeline binds to it (split from
//! `check.rs`, which walks the pass and its bindings).

use crate::check::{Checker, describe_binding, describe_resource, storage_format, storage_name};
use crate::contract::{builtin_fields, member_name, parameter_fits, parameter_types};
use crate::{BindingKind, Member, ReflectedBinding, TextureDim, TextureSample};
use bounce_graph::graph::PassKind;
use bounce_graph::graph::ResourceKind;
use bounce_graph::schema::{Builtin, Format};
use bounce_graph::{Filter, ResourceId};

impl Checker<'_> {
    pub(crate) fn check_resource_binding(&mut self, b: &ReflectedBinding, r: ResourceId) {
        let pass = self.graph.passes[self.pass].clone();
        let resource = self.graph.resources[r].clone();
        let written = pass.writes.contains(&r);
        let name = resource.name.as_str();
        match (&resource.kind, &b.kind) {
            (ResourceKind::Texture { format, cube, .. }, BindingKind::Texture { sample, dim }) => {
                let texture = BoundTexture {
                    name,
                    format: *format,
                    cube: *cube,
                    written,
                };
                self.check_sampled_texture(b, &texture, *sample, *dim)
            }
            (
                ResourceKind::Texture { format, cube, .. },
                BindingKind::StorageTexture {
                    format: declared,
                    write,
                    arrayed,
                    ..
                },
            ) => {
                let storage = StorageUse {
                    declared: *declared,
                    write: *write,
                    arrayed: *arrayed,
                };
                let texture = BoundTexture {
                    name,
                    format: *format,
                    cube: *cube,
                    written,
                };
                self.check_storage_texture(b, &texture, storage)
            }
            (ResourceKind::Uniform { params }, BindingKind::Uniform { members, .. }) => {
                self.check_uniform_block(b, name, params, members)
            }
            (ResourceKind::Builtin(builtin), BindingKind::Uniform { members, .. }) => {
                self.check_builtin_block(b, *builtin, members)
            }
            (ResourceKind::Sampler(filter), BindingKind::Sampler { comparison }) => {
                if (*filter == Filter::Compare) != *comparison {
                    self.in_shader(
                        b.offset,
                        format!(
                            "`{}` and sampler `{}` ({filter:?}) disagree on depth comparison",
                            b.name, name
                        ),
                    );
                }
            }
            (
                ResourceKind::SceneBvh,
                BindingKind::StorageBuffer {
                    read_only,
                    vec4_array,
                },
            ) => {
                let compute = matches!(pass.kind, PassKind::Compute { .. });
                self.check_scene_bvh(b, name, compute, *read_only && *vec4_array)
            }
            (kind, shader_kind) => self.in_shader(
                b.offset,
                format!(
                    "`{}` is {}, but it is bound to `{}`, which is {}",
                    b.name,
                    describe_binding(shader_kind),
                    name,
                    describe_resource(kind)
                ),
            ),
        }
    }

    /// A sampled texture: not written by the pass, of a sample type and shape the resource has.
    fn check_sampled_texture(
        &mut self,
        b: &ReflectedBinding,
        texture: &BoundTexture,
        sample: TextureSample,
        dim: TextureDim,
    ) {
        let BoundTexture {
            name: resource,
            format,
            cube,
            written,
        } = *texture;
        if written {
            self.in_shader(
                b.offset,
                format!(
                    "`{}` is a sampled texture, but the pass writes `{}` (use texture_storage_2d)",
                    b.name, resource
                ),
            );
        }
        // A depth texture also reads as texture_2d<f32> (unfilterable): `textureLoad` of a
        // texture_depth_2d has no GLSL translation, so the OpenGL backend needs this.
        let ok = match sample {
            TextureSample::Depth => format.is_depth(),
            TextureSample::Float => true,
            TextureSample::Sint | TextureSample::Uint => false,
        };
        // A cube is six layers: sampled by direction, or loaded face by face.
        let shape_ok = match dim {
            TextureDim::D2 => !cube,
            TextureDim::D2Array | TextureDim::Cube => cube,
        };
        if ok && shape_ok {
            return;
        }
        let wanted = if cube {
            format!(
                "{} or {}",
                TextureDim::Cube.wgsl(format.is_depth()),
                TextureDim::D2Array.wgsl(format.is_depth())
            )
        } else {
            TextureDim::D2.wgsl(format.is_depth()).to_owned()
        };
        let what = if cube { "a cube" } else { "not a cube" };
        self.in_shader(
            b.offset,
            format!(
                "`{}` does not match `{}` ({format:?}, {what}): declare it as {wanted}",
                b.name, resource
            ),
        );
    }

    /// A storage texture: 2D (a cube is written face by face), of the resource's format, and
    /// written only where the pass declares the write.
    fn check_storage_texture(
        &mut self,
        b: &ReflectedBinding,
        texture: &BoundTexture,
        storage: StorageUse,
    ) {
        let BoundTexture {
            name: resource,
            format,
            cube,
            written,
        } = *texture;
        // A cube is written one face per dispatch (OpenGL stores to no cube map as a
        // 2D array): texture_storage_2d, the face in the Light block's `face`.
        if storage.arrayed {
            self.in_shader(
                b.offset,
                format!(
                    "storage texture `{}` is an array: write {} as texture_storage_2d{}",
                    b.name,
                    resource,
                    if cube {
                        " (the pass runs once per face; `light.face` says which)"
                    } else {
                        ""
                    }
                ),
            );
        }
        match storage_format(format) {
            Some(expected) if expected == storage.declared => {}
            Some(expected) => self.in_shader(
                b.offset,
                format!(
                    "storage texture `{}` is declared {}, but `{}` is {format:?} ({}): the formats differ",
                    b.name, storage_name(storage.declared), resource, storage_name(expected)
                ),
            ),
            None => self.in_shader(
                b.offset,
                format!("`{}` ({format:?}) cannot be a storage texture", resource),
            ),
        }
        if storage.write && !written {
            self.in_shader(
                b.offset,
                format!(
                    "storage texture `{}` is written, but the pass declares `{}` as read (add it to `writes`)",
                    b.name, resource
                ),
            );
        }
    }

    /// A parameter block: each member is one of the block's parameters, of a type that fits it.
    fn check_uniform_block(
        &mut self,
        b: &ReflectedBinding,
        resource: &str,
        params: &[String],
        members: &[Member],
    ) {
        for m in members {
            let param = params.iter().find(|p| member_name(p) == m.name);
            let decl = param.and_then(|p| self.graph.loaded.pipeline.parameters.get(p));
            match (param, decl) {
                (Some(p), Some(decl)) if !parameter_fits(decl, m.ty) => self.in_shader(
                    b.offset,
                    format!(
                        "member `{}` is {}, but parameter `{p}` ({}) needs {}",
                        m.name,
                        m.ty.wgsl(),
                        decl.kind_name(),
                        parameter_types(decl)
                    ),
                ),
                (Some(_), Some(_)) => {}
                _ => self.in_shader(
                    b.offset,
                    format!(
                        "member `{}` of `{}` is none of the block `{}`'s parameters ({})",
                        m.name,
                        b.name,
                        resource,
                        params
                            .iter()
                            .map(|p| member_name(p))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ),
            }
        }
    }

    /// A builtin block: each member is one of the builtin's fields, of its type.
    fn check_builtin_block(&mut self, b: &ReflectedBinding, builtin: Builtin, members: &[Member]) {
        let fields = builtin_fields(builtin);
        for m in members {
            match fields.iter().find(|(n, _)| *n == m.name) {
                Some((_, ty)) if *ty == m.ty => {}
                Some((_, ty)) => self.in_shader(
                    b.offset,
                    format!(
                        "member `{}` of builtin {builtin:?} is {}, not {}",
                        m.name,
                        ty.wgsl(),
                        m.ty.wgsl()
                    ),
                ),
                None => self.in_shader(
                    b.offset,
                    format!(
                        "builtin {builtin:?} has no field `{}` (fields: {})",
                        m.name,
                        fields
                            .iter()
                            .map(|(n, t)| format!("{n}: {}", t.wgsl()))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ),
            }
        }
    }

    /// The scene's BVH: only in compute passes, as a read-only array of vec4.
    fn check_scene_bvh(
        &mut self,
        b: &ReflectedBinding,
        resource: &str,
        compute: bool,
        vec4_array_read_only: bool,
    ) {
        if !compute {
            self.in_shader(
                b.offset,
                format!(
                    "`{}` binds the scene's BVH `{}` in a raster pass: only compute passes may (storage buffers are not available to every backend's vertex stage)",
                    b.name, resource
                ),
            );
        } else if !vec4_array_read_only {
            self.in_shader(
                b.offset,
                format!(
                    "`{}` is bound to the scene's BVH `{}`: declare it as `var<storage, read> {}: array<vec4<f32>>`",
                    b.name, resource, b.name
                ),
            );
        }
    }
}

/// The texture resource a binding is bound to, and whether the pass writes it.
#[derive(Clone, Copy)]
struct BoundTexture<'a> {
    name: &'a str,
    format: Format,
    cube: bool,
    written: bool,
}

/// How a shader declares a storage texture.
#[derive(Clone, Copy)]
struct StorageUse {
    declared: naga::StorageFormat,
    write: bool,
    arrayed: bool,
}
