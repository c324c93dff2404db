//! Realising a plan: its physical textures taken from the cache's pool (or allocated), each
//! step's bind groups, uniform buffers and pipeline, and what each step's outputs depend on.

use crate::allocate::{TextureViews, allocate_texture, check_sizes};
use crate::bindings::UniformSlot;
use crate::cache::{GpuCache, Inner};
use crate::change::{Output, StepKey};
use crate::geometry::SceneBuffers;
use crate::objects::{Objects, SceneGeometry};
use crate::pipelines::{GeometryUse, Prepared, prepare_pass};
use crate::scene_bvh::SceneBvh;
use crate::texture_pool::Leased;
use crate::{Gpu, GpuError, formats};
use bounce_graph::graph::PassKind;
use bounce_graph::plan::PlannedStep;
use bounce_graph::{Graph, IdVec, PhysicalId, Plan, RasterView, StepId};
use bounce_shader::PipelineShaders;
use std::collections::BTreeMap;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, OnceLock};

/// A plan's GPU objects, ready for a renderer.
pub(crate) struct Realised {
    pub generation: u64,
    /// By physical texture, with the record of what each holds (`None`: unknown).
    pub textures: IdVec<PhysicalId, Leased>,
    pub content: IdVec<PhysicalId, Option<u64>>,
    pub views: IdVec<PhysicalId, TextureViews>,
    pub scene: Arc<SceneBuffers>,
    pub objects: Objects,
    /// Created when a step binds it.
    pub bvh: Option<SceneBvh>,
    /// By step.
    pub steps: IdVec<StepId, Prepared>,
    pub uniforms: IdVec<StepId, Vec<UniformSlot>>,
    pub keys: IdVec<StepId, StepKey>,
}

/// Builds what `plan` needs, taking what fits from `cache`. On failure the textures already
/// taken go back.
pub(crate) fn realise(
    gpu: &Gpu,
    cache: &GpuCache,
    graph: &Graph,
    shaders: &PipelineShaders,
    plan: &Plan,
    geometry: &SceneGeometry<'_>,
) -> Result<Realised, GpuError> {
    check_sizes(gpu, graph, plan)?;
    let objects = gpu.scoped("uploading the objects' transforms", || {
        Objects::new(gpu, geometry)
    })??;
    crate::support::check_plan(gpu, graph, plan)?;
    let mut inner = cache.lock();
    let generation = inner.begin_plan();
    let (textures, content) = lease_textures(gpu, &mut inner, graph, plan, generation)?;
    let views: IdVec<PhysicalId, TextureViews> = textures.iter().map(|t| t.views.clone()).collect();
    let prepared = (|| {
        let (scene_key, scene) = inner.scene(gpu, geometry)?;
        let bvh = OnceLock::new();
        let triangles = objects.triangle_count(&scene);
        // A masked material makes the depth-only passes run a fragment stage (which cuts it
        // out); without one they stay vertex-only, which on lavapipe is a third of the cost.
        let masked = geometry.materials.iter().any(|m| m.alpha_cutoff.is_some());
        let context = StepsContext {
            gpu,
            graph,
            shaders,
            plan,
            views: &views,
        };
        let steps = prepare_steps(&context, &mut inner, (scene_key, &bvh, triangles, masked))?;
        Ok::<_, GpuError>((scene, bvh.into_inner(), steps))
    })();
    let (scene, bvh, (steps, uniforms, keys)) = match prepared {
        Ok(parts) => parts,
        Err(e) => {
            give_back(&mut inner, textures, content, generation);
            return Err(e);
        }
    };
    drop(inner);
    cache.trim();
    Ok(Realised {
        generation,
        textures,
        content,
        views,
        scene,
        objects,
        bvh,
        steps,
        uniforms,
        keys,
    })
}

/// Returns leased textures (and what they hold) to the pool.
fn give_back(
    inner: &mut Inner,
    textures: IdVec<PhysicalId, Leased>,
    content: IdVec<PhysicalId, Option<u64>>,
    generation: u64,
) {
    for (t, c) in textures.into_iter().zip(content) {
        inner.textures.give(t, c, generation);
    }
}

