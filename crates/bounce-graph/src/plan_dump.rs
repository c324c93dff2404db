//! The plan's text dump: what `bounce plan` prints, stable so that it can be snapshot-tested.

use crate::graph::{Graph, PassId, PassKind, ResourceId};
use crate::handles::{PhysicalId, StepId};
use crate::plan::{
    BoundResource, Plan, PlannedBinding, PlannedDispatch, PlannedStep, Target, format_bytes,
};
use std::fmt::Write;

impl Plan {
    /// A stable, human-readable dump (what `bounce plan` prints; snapshot-tested).
    pub fn dump(&self, graph: &Graph) -> String {
        let mut out = String::new();
        self.dump_header(graph, &mut out);
        let _ = writeln!(out, "\norder:");
        for (i, step) in self.steps.enumerate() {
            match step {
                PlannedStep::Pass {
                    pass,
                    targets,
                    depth,
                    bindings,
                    dispatch,
                } => {
                    let pass_step = PassStep {
                        pass: *pass,
                        targets,
                        depth: depth.as_ref(),
                        bindings,
                        dispatch: dispatch.as_ref(),
                    };
                    self.dump_pass_step(graph, i, &pass_step, &mut out);
                }
                PlannedStep::Clear {
                    resource,
                    physical,
                    instead_of,
                } => dump_clear_step(graph, i, *resource, *physical, *instead_of, &mut out),
            }
        }
        self.dump_culled(graph, &mut out);
        self.dump_textures(graph, &mut out);
        self.dump_history(graph, &mut out);
        self.dump_physical(graph, &mut out);
        self.dump_memory(&mut out);
        out
    }

    /// The first lines: the pipeline, the view, the size, and the lights where templates expand.
    fn dump_header(&self, graph: &Graph, out: &mut String) {
        let (w, h) = self.output_size;
        let _ = writeln!(
            out,
            "plan of {} for view `{}` ({:?}) at {w}x{h}",
            graph.loaded.source.path.display(),
            self.view,
            self.view_mode
        );
        if graph.loaded.pipeline.templates.is_empty() {
            return;
        }
        let lights: Vec<String> = graph
            .lights
            .iter()
            .map(|l| graph.describe_light(l))
            .collect();
        let lights = if lights.is_empty() {
            "(none)".to_owned()
        } else {
            lights.join(", ")
        };
        let _ = writeln!(out, "lights: {lights}");
    }

    /// One pass of the order: its shader, provenance, targets, bindings, dispatch and dependencies.
    fn dump_pass_step(&self, graph: &Graph, i: StepId, step: &PassStep, out: &mut String) {
        let p = &graph.passes[step.pass];
        let shader = match &p.kind {
            PassKind::Host {
                once_settled: Some(param),
                ..
            } => format!(
                "(on the CPU: reads its inputs back, uploads its output; while `{param}`, only \
                 once the view settles)"
            ),
            PassKind::Host { .. } => {
                "(on the CPU: reads its inputs back, uploads its output)".to_owned()
            }
            _ => p.shader.clone(),
        };
        let _ = writeln!(out, "  {i}. {} [{}] {shader}", p.name, p.kind.describe());
        let _ = writeln!(out, "       from: {}", graph.pass_provenance(step.pass));
        // A host pass's output is uploaded whole, as a storage write is written whole.
        let is_compute = matches!(p.kind, PassKind::Compute { .. } | PassKind::Host { .. });
        for t in step.targets {
            let _ = writeln!(out, "       writes {}", target_text(graph, t, is_compute));
        }
        if let Some(d) = step.depth {
            let _ = writeln!(out, "       depth  {}", target_text(graph, d, is_compute));
        }
        for b in step.bindings {
            let _ = writeln!(
                out,
                "       bind   {} = {}",
                b.variable,
                binding_text(graph, b)
            );
        }
        if let Some(dispatch) = step.dispatch {
            let _ = writeln!(out, "       {}", dispatch_text(dispatch));
        }
        if let Some(d) = self.dependencies.get(i) {
            let _ = writeln!(out, "       {}", crate::depends::describe(graph, d));
            let _ = writeln!(
                out,
                "       {}",
                crate::depends::describe_signature(graph, &d.signature)
            );
        }
    }

    /// The passes culled from the frame and the templates absent from it, with why.
    fn dump_culled(&self, graph: &Graph, out: &mut String) {
        let _ = writeln!(out, "\nculled:");
        if self.culled.is_empty() && graph.absent.is_empty() {
            let _ = writeln!(out, "  (none)");
        }
        for (pass, reason) in &self.culled {
            let _ = writeln!(out, "  {}: {reason}", graph.passes[*pass].name);
        }
        for t in &graph.absent {
            let _ = writeln!(out, "  {}", t.describe());
        }
    }

