//! Encoding one planned step into a command encoder: a clear, a render pass (per cube face for
//! a point light's maps) or a compute dispatch, with its timestamp queries.

use crate::allocate::TextureViews;
use crate::frame_facts::FrameFacts;
use crate::geometry::SceneBuffers;
use crate::objects::Objects;
use crate::partial::FaceRegion;
use crate::pipelines::{Prepared, VertexSlots};
use crate::step_geometry::FaceDraw;
use bounce_graph::graph::ResourceKind;
use bounce_graph::plan::{PlannedStep, Target};
use bounce_graph::{Graph, IdVec, PhysicalId};

/// What encoding needs of the renderer.
pub(crate) struct Encoding<'a> {
    pub graph: &'a Graph,
    pub views: &'a IdVec<PhysicalId, TextureViews>,
    pub scene: &'a SceneBuffers,
    pub objects: &'a Objects,
    /// What the frame's clock establishes, which selects each compute pass's variant.
    pub facts: FrameFacts,
}

/// What a step drew of the scene: the objects (instances), summed over faces, and the draw
/// calls they took (one per mesh material and run of consecutive instances of one mesh).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DrawCount {
    pub instances: u32,
    pub calls: u32,
}

pub(crate) fn step_name(graph: &Graph, step: &PlannedStep) -> String {
    match step {
        PlannedStep::Clear { resource, .. } => {
            format!("clear {}", graph.resources[*resource].name)
        }
        PlannedStep::Pass { pass, .. } => graph.passes[*pass].name.clone(),
    }
}

/// A render step's prepared pipeline and what it draws.
struct RenderStep<'p> {
    pipeline: &'p wgpu::RenderPipeline,
    /// One per face.
    bind_groups: &'p [Option<wgpu::BindGroup>],
    geometry: Option<&'p VertexSlots>,
    partial_clear: Option<&'p wgpu::RenderPipeline>,
    material: bool,
}

