//! GPU objects that outlive a plan, in the manner of kajiya's pipeline and transient-resource
//! caches: shader modules (one per source text), bind group layouts, pipeline layouts, render and
//! compute pipelines (each keyed by what defines it), samplers, the scene's buffers (keyed by the
//! scene's contents) and textures (by descriptor and usage, see [`crate::texture_pool`]).
//!
//! A [`crate::Renderer`] built for a new plan takes what still fits and creates the rest. Every
//! build starts a *generation*; an entry remembers the last generation that used it, and
//! [`GpuCache::trim`] drops what the recent plans did not use: textures (the memory) after
//! [`TEXTURE_PLANS`] plans, the small objects after [`OBJECT_PLANS`].
//!
//! Objects are created inside error scopes and cached only once the device accepted them, so a
//! refused pipeline is not handed to the next plan.

use crate::geometry::{SceneBuffers, material_layout};
use crate::objects::SceneGeometry;
use crate::texture_pool::TexturePool;
use crate::{Gpu, GpuError};
use bounce_graph::Filter;
use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex, MutexGuard};

/// Free textures unused by this many recent plans are dropped (the current and the previous
/// plan keep theirs: switching back and forth reallocates nothing).
pub const TEXTURE_PLANS: u64 = 2;
/// Modules, layouts and pipelines unused by this many recent plans are dropped.
pub const OBJECT_PLANS: u64 = 8;

/// A cached object and the last generation that used it.
struct Entry<T> {
    value: T,
    used: u64,
}

/// What defines a compute pipeline.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct ComputeKey {
    pub module: u64,
    pub layout: u64,
    pub entry: String,
    pub facts: crate::frame_facts::FrameFacts,
}

/// What defines a render pipeline (the state bounce varies; the rest is fixed by the executor).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct RenderKey {
    pub module: u64,
    pub layout: u64,
    pub vertex: String,
    /// `None`: depth only.
    pub fragment: Option<String>,
    /// Per vertex buffer slot: (shader location, two or three floats).
    pub vertex_inputs: Vec<(u32, bool)>,
    pub colour_formats: Vec<wgpu::TextureFormat>,
    pub depth: bool,
}

/// How often each kind of object was found in the cache or created (tests and measurements).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CacheStats {
    pub modules_created: u64,
    pub pipelines_created: u64,
    pub pipelines_reused: u64,
    pub layouts_created: u64,
    pub textures_created: u64,
    pub textures_reused: u64,
    pub scenes_uploaded: u64,
}

pub(crate) struct Inner {
    pub generation: u64,
    /// Whether textures keep the record of what they hold when they return to the pool, so a
    /// later plan may skip a step whose output is already there ([`crate::change`]).
    pub carry_contents: bool,
    next_id: u64,
    modules: HashMap<String, Entry<(u64, wgpu::ShaderModule)>>,
    layouts: HashMap<Vec<wgpu::BindGroupLayoutEntry>, Entry<(u64, wgpu::BindGroupLayout)>>,
    pipeline_layouts: HashMap<(u64, bool), Entry<(u64, wgpu::PipelineLayout)>>,
    compute: HashMap<ComputeKey, Entry<wgpu::ComputePipeline>>,
    render: HashMap<RenderKey, Entry<wgpu::RenderPipeline>>,
    samplers: HashMap<Filter, wgpu::Sampler>,
    scenes: HashMap<u64, Entry<Arc<SceneBuffers>>>,
    /// The pipeline layout of no bind groups (the partial clear's).
    empty_layout: Option<(u64, wgpu::PipelineLayout)>,
    material_layout: Option<wgpu::BindGroupLayout>,
    pub textures: TexturePool,
    pub stats: CacheStats,
}

/// The cache, shared by the renderers built from it (a renderer gives its textures back when it
/// is dropped). Cloning shares it.
#[derive(Clone)]
pub struct GpuCache {
    inner: Arc<Mutex<Inner>>,
}

impl Default for GpuCache {
    fn default() -> Self {
        GpuCache::new()
    }
}

impl GpuCache {
    pub fn new() -> GpuCache {
        GpuCache {
            inner: Arc::new(Mutex::new(Inner {
                generation: 0,
                carry_contents: false,
                next_id: 0,
                modules: HashMap::new(),
                layouts: HashMap::new(),
                pipeline_layouts: HashMap::new(),
                compute: HashMap::new(),
                render: HashMap::new(),
                samplers: HashMap::new(),
                scenes: HashMap::new(),
                material_layout: None,
                empty_layout: None,
                textures: TexturePool::default(),
                stats: CacheStats::default(),
            })),
        }
    }