/// The leased textures by physical texture, and what each holds (`None`: unknown).
type Leases = (IdVec<PhysicalId, Leased>, IdVec<PhysicalId, Option<u64>>);

/// Each physical texture of the plan, from the pool where one fits (with what it holds, if the
/// cache carries contents) or newly allocated. On failure the textures taken go back.
fn lease_textures(
    gpu: &Gpu,
    inner: &mut Inner,
    graph: &Graph,
    plan: &Plan,
    generation: u64,
) -> Result<Leases, GpuError> {
    let carry = inner.carry_contents;
    let mut textures: IdVec<PhysicalId, Leased> = IdVec::with_capacity(plan.physical.len());
    let mut content = IdVec::with_capacity(plan.physical.len());
    for p in &plan.physical {
        let names: Vec<&str> = p
            .residents
            .iter()
            .map(|&r| graph.resources[r].name.as_str())
            .collect();
        let names = names.join(", ");
        let key = (p.desc, formats::texture_usage(p.usage));
        if let Some((leased, held)) = inner.textures.take(&key, &names) {
            inner.stats.textures_reused += 1;
            content.push(if carry { held } else { None });
            textures.push(Leased { names, ..leased });
            continue;
        }
        let allocated = allocate_texture(gpu, &p.desc, key.1, &names).and_then(|texture| {
            inner.stats.textures_created += 1;
            let views = gpu.scoped("creating the plan's texture views", || {
                TextureViews::new(&texture, p.desc.layers)
            })?;
            Ok((texture, views))
        });
        match allocated {
            Ok((texture, views)) => {
                content.push(None);
                textures.push(Leased {
                    key,
                    texture,
                    views,
                    names,
                });
            }
            Err(e) => {
                give_back(inner, textures, content, generation);
                return Err(e);
            }
        }
    }
    Ok((textures, content))
}

/// What every step of a plan is prepared from.
struct StepsContext<'a> {
    gpu: &'a Gpu,
    graph: &'a Graph,
    shaders: &'a PipelineShaders,
    plan: &'a Plan,
    views: &'a IdVec<PhysicalId, TextureViews>,
}

/// Each step's prepared pass, uniform slots and change key.
type PreparedSteps = (
    IdVec<StepId, Prepared>,
    IdVec<StepId, Vec<UniformSlot>>,
    IdVec<StepId, StepKey>,
);

fn prepare_steps(
    cx: &StepsContext,
    inner: &mut Inner,
    (scene_key, bvh, triangles, masked): (u64, &OnceLock<SceneBvh>, usize, bool),
) -> Result<PreparedSteps, GpuError> {
    let (gpu, graph, plan) = (cx.gpu, cx.graph, cx.plan);
    let mut steps = IdVec::new();
    let mut uniforms = IdVec::new();
    let mut keys = IdVec::new();
    for (i, step) in plan.steps.enumerate() {
        let always = plan.dependencies.get(i).is_some_and(|d| d.always());
        let track = |resource, physical: PhysicalId, discard: bool| Output {
            resource,
            physical,
            tracked: !discard && plan.physical[physical].residents.len() == 1,
        };
        match step {
            PlannedStep::Clear {
                resource, physical, ..
            } => {
                let mut h = std::collections::hash_map::DefaultHasher::new();
                ("clear", plan.physical[*physical].desc).hash(&mut h);
                steps.push(Prepared::Clear);
                uniforms.push(Vec::new());
                keys.push(StepKey {
                    fixed: h.finish(),
                    reads: Vec::new(),
                    outputs: vec![track(*resource, *physical, false)],
                    geometry: GeometryUse::default(),
                    always,
                });
            }
            PlannedStep::Pass {
                pass,
                targets,
                depth,
                ..
            } => {
                let name = &graph.passes[*pass].name;
                if graph.passes[*pass].kind.is_host() {
                    let (host, key, slots) = prepare_host_step(gpu, graph, plan, step, always)?;
                    keys.push(key);
                    uniforms.push(slots);
                    steps.push(Prepared::Host(Box::new(host)));
                    continue;
                }
                let Some(shader) = &cx.shaders.by_pass[*pass] else {
                    return Err(GpuError::Input(format!("pass `{name}` has no shader")));
                };
                let p = gpu.scoped(&format!("creating pass `{name}`"), || {
                    prepare_pass(
                        gpu,
                        inner,
                        graph,
                        plan,
                        step,
                        shader,
                        cx.views,
                        (scene_key, bvh, triangles, masked),
                    )
                })??;
                keys.push(StepKey {
                    fixed: p.fixed,
                    reads: p.reads,
                    outputs: targets
                        .iter()
                        .chain(depth.iter())
                        .map(|t| track(t.resource, t.physical, t.discard))
                        .collect(),
                    geometry: p.geometry,
                    always,
                });
                steps.push(p.prepared);
                uniforms.push(p.slots);
            }
        }
    }
    Ok((steps, uniforms, keys))
}

