//! The scene on the GPU: one vertex buffer per attribute, one index buffer, one bind group per
//! material (group 1 of raster passes), and the triangles' BVH (a storage buffer for compute
//! passes that test visibility, in `bounce-bvh`'s packed layout).

use crate::Gpu;
use bounce_scene::{Material, Mesh};
use std::sync::OnceLock;
use wgpu::util::DeviceExt;

pub struct SceneBuffers {
    /// By vertex attribute location: position, normal, uv.
    pub attributes: [wgpu::Buffer; 3],
    pub indices: wgpu::Buffer,
    pub draws: Vec<(std::ops::Range<u32>, usize)>,
    pub material_layout: wgpu::BindGroupLayout,
    pub materials: Vec<wgpu::BindGroup>,
    /// `bounce_bvh::Bvh::gpu_words` of the scene's triangles (never empty: it has a header),
    /// built the first time a pass binds it (see [`SceneBuffers::bvh`]).
    bvh: OnceLock<wgpu::Buffer>,
}

/// The mesh's triangles, in world space (the scene has no transforms).
fn triangles(mesh: &Mesh) -> Vec<[glam::Vec3; 3]> {
    let vertex = |i: u32| {
        mesh.positions
            .get(i as usize)
            .map_or(glam::Vec3::NAN, |&p| glam::Vec3::from_array(p))
    };
    // A dangling index gives a NaN vertex, which the BVH skips like any non-finite triangle.
    mesh.indices
        .chunks_exact(3)
        .map(|t| [vertex(t[0]), vertex(t[1]), vertex(t[2])])
        .collect()
}

fn buffer(gpu: &Gpu, label: &str, bytes: &[u8], usage: wgpu::BufferUsages) -> wgpu::Buffer {
    // wgpu refuses zero-sized vertex/index buffers being bound; an empty mesh draws nothing,
    // but still gets a 4-byte buffer so every binding is valid.
    let padded;
    let contents = if bytes.is_empty() {
        padded = [0u8; 4];
        &padded[..]
    } else {
        bytes
    };
    gpu.device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage,
        })
}

pub fn material_layout(gpu: &Gpu) -> wgpu::BindGroupLayout {
    let stages = wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT;
    gpu.device
        .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("material"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: bounce_shader::contract::MATERIAL_UNIFORM,
                    visibility: stages,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: bounce_shader::contract::MATERIAL_TEXTURE,
                    visibility: stages,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: bounce_shader::contract::MATERIAL_SAMPLER,
                    visibility: stages,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        })
}

impl SceneBuffers {
    /// Uploads the scene; `material_layout` is the layout of group 1 its bind groups take.
    pub fn new(
        gpu: &Gpu,
        mesh: &Mesh,
        materials: &[Material],
        material_layout: wgpu::BindGroupLayout,
    ) -> SceneBuffers {
        let vertex = wgpu::BufferUsages::VERTEX;
        let attributes = [
            buffer(
                gpu,
                "positions",
                bytemuck::cast_slice(&mesh.positions),
                vertex,
            ),
            buffer(gpu, "normals", bytemuck::cast_slice(&mesh.normals), vertex),
            buffer(gpu, "uvs", bytemuck::cast_slice(&mesh.uvs), vertex),
        ];
        let indices = buffer(
            gpu,
            "indices",
            bytemuck::cast_slice(&mesh.indices),
            wgpu::BufferUsages::INDEX,
        );
        let sampler = gpu.device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("albedo map"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let white = bounce_scene::TextureImage {
            width: 1,
            height: 1,
            rgba8_srgb: vec![255; 4],
        };
        let bind_groups = materials
            .iter()
            .map(|m| {
                let albedo = [m.albedo[0], m.albedo[1], m.albedo[2], 1.0];
                let uniform = buffer(
                    gpu,
                    "material",
                    bytemuck::cast_slice(&albedo),
                    wgpu::BufferUsages::UNIFORM,
                );
                let image = m.albedo_texture.as_ref().unwrap_or(&white);
                let texture = gpu.device.create_texture_with_data(
                    &gpu.queue,
                    &wgpu::TextureDescriptor {
                        label: Some(&m.name),
                        size: wgpu::Extent3d {
                            width: image.width,
                            height: image.height,
                            depth_or_array_layers: 1,
                        },
                        mip_level_count: 1,
                        sample_count: 1,
                        dimension: wgpu::TextureDimension::D2,
                        // sRGB-encoded texels; sampling returns linear reflectance.
                        format: wgpu::TextureFormat::Rgba8UnormSrgb,
                        usage: wgpu::TextureUsages::TEXTURE_BINDING,
                        view_formats: &[],
                    },
                    wgpu::util::TextureDataOrder::LayerMajor,
                    &image.rgba8_srgb,
                );
                let view = texture.create_view(&Default::default());
                gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(&m.name),
                    layout: &material_layout,
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: bounce_shader::contract::MATERIAL_UNIFORM,
                            resource: uniform.as_entire_binding(),
                        },
                        wgpu::BindGroupEntry {
                            binding: bounce_shader::contract::MATERIAL_TEXTURE,
                            resource: wgpu::BindingResource::TextureView(&view),
                        },
                        wgpu::BindGroupEntry {
                            binding: bounce_shader::contract::MATERIAL_SAMPLER,
                            resource: wgpu::BindingResource::Sampler(&sampler),
                        },
                    ],
                })
            })
            .collect();
        let draws = mesh
            .draws
            .iter()
            .filter(|d| d.index_count > 0)
            .map(|d| (d.first_index..d.first_index + d.index_count, d.material))
            .collect();
        SceneBuffers {
            attributes,
            indices,
            draws,
            material_layout,
            materials: bind_groups,
            bvh: OnceLock::new(),
        }
    }

    /// The BVH of `mesh` (the mesh these buffers hold), built on the first call: a pipeline
    /// that tests no visibility never pays for it.
    pub fn bvh(&self, gpu: &Gpu, mesh: &Mesh) -> &wgpu::Buffer {
        self.bvh.get_or_init(|| {
            let bvh = bounce_bvh::Bvh::build(&triangles(mesh));
            buffer(
                gpu,
                "scene bvh",
                bytemuck::cast_slice(&bvh.gpu_words()),
                wgpu::BufferUsages::STORAGE,
            )
        })
    }
}