    /// A poisoned lock only means a panic elsewhere; every entry is still a valid object.
    pub(crate) fn lock(&self) -> MutexGuard<'_, Inner> {
        self.inner.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Textures given back by a renderer keep the record of what they hold, so a renderer of a
    /// later plan skips the steps whose outputs are already there (off by default: a new
    /// renderer then runs every step on its first frame, as a fresh one would).
    pub fn set_carry_contents(&self, carry: bool) {
        self.lock().carry_contents = carry;
    }

    pub fn stats(&self) -> CacheStats {
        self.lock().stats
    }

    /// Drops what the recent plans did not use (see the module comment).
    pub fn trim(&self) {
        let mut inner = self.lock();
        let now = inner.generation;
        let keep = |used: u64| used + OBJECT_PLANS > now;
        inner.modules.retain(|_, e| keep(e.used));
        inner.layouts.retain(|_, e| keep(e.used));
        inner.pipeline_layouts.retain(|_, e| keep(e.used));
        inner.compute.retain(|_, e| keep(e.used));
        inner.render.retain(|_, e| keep(e.used));
        inner.scenes.retain(|_, e| keep(e.used));
        inner.textures.trim(now, TEXTURE_PLANS);
    }

    /// Free textures in the pool (tests).
    pub fn free_textures(&self) -> usize {
        self.lock().textures.len()
    }
}

impl Inner {
    /// Starts a plan: what it uses from now on is marked with the new generation.
    pub fn begin_plan(&mut self) -> u64 {
        self.generation += 1;
        self.generation
    }

    fn id(&mut self) -> u64 {
        self.next_id += 1;
        self.next_id
    }

