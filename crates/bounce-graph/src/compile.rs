//! The compiler: the phases in order, from a resolved graph and a frame's inputs to a [`Plan`].
//!
//! Pure: the same graph and options give the same plan.

use crate::conditions::{Features, enabled_passes};
use crate::cull::{Step, cull};
use crate::depends::{persistent_textures, step_dependencies};
use crate::graph::{Graph, ResourceId, ResourceKind};
use crate::handles::IdVec;
use crate::lifetime::lifetimes;
use crate::order::order;
use crate::plan::{Plan, PlanParts};
use crate::pool::{TextureDesc, assign_with};
use crate::{GraphError, ParamValues, Size};

/// What one frame asks of the pipeline.
#[derive(Debug, Clone)]
pub struct CompileOptions {
    /// The view to produce; `None` is the pipeline's first view.
    pub view: Option<String>,
    pub params: ParamValues,
    pub features: Features,
    pub output_size: (u32, u32),
    /// Reuse textures whose lifetimes do not overlap (off to measure what pooling saves).
    pub pooling: bool,
    /// Keep every texture alive to the end of the frame, unshared, so all can be read back
    /// (tests that scan every resource).
    pub keep_all: bool,
    /// Plan for change-driven execution: a pass may be skipped and its outputs reused next frame,
    /// so only transient textures are pooled (see [`crate::depends`]). Off: pool every texture
    /// whose lifetime allows it, for an executor that runs every step every frame.
    pub change_driven: bool,
}

impl CompileOptions {
    pub fn new(graph: &Graph, output_size: (u32, u32)) -> Self {
        CompileOptions {
            view: None,
            params: ParamValues::defaults(&graph.loaded.pipeline.parameters),
            features: Features::new(),
            output_size,
            pooling: true,
            keep_all: false,
            change_driven: true,
        }
    }
}

// Whole: the compiler's phases in order, each a call; the rest passes results between them.
pub fn compile(graph: &Graph, options: &CompileOptions) -> Result<Plan, GraphError> {
    let views = &graph.loaded.pipeline.views;
    let view_name = match &options.view {
        Some(v) => v.clone(),
        None => graph.default_view().unwrap_or_default().to_owned(),
    };
    let view = graph
        .view(&view_name)
        .ok_or_else(|| GraphError::UnknownView {
            location: graph.loaded.source.location(None),
            view: view_name.clone(),
            known: views.keys().map(str::to_owned).collect(),
        })?;
    let view_resource =
        graph
            .resource_id(&view.resource)
            .ok_or_else(|| GraphError::UnknownView {
                location: graph.loaded.source.location(None),
                view: view_name.clone(),
                known: views.keys().map(str::to_owned).collect(),
            })?;

    // The graph's lights are the scene's: their kinds are features whatever the caller passed.
    let mut features = options.features.clone();
    features.extend(graph.lights.iter().map(|l| l.kind.feature().to_owned()));
    let enabled = enabled_passes(graph, &options.params, &features);
    let culled = cull(graph, &enabled, &view_name, view_resource)?;
    let ordered = order(graph, &culled.steps, &culled.alias, view_resource)?;
    let descs = texture_descs(graph, options)?;
    let mut exported = vec![graph.output, view_resource];
    // A side-effect pass runs for what it leaves behind, which no pass of the frame reads: its
    // outputs outlive the frame, so pooling never hands their textures to a later pass.
    for step in &culled.steps {
        if let Step::Pass(p) = *step
            && graph.passes[p].side_effect
        {
            exported.extend(graph.passes[p].all_writes());
        }
    }
    if options.keep_all {
        exported.extend(graph.resources.ids());
    }
    let history = history_pairs(graph, &culled.steps, &culled.alias);
    for &(base, hist) in &history {
        exported.extend([base, hist]);
    }
    let lifetimes = lifetimes(graph, &ordered, &culled.alias, view_resource, &exported);
    let requests: IdVec<_, _> = descs
        .iter()
        .zip(&lifetimes)
        .map(|(d, l)| d.zip(*l))
        .collect();
    let dependencies = step_dependencies(graph, &ordered, &culled.alias, view_resource);
    let exported_aliased: Vec<_> = exported.iter().map(|&r| culled.alias[r]).collect();
    let mut persistent = if options.change_driven {
        persistent_textures(graph, &ordered, &dependencies, &exported_aliased)
    } else {
        IdVec::filled(false, graph.resources.len())
    };
    // A history and its texture hold what the next frame reads: never shared, in any plan.
    for &(base, hist) in &history {
        persistent[base] = true;
        persistent[hist] = true;
    }
    let (assignment, physical) =
        assign_with(&requests, options.pooling && !options.keep_all, &persistent);

    Ok(PlanParts {
        graph,
        view: view_name,
        view_mode: view.mode,
        view_resource,
        output_size: options.output_size,
        ordered,
        reasons: culled.reasons,
        alias: culled.alias,
        descs,
        lifetimes,
        assignment,
        physical,
        exported,
        change_driven: options.change_driven,
        dependencies,
        persistent,
        history,
    }
    .build())
}

