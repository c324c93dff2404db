//! Textures copied by a compute pass into a plain 2D `f32` texture, for devices that cannot copy
//! them to a buffer directly. wgpu's OpenGL backend copies neither depth textures (it lacks
//! `DownlevelFlags::DEPTH_TEXTURE_AND_BUFFER_COPIES`) nor cube maps (it logs "Not implemented yet:
//! cubemap texture copy to buffer" and copies nothing), and of an array texture only its first
//! layer per copy.
//!
//! The source is read as an unfilterable `f32` texture, which every backend allows for each of
//! the pipeline formats, `depth32float` included. wgpu's OpenGL backend makes a square texture of
//! six layers a cube map (GL fixes a texture's target at creation), which only a cube view can
//! read, so such a texture is sampled by direction at each texel's centre with a nearest sampler:
//! exactly the texel, face by face in the order +X -X +Y -Y +Z -Z. The copy stacks the layers
//! vertically, as `ImageF32` does, in `r32float` for depth and `rgba32float` otherwise (both
//! hold every value of the pipeline's formats exactly).

use crate::{Gpu, GpuError};

/// The shape wgpu's OpenGL backend gives a texture of `layers` layers of `width` x `height`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Shape {
    Single,
    Cube,
    Array,
}

fn shape(width: u32, height: u32, layers: u32) -> Shape {
    match layers {
        1 => Shape::Single,
        6 if width == height => Shape::Cube,
        _ => Shape::Array,
    }
}

/// The declarations every variant shares; `FORMAT` and `TEXEL` are replaced for depth or colour.
const COMMON: &str = "
@group(0) @binding(1) var dst: texture_storage_2d<FORMAT, write>;
@group(0) @binding(2) var nearest: sampler;
fn texel(v: vec4<f32>) -> vec4<f32> { return TEXEL; }
";

const SINGLE: &str = "
@group(0) @binding(0) var src: texture_2d<f32>;
@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(src);
    if id.x >= size.x || id.y >= size.y { return; }
    textureStore(dst, id.xy, texel(textureLoad(src, id.xy, 0)));
}
";

const ARRAY: &str = "
@group(0) @binding(0) var src: texture_2d_array<f32>;
@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(src);
    let layer = id.y / size.y;
    if id.x >= size.x || layer >= textureNumLayers(src) { return; }
    textureStore(dst, id.xy, texel(textureLoad(src, vec2<u32>(id.x, id.y % size.y), layer, 0)));
}
";

// The direction of texel (x, y) of `face`: the inverse of the cube face selection
// (bounce_scene::cube_face_uv; s and t in [-1, 1] across the face).
const CUBE: &str = "
@group(0) @binding(0) var src: texture_cube<f32>;
@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(src);
    let face = id.y / size.y;
    if id.x >= size.x || face >= 6u { return; }
    let st = (vec2<f32>(f32(id.x), f32(id.y % size.y)) + 0.5) / vec2<f32>(size) * 2.0 - 1.0;
    let s = st.x;
    let t = st.y;
    var d = vec3<f32>(1.0, -t, -s);
    switch face {
        case 1u: { d = vec3<f32>(-1.0, -t, s); }
        case 2u: { d = vec3<f32>(s, 1.0, t); }
        case 3u: { d = vec3<f32>(s, -1.0, -t); }
        case 4u: { d = vec3<f32>(s, -t, 1.0); }
        case 5u: { d = vec3<f32>(-s, -t, -1.0); }
        default: {}
    }
    textureStore(dst, id.xy, texel(textureSampleLevel(src, nearest, d, 0.0)));
}
";

/// Whether `texture` must go through [`copy`] to be read back on this device.
pub fn needed(gpu: &Gpu, texture: &wgpu::Texture) -> bool {
    let depth = texture.format().is_depth_stencil_format();
    let layered = texture.depth_or_array_layers() > 1;
    let depth_copies = gpu
        .adapter
        .get_downlevel_capabilities()
        .flags
        .contains(wgpu::DownlevelFlags::DEPTH_TEXTURE_AND_BUFFER_COPIES);
    let gl = gpu.adapter.get_info().backend == wgpu::Backend::Gl;
    (depth && !depth_copies) || (layered && gl)
}