impl Encoding<'_> {
    /// Encodes `step`, drawing per face the objects `draws` lists; `ts` is the query set and
    /// the index of its begin query.
    pub fn step(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        step: &PlannedStep,
        prepared: &Prepared,
        draws: &[FaceDraw],
        ts: Option<(&wgpu::QuerySet, u32)>,
    ) -> DrawCount {
        let name = step_name(self.graph, step);
        match (step, prepared) {
            (PlannedStep::Clear { physical, .. }, _) => {
                self.clear(encoder, &name, &self.views[*physical], ts);
                DrawCount::default()
            }
            (
                PlannedStep::Pass { targets, depth, .. },
                Prepared::Render {
                    pipeline,
                    bind_groups,
                    geometry,
                    partial_clear,
                    material,
                },
            ) => {
                let render = RenderStep {
                    pipeline,
                    bind_groups,
                    geometry: geometry.as_ref(),
                    partial_clear: partial_clear.as_ref(),
                    material: *material,
                };
                let attachments = (&targets[..], depth.as_ref());
                self.render_faces(encoder, &name, &render, attachments, draws, ts)
            }
            (
                PlannedStep::Pass { .. },
                Prepared::Compute {
                    pipelines,
                    bind_groups,
                    workgroups,
                },
            ) => {
                let mut cp = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some(&name),
                    timestamp_writes: ts.map(|(set, i)| wgpu::ComputePassTimestampWrites {
                        query_set: set,
                        beginning_of_pass_write_index: Some(i),
                        end_of_pass_write_index: Some(i + 1),
                    }),
                });
                cp.set_pipeline(pipelines.pick(self.facts));
                for bind_group in bind_groups {
                    if let Some(bg) = bind_group {
                        cp.set_bind_group(0, bg, &[]);
                    }
                    cp.dispatch_workgroups(workgroups[0], workgroups[1], workgroups[2]);
                }
                DrawCount::default()
            }
            // prepare_pass never makes a Clear for a pass; keep the frame going regardless.
            // A host step is run by the frame, not encoded.
            (PlannedStep::Pass { .. }, Prepared::Clear | Prepared::Host(_)) => DrawCount::default(),
        }
    }

    /// A raster step: one render pass per face it renders (a point light's maps have six),
    /// each drawing the objects `draws` lists for it, whole or in the rectangles a partial
    /// render redoes.
    fn render_faces(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        name: &str,
        render: &RenderStep<'_>,
        (targets, depth): (&[Target], Option<&Target>),
        draws: &[FaceDraw],
        ts: Option<(&wgpu::QuerySet, u32)>,
    ) -> DrawCount {
        let mut count = DrawCount::default();
        let bind_groups = render.bind_groups;
        let faces = bind_groups.len();
        let whole = FaceRegion::Whole;
        let region = |face: usize| draws.get(face).map_or(&whole, |d| &d.region);
        // The faces rendered: all but those a partial render leaves untouched (and the first
        // if it leaves all, as an empty pass that keeps the timestamps).
        let mut encoded: Vec<usize> = (0..faces)
            .filter(|&f| *region(f) != FaceRegion::Untouched)
            .collect();
        if encoded.is_empty() && faces > 0 {
            encoded.push(0);
        }
        for (n, &face) in encoded.iter().enumerate() {
            let Some(bind_group) = bind_groups.get(face) else {
                continue;
            };
            let region = region(face);
            let keep = *region != FaceRegion::Whole;
            let (colour, depth) = self.attachments((targets, depth), faces, face, keep);
            // The timestamps bracket all faces: the first begins, the last ends. The faces
            // between write none (wgpu rejects timestamp writes with neither index).
            let (first, last) = (n == 0, n + 1 == encoded.len());
            let timestamp_writes =
                ts.filter(|_| first || last)
                    .map(|(set, i)| wgpu::RenderPassTimestampWrites {
                        query_set: set,
                        beginning_of_pass_write_index: first.then_some(i),
                        end_of_pass_write_index: last.then_some(i + 1),
                    });
            let mut rp = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some(name),
                color_attachments: &colour,
                depth_stencil_attachment: depth,
                timestamp_writes,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            let visible = draws.get(face).map_or(&[][..], |d| &d.objects[..]);
            let drawn = self.draw_region(&mut rp, render, bind_group.as_ref(), region, visible);
            count.instances += drawn.instances;
            count.calls += drawn.calls;
        }
        count
    }

    /// The colour and depth attachments of one face (a pass over six faces renders each into
    /// its layer of every target); `keep` loads what a partial render leaves as it was.
    fn attachments<'v>(
        &'v self,
        (targets, depth): (&[Target], Option<&Target>),
        faces: usize,
        face: usize,
        keep: bool,
    ) -> (
        Vec<Option<wgpu::RenderPassColorAttachment<'v>>>,
        Option<wgpu::RenderPassDepthStencilAttachment<'v>>,
    ) {
        let view = |p: PhysicalId| {
            if faces > 1 {
                self.views[p].layer(face)
            } else {
                &self.views[p].whole
            }
        };
        let colour = targets
            .iter()
            .map(|t| {
                Some(wgpu::RenderPassColorAttachment {
                    view: view(t.physical),
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: if keep {
                            wgpu::LoadOp::Load
                        } else {
                            self.colour_load(t)
                        },
                        store: store_op(t),
                    },
                })
            })
            .collect();
        let depth = depth.map(|d| wgpu::RenderPassDepthStencilAttachment {
            view: view(d.physical),
            depth_ops: Some(wgpu::Operations {
                load: if d.clear && !keep {
                    wgpu::LoadOp::Clear(1.0)
                } else {
                    wgpu::LoadOp::Load
                },
                store: store_op(d),
            }),
            stencil_ops: None,
        });
        (colour, depth)
    }

    /// Draws one face: the objects `visible` lists over the whole face, or per rectangle of a
    /// partial render its clear (crate::partial) and then the objects that meet it, all inside
    /// it.
    fn draw_region(
        &self,
        rp: &mut wgpu::RenderPass<'_>,
        render: &RenderStep<'_>,
        bind_group: Option<&wgpu::BindGroup>,
        region: &FaceRegion,
        visible: &[u32],
    ) -> DrawCount {
        let mut count = DrawCount::default();
        let mut draw_objects = |rp: &mut wgpu::RenderPass<'_>, objects: &[u32]| {
            rp.set_pipeline(render.pipeline);
            if let Some(bg) = bind_group {
                rp.set_bind_group(0, bg, &[]);
            }
            let drawn = self.draw(rp, render.geometry, render.material, objects);
            count.instances += drawn.instances;
            count.calls += drawn.calls;
        };
        match region {
            FaceRegion::Whole => draw_objects(rp, visible),
            FaceRegion::Untouched => {}
            // The executor plans no partial render without a partial clear.
            FaceRegion::Parts(_) if render.partial_clear.is_none() => {}
            FaceRegion::Parts(parts) => {
                for part in parts {
                    let r = part.rect;
                    rp.set_scissor_rect(r.x0, r.y0, r.width(), r.height());
                    if let Some(clear) = render.partial_clear {
                        rp.set_pipeline(clear);
                        rp.draw(0..3, 0..1);
                    }
                    draw_objects(rp, &part.objects);
                }
            }
        }
        count
    }

    /// Clears every layer of a texture to zero.
    fn clear(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        name: &str,
        views: &TextureViews,
        ts: Option<(&wgpu::QuerySet, u32)>,
    ) {
        let layers: Vec<&wgpu::TextureView> = if views.layers.is_empty() {
            vec![&views.whole]
        } else {
            views.layers.iter().collect()
        };
        let count = layers.len();
        for (i, view) in layers.into_iter().enumerate() {
            let _pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some(name),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: ts.map(|(set, q)| wgpu::RenderPassTimestampWrites {
                    query_set: set,
                    beginning_of_pass_write_index: (i == 0).then_some(q),
                    end_of_pass_write_index: (i + 1 == count).then_some(q + 1),
                }),
                occlusion_query_set: None,
                multiview_mask: None,
            });
        }
    }

    /// The objects `visible` lists (`slots`: what each vertex buffer slot takes), or the
    /// full-screen triangle. Consecutive instances of one mesh that mirror alike are one draw
    /// per material.
    fn draw(
        &self,
        rp: &mut wgpu::RenderPass<'_>,
        slots: Option<&VertexSlots>,
        material: bool,
        visible: &[u32],
    ) -> DrawCount {
        let Some(slots) = slots else {
            rp.draw(0..3, 0..1);
            return DrawCount::default();
        };
        if let Some(slot) = slots.instance {
            rp.set_vertex_buffer(slot, self.objects.instances.slice(..));
        }
        let objects = self.objects;
        let run_key = |i: u32| {
            let i = i as usize;
            (objects.meshes[i], objects.current[i].mirrors())
        };
        let mut count = DrawCount::default();
        let mut start = 0;
        while start < visible.len() {
            let first = visible[start];
            let (mesh, mirrored) = run_key(first);
            let mut end = start + 1;
            while end < visible.len()
                && visible[end] == visible[end - 1] + 1
                && run_key(visible[end]) == (mesh, mirrored)
            {
                end += 1;
            }
            let instances = first..first + (end - start) as u32;
            start = end;
            let Some(buffers) = self.scene.meshes.get(mesh) else {
                continue;
            };
            for (slot, &attribute) in slots.mesh.iter().enumerate() {
                rp.set_vertex_buffer(slot as u32, buffers.attributes[attribute].slice(..));
            }
            let indices = if mirrored {
                &buffers.mirrored_indices
            } else {
                &buffers.indices
            };
            rp.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
            for (range, m) in &buffers.draws {
                if material {
                    let Some(group) = self.scene.materials.get(*m) else {
                        continue;
                    };
                    rp.set_bind_group(1, group, &[]);
                }
                rp.draw_indexed(range.clone(), 0, instances.clone());
                count.calls += 1;
            }
            count.instances += instances.len() as u32;
        }
        count
    }

    fn colour_load(&self, t: &Target) -> wgpu::LoadOp<wgpu::Color> {
        if !t.clear {
            return wgpu::LoadOp::Load;
        }
        let value = match &self.graph.resources[t.resource].kind {
            ResourceKind::Texture { clear: Some(c), .. } => wgpu::Color {
                r: c[0],
                g: c[1],
                b: c[2],
                a: c[3],
            },
            _ => wgpu::Color::TRANSPARENT,
        };
        wgpu::LoadOp::Clear(value)
    }
}

fn store_op(t: &Target) -> wgpu::StoreOp {
    if t.discard {
        wgpu::StoreOp::Discard
    } else {
        wgpu::StoreOp::Store
    }
}