/// `(texture, its history)` for each `NAME@last_frame` a step of the frame reads; the texture
/// is the one its readers get (after fallbacks).
fn history_pairs(
    graph: &Graph,
    steps: &[Step],
    alias: &crate::handles::IdVec<crate::ResourceId, crate::ResourceId>,
) -> Vec<(crate::ResourceId, crate::ResourceId)> {
    let mut pairs = Vec::new();
    for step in steps {
        let Step::Pass(p) = *step else { continue };
        for &r in &graph.passes[p].reads {
            if let Some(base) = graph.resources[r].history_of {
                let pair = (alias[base], r);
                if !pairs.contains(&pair) {
                    pairs.push(pair);
                }
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

/// The concrete descriptor of every texture for this output size and these parameters.
pub fn texture_descs(
    graph: &Graph,
    options: &CompileOptions,
) -> Result<IdVec<ResourceId, Option<TextureDesc>>, GraphError> {
    let (ow, oh) = options.output_size;
    graph
        .resources
        .iter()
        .map(|r| {
            let ResourceKind::Texture {
                format, size, cube, ..
            } = &r.kind
            else {
                return Ok(None);
            };
            let (width, height) = match size {
                Size::Output(f) => (scaled(ow, *f), scaled(oh, *f)),
                Size::Absolute(w, h) => (*w, *h),
                Size::Param(p) => {
                    let side = options.params.int(p).unwrap_or(0);
                    let side = u32::try_from(side)
                        .ok()
                        .filter(|s| *s >= 1)
                        .ok_or_else(|| GraphError::BadResource {
                            location: graph.locate_resource(&r.name),
                            resource: r.name.clone(),
                            problem: format!("its size `{p}` = {side} is not a positive size"),
                        })?;
                    (side, side)
                }
                Size::OutputDiv(p) => {
                    let divisor = options.params.int(p).unwrap_or(0);
                    let divisor =
                        u32::try_from(divisor)
                            .ok()
                            .filter(|d| *d >= 1)
                            .ok_or_else(|| GraphError::BadResource {
                                location: graph.locate_resource(&r.name),
                                resource: r.name.clone(),
                                problem: format!(
                                    "its size divisor `{p}` = {divisor} is not at least 1"
                                ),
                            })?;
                    (ow.div_ceil(divisor).max(1), oh.div_ceil(divisor).max(1))
                }
            };
            if *cube && width != height {
                return Err(GraphError::BadResource {
                    location: graph.locate_resource(&r.name),
                    resource: r.name.clone(),
                    problem: format!("is a cube, so it must be square, but it is {width}x{height}"),
                });
            }
            Ok(Some(TextureDesc {
                format: *format,
                width,
                height,
                layers: if *cube { 6 } else { 1 },
            }))
        })
        .collect()
}

fn scaled(extent: u32, factor: f64) -> u32 {
    ((f64::from(extent) * factor).round() as u32).max(1)
}
