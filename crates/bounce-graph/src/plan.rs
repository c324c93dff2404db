//! Phase 8: the compiled plan — what a frame runs, in order, on which physical textures.

use crate::cull::Step;
use crate::depends::StepDependencies;
use crate::graph::{
    BindTarget, Binding, Graph, PassId, PassKind, PassNode, ResolvedDispatch, ResourceId,
    ResourceKind,
};
use crate::handles::{IdVec, PhysicalId, StepId};
use crate::lifetime::Lifetime;
use crate::pool::TextureDesc;
use crate::{Builtin, Filter, ViewMode};

#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub view: String,
    pub view_mode: ViewMode,
    /// The texture the view shows (after fallbacks forwarded it).
    pub view_resource: ResourceId,
    pub output: ResourceId,
    pub output_size: (u32, u32),
    pub steps: IdVec<StepId, PlannedStep>,
    /// Passes that do not run, with the reason, in declaration order.
    pub culled: Vec<(PassId, String)>,
    pub textures: Vec<PlannedTexture>,
    pub physical: IdVec<PhysicalId, PhysicalTexture>,
    /// `alias[r]`: the resource a reader of `r` gets.
    pub alias: IdVec<ResourceId, ResourceId>,
    /// Planned for change-driven execution: persistent textures are not pooled, so the executor
    /// may skip a step whose dependencies did not change ([`crate::depends`]).
    pub change_driven: bool,
    /// What each step depends on, aligned with `steps`.
    pub dependencies: IdVec<StepId, StepDependencies>,
    /// The textures whose previous frame is read (`NAME@last_frame`): after a frame that wrote
    /// one, the executor copies it into its history.
    pub history: Vec<HistoryCopy>,
}

/// A texture and the history texture it is copied into at the end of a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HistoryCopy {
    pub source: ResourceId,
    pub history: ResourceId,
    /// Their physical textures, each its own.
    pub from: PhysicalId,
    pub to: PhysicalId,
}

#[derive(Debug, Clone, PartialEq)]
pub enum PlannedStep {
    Pass {
        pass: PassId,
        /// Colour targets in location order, then storage targets for compute.
        targets: Vec<Target>,
        depth: Option<Target>,
        bindings: Vec<PlannedBinding>,
        /// For compute: the texture whose texels set the invocation count, or fixed workgroups.
        dispatch: Option<PlannedDispatch>,
    },
    Clear {
        resource: ResourceId,
        physical: PhysicalId,
        /// The disabled pass it stands in for; `None` for a texture no pass writes.
        instead_of: Option<PassId>,
    },
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlannedDispatch {
    /// One invocation per texel of this extent and layer (6 for a cube). A pass that writes a
    /// cube through a 2D storage binding is dispatched once per face over one layer instead.
    Texels(u32, u32, u32),
    Workgroups(u32, u32, u32),
}

/// A texture a pass writes, and what to do with its old and new contents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    pub resource: ResourceId,
    pub physical: PhysicalId,
    /// The first write of the frame: clear (raster) rather than load.
    pub clear: bool,
    /// Nothing reads it later and it is not exported: its contents may be discarded.
    pub discard: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct PlannedBinding {
    pub variable: String,
    pub resource: BoundResource,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BoundResource {
    Texture {
        resource: ResourceId,
        physical: PhysicalId,
        /// Whether this pass writes it (a storage binding) or reads it.
        written: bool,
    },
    Uniform(ResourceId),
    Builtin(Builtin),
    Sampler(Filter),
    /// The scene's BVH.
    SceneBvh,
}

#[derive(Debug, Clone, PartialEq)]
pub struct PlannedTexture {
    pub resource: ResourceId,
    pub desc: TextureDesc,
    pub lifetime: Lifetime,
    pub physical: PhysicalId,
    /// Its contents must survive to the next frame: it has a physical texture of its own.
    pub persistent: bool,
}

/// How a physical texture is used over the frame: the GPU crate turns this into usage flags.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Usage {
    pub render_target: bool,
    pub storage_write: bool,
    /// Written from the CPU (a host pass's output is uploaded).
    pub host_write: bool,
    pub read: bool,
    pub cleared: bool,
    /// Outlives the frame: copied out for display, files, or tests.
    pub exported: bool,
    /// A history (`NAME@last_frame`): `NAME` is copied into it after the frame.
    pub history: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct PhysicalTexture {
    pub desc: TextureDesc,
    pub usage: Usage,
    /// The logical textures that live in it, in order of first use.
    pub residents: Vec<ResourceId>,
}

impl Plan {
    /// Saturating, like [`TextureDesc::bytes`].
    pub fn bytes_pooled(&self) -> u64 {
        self.physical
            .iter()
            .fold(0, |sum, p| sum.saturating_add(p.desc.bytes()))
    }

    pub fn bytes_unpooled(&self) -> u64 {
        self.textures
            .iter()
            .fold(0, |sum, t| sum.saturating_add(t.desc.bytes()))
    }

    /// The physical texture holding `resource` as readers see it, if it is part of this frame.
    pub fn physical_of(&self, resource: ResourceId) -> Option<PhysicalId> {
        let r = self.alias.get(resource).copied()?;
        self.textures
            .iter()
            .find(|t| t.resource == r)
            .map(|t| t.physical)
    }

    pub fn texture(&self, resource: ResourceId) -> Option<&PlannedTexture> {
        let r = self.alias.get(resource).copied()?;
        self.textures.iter().find(|t| t.resource == r)
    }

    /// The passes that run, in order.
    pub fn pass_names<'g>(&self, graph: &'g Graph) -> Vec<&'g str> {
        self.steps
            .iter()
            .filter_map(|s| match s {
                PlannedStep::Pass { pass, .. } => Some(graph.passes[*pass].name.as_str()),
                PlannedStep::Clear { .. } => None,
            })
            .collect()
    }
}