/// A host step, its change-tracking key and the uniform slot of its settings.
fn prepare_host_step(
    gpu: &Gpu,
    graph: &Graph,
    plan: &Plan,
    step: &PlannedStep,
    always: bool,
) -> Result<(crate::host::HostStep, StepKey, Vec<UniformSlot>), GpuError> {
    let host = crate::host::prepare_host(graph, plan, step)?;
    let outputs = match step {
        PlannedStep::Pass { targets, .. } => targets
            .iter()
            .map(|t| Output {
                resource: t.resource,
                physical: t.physical,
                tracked: !t.discard && plan.physical[t.physical].residents.len() == 1,
            })
            .collect(),
        PlannedStep::Clear { .. } => Vec::new(),
    };
    let key = StepKey {
        fixed: host_fixed(&host),
        reads: host_reads(step),
        outputs,
        geometry: GeometryUse::default(),
        always,
    };
    let slots = crate::host::host_slots(gpu, graph, &host);
    Ok((host, key, slots))
}

/// The textures a host step reads, as its bindings name them (after fallbacks).
fn host_reads(step: &PlannedStep) -> Vec<bounce_graph::ResourceId> {
    let PlannedStep::Pass { bindings, .. } = step else {
        return Vec::new();
    };
    bindings
        .iter()
        .filter_map(|b| match b.resource {
            bounce_graph::plan::BoundResource::Texture {
                resource,
                written: false,
                ..
            } => Some(resource),
            _ => None,
        })
        .collect()
}

/// What a host step's outputs depend on besides its inputs and settings.
fn host_fixed(host: &crate::host::HostStep) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    ("host", &host.kernel_name, &host.settings, host.output.0).hash(&mut h);
    for (binding, physical, ..) in &host.inputs {
        (binding, physical).hash(&mut h);
    }
    h.finish()
}

/// The resolution of each light's maps: the targets of its light-view raster passes, keyed like
/// the Light blocks (`None` for passes outside templates).
///
/// A light's depth-only map may have a size of its own: a pass with colour targets (a light map
/// whose `texel_scale`, `texel_area` and `resolution` the shaders read for radiometry) wins over
/// a depth-only one (a shadow map, which shaders measure with `textureDimensions`). Without a
/// colour light map (disabled, or a pipeline that has none) the depth map's size is used, which
/// nothing reads for radiometry.
pub(crate) fn light_resolutions(graph: &Graph, plan: &Plan) -> BTreeMap<Option<usize>, (u32, u32)> {
    let mut out = BTreeMap::new();
    let mut from_colour = std::collections::BTreeSet::new();
    for step in &plan.steps {
        let PlannedStep::Pass {
            pass,
            targets,
            depth,
            ..
        } = step
        else {
            continue;
        };
        let node = &graph.passes[*pass];
        if !matches!(
            node.kind,
            PassKind::Raster {
                view: RasterView::Light(_),
                ..
            }
        ) {
            continue;
        }
        let size = depth
            .or_else(|| targets.first().copied())
            .and_then(|t| plan.texture(t.resource))
            .map(|t| (t.desc.width, t.desc.height));
        let Some(size) = size else { continue };
        if !targets.is_empty() {
            if from_colour.insert(node.light) {
                out.insert(node.light, size);
            }
        } else {
            out.entry(node.light).or_insert(size);
        }
    }
    out
}
