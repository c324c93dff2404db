//! The scene's meshes on the GPU, each mesh file once however many objects draw it: one vertex
//! buffer per attribute in the mesh's own space, its index buffer (and the same with every
//! triangle's winding reversed, for objects that mirror it), and one bind group per material
//! (group 1 of raster passes). Where the objects stand is the renderer's
//! ([`crate::objects`]).

use std::collections::HashMap;

use crate::Gpu;
use crate::objects::SceneGeometry;
use bounce_scene::Mesh;
use wgpu::util::DeviceExt;

/// One mesh file's buffers.
pub struct MeshBuffers {
    /// By vertex attribute location: position, normal, uv.
    pub attributes: [wgpu::Buffer; 3],
    pub indices: wgpu::Buffer,
    /// `indices` with the second and third index of every triangle swapped: a mirroring
    /// transform turns a mesh inside out, and reversing the winding keeps `front_facing`
    /// meaning the outside.
    pub mirrored_indices: wgpu::Buffer,
    /// Index range and the scene's material index (the mesh's own plus its first material).
    pub draws: Vec<(std::ops::Range<u32>, usize)>,
    pub triangles: usize,
    /// The positions and indices, kept on the CPU: the visibility BVH is built from the objects'
    /// world triangles, which move.
    pub cpu_positions: Vec<[f32; 3]>,
    pub cpu_indices: Vec<u32>,
}

pub struct SceneBuffers {
    pub meshes: Vec<MeshBuffers>,
    pub material_layout: wgpu::BindGroupLayout,
    pub materials: Vec<wgpu::BindGroup>,
}

pub(crate) fn buffer(
    gpu: &Gpu,
    label: &str,
    bytes: &[u8],
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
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

impl MeshBuffers {
    fn new(gpu: &Gpu, mesh: &Mesh, first_material: usize) -> MeshBuffers {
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
        let index = wgpu::BufferUsages::INDEX;
        let indices = buffer(gpu, "indices", bytemuck::cast_slice(&mesh.indices), index);
        let mut reversed = mesh.indices.clone();
        for triangle in reversed.chunks_exact_mut(3) {
            triangle.swap(1, 2);
        }
        let mirrored_indices = buffer(
            gpu,
            "mirrored indices",
            bytemuck::cast_slice(&reversed),
            index,
        );
        let draws = mesh
            .draws
            .iter()
            .filter(|d| d.index_count > 0)
            .map(|d| {
                (
                    d.first_index..d.first_index + d.index_count,
                    first_material.saturating_add(d.material),
                )
            })
            .collect();
        MeshBuffers {
            attributes,
            indices,
            mirrored_indices,
            draws,
            triangles: mesh.triangle_count(),
            cpu_positions: mesh.positions.clone(),
            cpu_indices: mesh.indices.clone(),
        }
    }
}

impl SceneBuffers {
    /// Uploads the scene's meshes and materials; `material_layout` is the layout of group 1 its
    /// bind groups take.
    // Whole: the scene's buffers and material bind groups uploaded one after another.
    pub fn new(
        gpu: &Gpu,
        geometry: &SceneGeometry<'_>,
        material_layout: wgpu::BindGroupLayout,
    ) -> SceneBuffers {
        let meshes = geometry
            .meshes
            .iter()
            .map(|m| MeshBuffers::new(gpu, m.mesh, m.first_material))
            .collect();
        let materials = geometry.materials;
        let mut samplers: HashMap<bounce_scene::Sampling, wgpu::Sampler> = HashMap::new();
        let white = bounce_scene::TextureImage {
            width: 1,
            height: 1,
            rgba8_srgb: vec![255; 4],
        };
        let bind_groups = materials
            .iter()
            .map(|m| {
                // w: the cut-out threshold on the map's alpha; 0 cuts nothing out.
                let albedo = [
                    m.albedo[0],
                    m.albedo[1],
                    m.albedo[2],
                    m.alpha_cutoff.unwrap_or(0.0),
                ];
                let uniform = buffer(
                    gpu,
                    "material",
                    bytemuck::cast_slice(&albedo),
                    wgpu::BufferUsages::UNIFORM,
                );
                let image = m.albedo_texture.as_ref().unwrap_or(&white);
                let rows = bottom_row_first(image);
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
                    &rows,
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
                            resource: wgpu::BindingResource::Sampler(
                                samplers
                                    .entry(m.sampling)
                                    .or_insert_with(|| sampler(gpu, m.sampling)),
                            ),
                        },
                    ],
                })
            })
            .collect();
        SceneBuffers {
            meshes,
            material_layout,
            materials: bind_groups,
        }
    }
}

/// The image's rows bottom first: bounce's texture coordinates put v = 0 at the image's bottom
/// row (OBJ's convention, which the glTF loader converts to, and what the CPU's
/// `TextureImage::sample_linear_nearest` reads), and a texture's first row is at v = 0.
fn bottom_row_first(image: &bounce_scene::TextureImage) -> Vec<u8> {
    let row = image.width as usize * 4;
    if row == 0 {
        return image.rgba8_srgb.clone();
    }
    image
        .rgba8_srgb
        .chunks(row)
        .rev()
        .flatten()
        .copied()
        .collect()
}

/// The albedo maps' sampler for `sampling` (one per distinct sampling in the scene).
fn sampler(gpu: &Gpu, sampling: bounce_scene::Sampling) -> wgpu::Sampler {
    let address = |wrap| match wrap {
        bounce_scene::Wrap::Repeat => wgpu::AddressMode::Repeat,
        bounce_scene::Wrap::ClampToEdge => wgpu::AddressMode::ClampToEdge,
        bounce_scene::Wrap::MirroredRepeat => wgpu::AddressMode::MirrorRepeat,
    };
    let filter = |nearest| {
        if nearest {
            wgpu::FilterMode::Nearest
        } else {
            wgpu::FilterMode::Linear
        }
    };
    gpu.device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("albedo map"),
        address_mode_u: address(sampling.wrap_u),
        address_mode_v: address(sampling.wrap_v),
        mag_filter: filter(sampling.mag_nearest),
        min_filter: filter(sampling.min_nearest),
        ..Default::default()
    })
}