pub fn format_bytes(bytes: u64) -> String {
    const MIB: f64 = 1024.0 * 1024.0;
    if bytes as f64 >= MIB / 10.0 {
        format!("{:.2} MiB", bytes as f64 / MIB)
    } else {
        format!("{:.1} KiB", bytes as f64 / 1024.0)
    }
}

/// Builds the plan from the ordered steps, lifetimes and physical assignment.
pub(crate) struct PlanParts<'a> {
    pub graph: &'a Graph,
    pub view: String,
    pub view_mode: ViewMode,
    pub view_resource: ResourceId,
    pub output_size: (u32, u32),
    pub ordered: IdVec<StepId, Step>,
    pub reasons: IdVec<PassId, Option<String>>,
    pub alias: IdVec<ResourceId, ResourceId>,
    pub descs: IdVec<ResourceId, Option<TextureDesc>>,
    pub lifetimes: IdVec<ResourceId, Option<Lifetime>>,
    pub assignment: IdVec<ResourceId, Option<PhysicalId>>,
    pub physical: IdVec<PhysicalId, TextureDesc>,
    pub exported: Vec<ResourceId>,
    pub change_driven: bool,
    pub dependencies: IdVec<StepId, StepDependencies>,
    pub persistent: IdVec<ResourceId, bool>,
    /// `(texture, history)` pairs, from the compiler.
    pub history: Vec<(ResourceId, ResourceId)>,
}

