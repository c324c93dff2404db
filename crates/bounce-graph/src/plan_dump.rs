//! The plan's text dump: what `bounce plan` prints, stable so that it can be snapshot-tested.

use crate::graph::{Graph, PassKind, ResourceId};
use crate::plan::{BoundResource, Plan, PlannedDispatch, PlannedStep, Target, format_bytes};
use std::fmt::Write;

impl Plan {
    /// A stable, human-readable dump (what `bounce plan` prints; snapshot-tested).
    pub fn dump(&self, graph: &Graph) -> String {
        let name = |r: ResourceId| graph.resources[r].name.as_str();
        let mut out = String::new();
        let (w, h) = self.output_size;
        let _ = writeln!(
            out,
            "plan of {} for view `{}` ({:?}) at {w}x{h}",
            graph.loaded.source.path.display(),
            self.view,
            self.view_mode
        );
        if !graph.loaded.pipeline.templates.is_empty() {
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
                    let p = &graph.passes[*pass];
                    let _ = writeln!(
                        out,
                        "  {i}. {} [{}] {}",
                        p.name,
                        p.kind.describe(),
                        p.shader
                    );
                    let _ = writeln!(out, "       from: {}", graph.pass_provenance(*pass));
                    let is_compute = matches!(p.kind, PassKind::Compute { .. });
                    let target_text = |t: &Target| {
                        let ops = match (t.clear, t.discard) {
                            _ if is_compute => "storage",
                            (true, true) => "clear, discard",
                            (true, false) => "clear, store",
                            (false, true) => "load, discard",
                            (false, false) => "load, store",
                        };
                        format!("{} -> t{} ({ops})", name(t.resource), t.physical)
                    };
                    for t in targets {
                        let _ = writeln!(out, "       writes {}", target_text(t));
                    }
                    if let Some(d) = depth {
                        let _ = writeln!(out, "       depth  {}", target_text(d));
                    }
                    for b in bindings {
                        let what = match b.resource {
                            BoundResource::Texture {
                                resource,
                                physical,
                                written,
                            } => format!(
                                "{} {} (t{physical})",
                                if written { "storage" } else { "texture" },
                                name(resource)
                            ),
                            BoundResource::Uniform(r) => format!("uniform {}", name(r)),
                            BoundResource::Builtin(b) => format!("builtin {b:?}"),
                            BoundResource::Sampler(f) => format!("sampler {f:?}"),
                            BoundResource::SceneBvh => "the scene's BVH".to_owned(),
                        };
                        let _ = writeln!(out, "       bind   {} = {what}", b.variable);
                    }
                    match dispatch {
                        Some(PlannedDispatch::Texels(x, y, layers)) => {
                            let faces = if *layers > 1 {
                                format!(", {layers} layers")
                            } else {
                                String::new()
                            };
                            let _ = writeln!(
                                out,
                                "       dispatch one invocation per texel of {x}x{y}{faces}"
                            );
                        }
                        Some(PlannedDispatch::Workgroups(x, y, z)) => {
                            let _ = writeln!(out, "       dispatch {x}x{y}x{z} workgroups");
                        }
                        None => {}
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
                PlannedStep::Clear {
                    resource,
                    physical,
                    instead_of,
                } => {
                    let why = match instead_of {
                        Some(p) => format!("fallback of `{}`", graph.passes[*p].name),
                        None => graph.resources[*resource]
                            .cleared
                            .clone()
                            .unwrap_or_default(),
                    };
                    let _ = writeln!(
                        out,
                        "  {i}. clear {} -> t{physical} ({why})",
                        name(*resource)
                    );
                }
            }
        }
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
                name(t.resource),
                t.desc.format,
                t.desc.width,
                t.desc.height,
                t.lifetime.first,
                t.physical,
                if t.persistent { "  persistent" } else { "" }
            );
        }
        if !self.history.is_empty() {
            let _ = writeln!(out, "\nhistory (copied after each frame that writes it):");
            for h in &self.history {
                let _ = writeln!(
                    out,
                    "  {} -> {} (t{} -> t{})",
                    name(h.source),
                    name(h.history),
                    h.from,
                    h.to
                );
            }
        }
        let _ = writeln!(out, "\nphysical textures:");
        for (i, p) in self.physical.enumerate() {
            let residents: Vec<&str> = p.residents.iter().map(|&r| name(r)).collect();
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
        out
    }
}