    /// Each logical texture with its format, size, lifetime and physical texture.
    fn dump_textures(&self, graph: &Graph, out: &mut String) {
        let _ = writeln!(
            out,
            "\ntextures (lifetime in steps; `end` = read after the frame{}):",
            if self.change_driven {
                "; persistent = kept across frames, never shared"
            } else {
                ""
            }
        );
        for t in &self.textures {
            let last = if t.lifetime.last == self.steps.end() {
                "end".to_owned()
            } else {
                t.lifetime.last.to_string()
            };
            let _ = writeln!(
                out,
                "  {:<20} {:?} {}x{}  {}..{last}  -> t{}{}",
                resource_name(graph, t.resource),
                t.desc.format,
                t.desc.width,
                t.desc.height,
                t.lifetime.first,
                t.physical,
                if t.persistent { "  persistent" } else { "" }
            );
        }
    }

    /// The history copies made after each frame, if any.
    fn dump_history(&self, graph: &Graph, out: &mut String) {
        if self.history.is_empty() {
            return;
        }
        let _ = writeln!(out, "\nhistory (copied after each frame that writes it):");
        for h in &self.history {
            let _ = writeln!(
                out,
                "  {} -> {} (t{} -> t{})",
                resource_name(graph, h.source),
                resource_name(graph, h.history),
                h.from,
                h.to
            );
        }
    }

    /// The physical textures and the logical textures that share each.
    fn dump_physical(&self, graph: &Graph, out: &mut String) {
        let _ = writeln!(out, "\nphysical textures:");
        for (i, p) in self.physical.enumerate() {
            let residents: Vec<&str> = p
                .residents
                .iter()
                .map(|&r| resource_name(graph, r))
                .collect();
            let _ = writeln!(
                out,
                "  t{i} {:?} {}x{} {}: {}",
                p.desc.format,
                p.desc.width,
                p.desc.height,
                format_bytes(p.desc.bytes()),
                residents.join(", ")
            );
        }
    }

    /// The last line: memory with and without pooling.
    fn dump_memory(&self, out: &mut String) {
        let (pooled, unpooled) = (self.bytes_pooled(), self.bytes_unpooled());
        let saved = if unpooled > 0 {
            100.0 * (unpooled - pooled) as f64 / unpooled as f64
        } else {
            0.0
        };
        let _ = writeln!(
            out,
            "\nmemory: {} with pooling, {} without ({saved:.0}% saved{})",
            format_bytes(pooled),
            format_bytes(unpooled),
            if self.change_driven {
                "; persistent textures are not pooled"
            } else {
                ""
            }
        );
    }
}

/// The parts of a `PlannedStep::Pass`, borrowed for the dump.
struct PassStep<'a> {
    pass: PassId,
    targets: &'a [Target],
    depth: Option<&'a Target>,
    bindings: &'a [PlannedBinding],
    dispatch: Option<&'a PlannedDispatch>,
}

fn resource_name(graph: &Graph, r: ResourceId) -> &str {
    graph.resources[r].name.as_str()
}

/// A target with its physical texture and load/store operations (`storage` for compute passes).
fn target_text(graph: &Graph, t: &Target, is_compute: bool) -> String {
    let ops = match (t.clear, t.discard) {
        _ if is_compute => "storage",
        (true, true) => "clear, discard",
        (true, false) => "clear, store",
        (false, true) => "load, discard",
        (false, false) => "load, store",
    };
    format!(
        "{} -> t{} ({ops})",
        resource_name(graph, t.resource),
        t.physical
    )
}

/// What a binding is bound to.
fn binding_text(graph: &Graph, b: &PlannedBinding) -> String {
    match b.resource {
        BoundResource::Texture {
            resource,
            physical,
            written,
        } => format!(
            "{} {} (t{physical})",
            if written { "storage" } else { "texture" },
            resource_name(graph, resource)
        ),
        BoundResource::Uniform(r) => format!("uniform {}", resource_name(graph, r)),
        BoundResource::Builtin(b) => format!("builtin {b:?}"),
        BoundResource::Sampler(f) => format!("sampler {f:?}"),
        BoundResource::SceneBvh => "the scene's BVH".to_owned(),
    }
}

fn dispatch_text(dispatch: &PlannedDispatch) -> String {
    match dispatch {
        PlannedDispatch::Texels(x, y, layers) => {
            let faces = if *layers > 1 {
                format!(", {layers} layers")
            } else {
                String::new()
            };
            format!("dispatch one invocation per texel of {x}x{y}{faces}")
        }
        PlannedDispatch::Workgroups(x, y, z) => format!("dispatch {x}x{y}x{z} workgroups"),
    }
}

/// A clear step: the texture cleared and why (a culled pass's fallback, or the resource's own reason).
fn dump_clear_step(
    graph: &Graph,
    i: StepId,
    resource: ResourceId,
    physical: PhysicalId,
    instead_of: Option<PassId>,
    out: &mut String,
) {
    let why = match instead_of {
        Some(p) => format!("fallback of `{}`", graph.passes[p].name),
        None => graph.resources[resource]
            .cleared
            .clone()
            .unwrap_or_default(),
    };
    let _ = writeln!(
        out,
        "  {i}. clear {} -> t{physical} ({why})",
        resource_name(graph, resource)
    );
}