impl PlanParts<'_> {
    pub fn build(self) -> Plan {
        let graph = self.graph;
        let alias = &self.alias;
        let exported: Vec<ResourceId> = self.exported.iter().map(|&r| alias[r]).collect();
        let mut usage: IdVec<PhysicalId, Usage> =
            IdVec::filled(Usage::default(), self.physical.len());
        let mut steps: IdVec<StepId, PlannedStep> = IdVec::with_capacity(self.ordered.len());
        for (i, step) in self.ordered.enumerate() {
            match *step {
                Step::Clear {
                    resource,
                    instead_of,
                } => {
                    usage[self.phys(resource)].cleared = true;
                    steps.push(PlannedStep::Clear {
                        resource,
                        physical: self.phys(resource),
                        instead_of,
                    });
                }
                Step::Pass(p) => {
                    steps.push(self.pass_step(p, i, &exported, &mut usage));
                }
            }
        }
        for &r in &exported {
            if let Some(p) = self.assignment[r] {
                usage[p].exported = true;
            }
        }
        let history = self.history_copies();
        for h in &history {
            usage[h.to].history = true;
        }
        let textures = self.textures();
        let physical = self
            .physical
            .enumerate()
            .map(|(i, &desc)| PhysicalTexture {
                desc,
                usage: usage[i],
                residents: textures
                    .iter()
                    .filter(|t| t.physical == i)
                    .map(|t| t.resource)
                    .collect(),
            })
            .collect();
        let culled = self
            .reasons
            .enumerate()
            .filter_map(|(p, r)| r.clone().map(|r| (p, r)))
            .collect();
        Plan {
            view: self.view,
            view_mode: self.view_mode,
            view_resource: alias[self.view_resource],
            output: graph.output,
            output_size: self.output_size,
            steps,
            culled,
            textures,
            physical,
            alias: self.alias,
            change_driven: self.change_driven,
            dependencies: self.dependencies,
            history,
        }
    }

    /// The physical texture of a resource (through its alias).
    fn phys(&self, r: ResourceId) -> PhysicalId {
        self.assignment[self.alias[r]].unwrap_or(PhysicalId::new(0))
    }

    /// A texture written at `step`: cleared by its first write, discarded after its last read
    /// unless exported.
    fn target(&self, r: ResourceId, step: StepId, exported: &[ResourceId]) -> Target {
        let lifetime = self.lifetimes[self.alias[r]];
        Target {
            resource: r,
            physical: self.phys(r),
            clear: lifetime.is_some_and(|l| l.first == step),
            discard: lifetime.is_some_and(|l| l.last == step) && !exported.contains(&r),
        }
    }

    /// A pass's step: its targets, depth, bindings and dispatch, noting how it uses each
    /// physical texture in `usage`.
    fn pass_step(
        &self,
        p: PassId,
        i: StepId,
        exported: &[ResourceId],
        usage: &mut IdVec<PhysicalId, Usage>,
    ) -> PlannedStep {
        let pass = &self.graph.passes[p];
        let is_compute = matches!(pass.kind, PassKind::Compute { .. });
        let is_host = pass.kind.is_host();
        let targets: Vec<Target> = pass
            .writes
            .iter()
            .map(|&r| self.target(r, i, exported))
            .collect();
        for t in &targets {
            let u = &mut usage[t.physical];
            if is_host {
                u.host_write = true;
            } else if is_compute {
                u.storage_write = true;
            } else {
                u.render_target = true;
            }
        }
        let depth = pass.depth.map(|d| self.target(d, i, exported));
        if let Some(d) = depth {
            usage[d.physical].render_target = true;
        }
        let bindings = pass
            .bindings
            .iter()
            .map(|b| self.binding(pass, b, usage))
            .collect();
        PlannedStep::Pass {
            pass: p,
            targets,
            depth,
            bindings,
            dispatch: self.dispatch(pass),
        }
    }

    /// What a binding of `pass` is bound to; a texture it reads is noted as read in `usage`.
    fn binding(
        &self,
        pass: &PassNode,
        b: &Binding,
        usage: &mut IdVec<PhysicalId, Usage>,
    ) -> PlannedBinding {
        let r = match b.target {
            BindTarget::View => self.alias[self.view_resource],
            BindTarget::Resource(r) => r,
        };
        let resource = match &self.graph.resources[r].kind {
            ResourceKind::Texture { .. } => {
                let written = pass.writes.contains(&r);
                let r = if written { r } else { self.alias[r] };
                if !written {
                    usage[self.phys(r)].read = true;
                }
                BoundResource::Texture {
                    resource: r,
                    physical: self.phys(r),
                    written,
                }
            }
            ResourceKind::Uniform { .. } => BoundResource::Uniform(r),
            ResourceKind::Builtin(b) => BoundResource::Builtin(*b),
            ResourceKind::Sampler(f) => BoundResource::Sampler(*f),
            ResourceKind::SceneBvh => BoundResource::SceneBvh,
        };
        PlannedBinding {
            variable: b.variable.clone(),
            resource,
        }
    }

    /// A compute pass's dispatch: per texel of a texture, or fixed workgroups.
    fn dispatch(&self, pass: &PassNode) -> Option<PlannedDispatch> {
        let PassKind::Compute { dispatch, .. } = &pass.kind else {
            return None;
        };
        Some(match dispatch {
            ResolvedDispatch::PerTexel(r) => {
                let d = self.descs[*r].or(self.descs[self.alias[*r]]);
                let (w, h, l) = d.map_or((1, 1, 1), |d| (d.width, d.height, d.layers));
                PlannedDispatch::Texels(w, h, l)
            }
            ResolvedDispatch::Workgroups(x, y, z) => PlannedDispatch::Workgroups(*x, *y, *z),
        })
    }

    /// The history copies of textures that have a physical texture, as has their history.
    fn history_copies(&self) -> Vec<HistoryCopy> {
        self.history
            .iter()
            .filter_map(|&(source, history)| {
                Some(HistoryCopy {
                    source,
                    history,
                    from: self.assignment[source]?,
                    to: self.assignment[history]?,
                })
            })
            .collect()
    }

    /// The textures with a lifetime and a physical texture, in order of first use.
    fn textures(&self) -> Vec<PlannedTexture> {
        let mut textures: Vec<PlannedTexture> = self
            .graph
            .resources
            .ids()
            .filter_map(|r| {
                Some(PlannedTexture {
                    resource: r,
                    desc: self.descs[r]?,
                    lifetime: self.lifetimes[r]?,
                    physical: self.assignment[r]?,
                    persistent: self.persistent.get(r).copied().unwrap_or(false),
                })
            })
            .collect();
        textures.sort_by_key(|t| (t.lifetime.first, t.resource));
        textures
    }
}