/// A texture of `width` x `height * layers` holding `source`'s values, layer by layer: `r32float`
/// for a depth texture (returned with `true`), `rgba32float` otherwise. `source` needs
/// `TEXTURE_BINDING` (every texture a plan reads has it, and every depth texture).
pub fn copy(
    gpu: &Gpu,
    source: &wgpu::Texture,
    name: &str,
) -> Result<(wgpu::Texture, bool), GpuError> {
    let (width, height) = (source.width(), source.height());
    let layers = source.depth_or_array_layers().max(1);
    let shape = shape(width, height, layers);
    let depth = source.format().is_depth_stencil_format();
    let format = if depth {
        wgpu::TextureFormat::R32Float
    } else {
        wgpu::TextureFormat::Rgba32Float
    };
    gpu.scoped(&format!("copying texture `{name}` for readback"), || {
        let dimension = match shape {
            Shape::Single => wgpu::TextureViewDimension::D2,
            Shape::Cube => wgpu::TextureViewDimension::Cube,
            Shape::Array => wgpu::TextureViewDimension::D2Array,
        };
        let (pipeline, bind_layout) = copy_pipeline(gpu, shape, dimension, depth);
        let copy = gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("shader copy"),
            size: wgpu::Extent3d {
                width,
                height: height * layers,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::STORAGE_BINDING | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let source_view = source.create_view(&wgpu::TextureViewDescriptor {
            label: Some("copy source"),
            dimension: Some(dimension),
            aspect: if depth {
                wgpu::TextureAspect::DepthOnly
            } else {
                wgpu::TextureAspect::All
            },
            ..Default::default()
        });
        let target = copy.create_view(&wgpu::TextureViewDescriptor::default());
        let bind_group = copy_bind_group(gpu, &bind_layout, shape, &source_view, &target);
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("shader copy"),
            });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bind_group, &[]);
            pass.dispatch_workgroups(width.div_ceil(8), (height * layers).div_ceil(8), 1);
        }
        gpu.queue.submit([encoder.finish()]);
        (copy, depth)
    })
}

/// The copy's compute pipeline for a source of `shape` (read through a view of `dimension`)
/// and its bind group layout.
// Whole: the copy's module, layout entries and pipeline, declared as wgpu takes them.
fn copy_pipeline(
    gpu: &Gpu,
    shape: Shape,
    dimension: wgpu::TextureViewDimension,
    depth: bool,
) -> (wgpu::ComputePipeline, wgpu::BindGroupLayout) {
    let (format, wgsl_format, texel) = if depth {
        (
            wgpu::TextureFormat::R32Float,
            "r32float",
            "vec4<f32>(v.r, 0.0, 0.0, 1.0)",
        )
    } else {
        (wgpu::TextureFormat::Rgba32Float, "rgba32float", "v")
    };
    let body = match shape {
        Shape::Single => SINGLE,
        Shape::Cube => CUBE,
        Shape::Array => ARRAY,
    };
    let module = gpu
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("shader copy"),
            source: wgpu::ShaderSource::Wgsl(
                format!("{COMMON}{body}")
                    .replace("FORMAT", wgsl_format)
                    .replace("TEXEL", texel)
                    .into(),
            ),
        });
    // Explicit, because a derived layout would take a sampled float texture for filterable,
    // which a depth texture is not.
    let mut layout_entries = vec![
        wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: dimension,
                multisampled: false,
            },
            count: None,
        },
        wgpu::BindGroupLayoutEntry {
            binding: 1,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::StorageTexture {
                access: wgpu::StorageTextureAccess::WriteOnly,
                format,
                view_dimension: wgpu::TextureViewDimension::D2,
            },
            count: None,
        },
    ];
    if shape == Shape::Cube {
        layout_entries.push(wgpu::BindGroupLayoutEntry {
            binding: 2,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::NonFiltering),
            count: None,
        });
    }
    let bind_layout = gpu
        .device
        .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shader copy"),
            entries: &layout_entries,
        });
    let pipeline_layout = gpu
        .device
        .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shader copy"),
            bind_group_layouts: &[Some(&bind_layout)],
            immediate_size: 0,
        });
    let pipeline = gpu
        .device
        .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("shader copy"),
            layout: Some(&pipeline_layout),
            module: &module,
            entry_point: Some("main"),
            compilation_options: Default::default(),
            cache: None,
        });
    (pipeline, bind_layout)
}

/// The source, the target and (for a cube) the nearest sampler, bound for the copy.
fn copy_bind_group(
    gpu: &Gpu,
    layout: &wgpu::BindGroupLayout,
    shape: Shape,
    source: &wgpu::TextureView,
    target: &wgpu::TextureView,
) -> wgpu::BindGroup {
    let nearest = gpu.device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("shader copy"),
        ..Default::default()
    });
    let mut entries = vec![
        wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::TextureView(source),
        },
        wgpu::BindGroupEntry {
            binding: 1,
            resource: wgpu::BindingResource::TextureView(target),
        },
    ];
    if shape == Shape::Cube {
        entries.push(wgpu::BindGroupEntry {
            binding: 2,
            resource: wgpu::BindingResource::Sampler(&nearest),
        });
    }
    gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("shader copy"),
        layout,
        entries: &entries,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_square_six_layer_textures_are_cubes() {
        assert_eq!(shape(64, 64, 1), Shape::Single);
        assert_eq!(shape(64, 64, 6), Shape::Cube);
        assert_eq!(shape(64, 32, 6), Shape::Array);
        assert_eq!(shape(64, 64, 4), Shape::Array);
    }
}