    /// The module compiled from `source` (`label` names it in GPU errors); its id keys the
    /// pipelines made from it.
    pub fn module(
        &mut self,
        gpu: &Gpu,
        source: &str,
        label: &str,
    ) -> Result<(u64, wgpu::ShaderModule), GpuError> {
        let now = self.generation;
        if let Some(e) = self.modules.get_mut(source) {
            e.used = now;
            return Ok(e.value.clone());
        }
        let module = gpu.scoped(&format!("compiling `{label}`"), || {
            gpu.device
                .create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(label),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                })
        })?;
        let value = (self.id(), module);
        self.stats.modules_created += 1;
        self.modules.insert(
            source.to_owned(),
            Entry {
                value: value.clone(),
                used: now,
            },
        );
        Ok(value)
    }

    pub fn bind_group_layout(
        &mut self,
        gpu: &Gpu,
        entries: &[wgpu::BindGroupLayoutEntry],
    ) -> Result<(u64, wgpu::BindGroupLayout), GpuError> {
        let now = self.generation;
        if let Some(e) = self.layouts.get_mut(entries) {
            e.used = now;
            return Ok(e.value.clone());
        }
        let layout = gpu.scoped("creating a bind group layout", || {
            gpu.device
                .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                    label: None,
                    entries,
                })
        })?;
        let value = (self.id(), layout);
        self.stats.layouts_created += 1;
        self.layouts.insert(
            entries.to_vec(),
            Entry {
                value: value.clone(),
                used: now,
            },
        );
        Ok(value)
    }

    /// The material layout of group 1: one for the cache's life, shared by every scene upload
    /// and pipeline layout, so their bind groups are interchangeable.
    pub fn material_layout(&mut self, gpu: &Gpu) -> wgpu::BindGroupLayout {
        self.material_layout
            .get_or_insert_with(|| material_layout(gpu))
            .clone()
    }

    /// The pipeline layout of group 0 (`layout`, by id) and, if `material`, group 1.
    pub fn pipeline_layout(
        &mut self,
        gpu: &Gpu,
        layout: &(u64, wgpu::BindGroupLayout),
        material: bool,
    ) -> Result<(u64, wgpu::PipelineLayout), GpuError> {
        let now = self.generation;
        let key = (layout.0, material);
        if let Some(e) = self.pipeline_layouts.get_mut(&key) {
            e.used = now;
            return Ok(e.value.clone());
        }
        let material_layout = material.then(|| self.material_layout(gpu));
        let pipeline_layout = gpu.scoped("creating a pipeline layout", || {
            let mut groups: Vec<Option<&wgpu::BindGroupLayout>> = vec![Some(&layout.1)];
            if let Some(m) = &material_layout {
                groups.push(Some(m));
            }
            gpu.device
                .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: None,
                    bind_group_layouts: &groups,
                    immediate_size: 0,
                })
        })?;
        let value = (self.id(), pipeline_layout);
        self.pipeline_layouts.insert(
            key,
            Entry {
                value: value.clone(),
                used: now,
            },
        );
        Ok(value)
    }

    /// The pipeline layout of no bind groups: one for the cache's life.
    pub fn empty_pipeline_layout(&mut self, gpu: &Gpu) -> (u64, wgpu::PipelineLayout) {
        if let Some(layout) = &self.empty_layout {
            return layout.clone();
        }
        let layout = gpu
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("no bindings"),
                bind_group_layouts: &[],
                immediate_size: 0,
            });
        let value = (self.id(), layout);
        self.empty_layout = Some(value.clone());
        value
    }

    pub fn compute_pipeline(
        &mut self,
        key: ComputeKey,
        create: impl FnOnce() -> Result<wgpu::ComputePipeline, GpuError>,
    ) -> Result<wgpu::ComputePipeline, GpuError> {
        let now = self.generation;
        if let Some(e) = self.compute.get_mut(&key) {
            e.used = now;
            self.stats.pipelines_reused += 1;
            return Ok(e.value.clone());
        }
        let pipeline = create()?;
        self.stats.pipelines_created += 1;
        self.compute.insert(
            key,
            Entry {
                value: pipeline.clone(),
                used: now,
            },
        );
        Ok(pipeline)
    }

    pub fn render_pipeline(
        &mut self,
        key: RenderKey,
        create: impl FnOnce() -> Result<wgpu::RenderPipeline, GpuError>,
    ) -> Result<wgpu::RenderPipeline, GpuError> {
        let now = self.generation;
        if let Some(e) = self.render.get_mut(&key) {
            e.used = now;
            self.stats.pipelines_reused += 1;
            return Ok(e.value.clone());
        }
        let pipeline = create()?;
        self.stats.pipelines_created += 1;
        self.render.insert(
            key,
            Entry {
                value: pipeline.clone(),
                used: now,
            },
        );
        Ok(pipeline)
    }

    pub fn sampler(&mut self, gpu: &Gpu, filter: Filter) -> wgpu::Sampler {
        self.samplers
            .entry(filter)
            .or_insert_with(|| {
                let (mode, compare) = match filter {
                    Filter::Linear => (wgpu::FilterMode::Linear, None),
                    Filter::Nearest => (wgpu::FilterMode::Nearest, None),
                    Filter::Compare => (
                        wgpu::FilterMode::Linear,
                        Some(wgpu::CompareFunction::LessEqual),
                    ),
                };
                gpu.device.create_sampler(&wgpu::SamplerDescriptor {
                    mag_filter: mode,
                    min_filter: mode,
                    compare,
                    ..Default::default()
                })
            })
            .clone()
    }

    /// The scene on the GPU, uploaded once per contents; the key is returned too (it is part of
    /// what a rasterising step's output depends on).
    pub fn scene(
        &mut self,
        gpu: &Gpu,
        geometry: &SceneGeometry<'_>,
    ) -> Result<(u64, Arc<SceneBuffers>), GpuError> {
        let now = self.generation;
        let key = scene_key(geometry);
        if let Some(e) = self.scenes.get_mut(&key) {
            e.used = now;
            return Ok((key, e.value.clone()));
        }
        let layout = self.material_layout(gpu);
        let buffers = gpu.scoped("uploading the scene", || {
            SceneBuffers::new(gpu, geometry, layout)
        })?;
        let buffers = Arc::new(buffers);
        self.stats.scenes_uploaded += 1;
        self.scenes.insert(
            key,
            Entry {
                value: buffers.clone(),
                used: now,
            },
        );
        Ok((key, buffers))
    }
}

/// A hash of everything the scene's buffers are made from (the meshes, where their materials
/// start, and the materials); not where the objects stand, which the renderer writes.
pub fn scene_key(geometry: &SceneGeometry<'_>) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    let bytes = |h: &mut std::collections::hash_map::DefaultHasher, b: &[u8]| {
        b.len().hash(h);
        h.write(b);
    };
    geometry.meshes.len().hash(&mut h);
    for m in &geometry.meshes {
        let mesh = m.mesh;
        m.first_material.hash(&mut h);
        bytes(&mut h, bytemuck::cast_slice(&mesh.positions));
        bytes(&mut h, bytemuck::cast_slice(&mesh.normals));
        bytes(&mut h, bytemuck::cast_slice(&mesh.uvs));
        bytes(&mut h, bytemuck::cast_slice(&mesh.indices));
        for d in &mesh.draws {
            (d.first_index, d.index_count, d.material).hash(&mut h);
        }
    }
    for m in geometry.materials {
        m.name.hash(&mut h);
        bytes(&mut h, bytemuck::cast_slice(&m.albedo));
        m.alpha_cutoff.map(f32::to_bits).hash(&mut h);
        m.sampling.hash(&mut h);
        match &m.albedo_texture {
            Some(t) => {
                (t.width, t.height).hash(&mut h);
                bytes(&mut h, &t.rgba8_srgb);
            }
            None => 0u8.hash(&mut h),
        }
    }
    h.finish()
}
