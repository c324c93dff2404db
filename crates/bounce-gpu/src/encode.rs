//! Encoding one planned step into a command encoder: a clear, a render pass (per cube face for
//! a point light's maps) or a compute dispatch, with its timestamp queries.

use crate::allocate::TextureViews;
use crate::geometry::SceneBuffers;
use crate::pipelines::Prepared;
use bounce_graph::graph::ResourceKind;
use bounce_graph::plan::{PlannedStep, Target};
use bounce_graph::{Graph, IdVec, PhysicalId};

/// What encoding needs of the renderer.
pub(crate) struct Encoding<'a> {
    pub graph: &'a Graph,
    pub views: &'a IdVec<PhysicalId, TextureViews>,
    pub scene: &'a SceneBuffers,
}

pub(crate) fn step_name(graph: &Graph, step: &PlannedStep) -> String {
    match step {
        PlannedStep::Clear { resource, .. } => {
            format!("clear {}", graph.resources[*resource].name)
        }
        PlannedStep::Pass { pass, .. } => graph.passes[*pass].name.clone(),
    }
}

impl Encoding<'_> {
    /// Encodes `step`; `ts` is the query set and the index of its begin query.
    pub fn step(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        step: &PlannedStep,
        prepared: &Prepared,
        ts: Option<(&wgpu::QuerySet, u32)>,
    ) {
        let name = step_name(self.graph, step);
        match (step, prepared) {
            (PlannedStep::Clear { physical, .. }, _) => {
                self.clear(encoder, &name, &self.views[*physical], ts)
            }
            (
                PlannedStep::Pass { targets, depth, .. },
                Prepared::Render {
                    pipeline,
                    bind_groups,
                    geometry,
                    material,
                },
            ) => {
                let faces = bind_groups.len();
                for (face, bind_group) in bind_groups.iter().enumerate() {
                    // A pass over six faces renders each into its layer of every target.
                    let view = |p: PhysicalId| {
                        if faces > 1 {
                            self.views[p].layer(face)
                        } else {
                            &self.views[p].whole
                        }
                    };
                    let colour: Vec<Option<wgpu::RenderPassColorAttachment>> = targets
                        .iter()
                        .map(|t| {
                            Some(wgpu::RenderPassColorAttachment {
                                view: view(t.physical),
                                depth_slice: None,
                                resolve_target: None,
                                ops: wgpu::Operations {
                                    load: self.colour_load(t),
                                    store: store_op(t),
                                },
                            })
                        })
                        .collect();
                    let depth = depth.map(|d| wgpu::RenderPassDepthStencilAttachment {
                        view: view(d.physical),
                        depth_ops: Some(wgpu::Operations {
                            load: if d.clear {
                                wgpu::LoadOp::Clear(1.0)
                            } else {
                                wgpu::LoadOp::Load
                            },
                            store: store_op(&d),
                        }),
                        stencil_ops: None,
                    });
                    // The timestamps bracket all faces: the first begins, the last ends. The
                    // faces between write none (wgpu rejects timestamp writes with neither index).
                    let bracket = face == 0 || face + 1 == faces;
                    let timestamp_writes =
                        ts.filter(|_| bracket)
                            .map(|(set, i)| wgpu::RenderPassTimestampWrites {
                                query_set: set,
                                beginning_of_pass_write_index: (face == 0).then_some(i),
                                end_of_pass_write_index: (face + 1 == faces).then_some(i + 1),
                            });
                    let mut rp = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                        label: Some(&name),
                        color_attachments: &colour,
                        depth_stencil_attachment: depth,
                        timestamp_writes,
                        occlusion_query_set: None,
                        multiview_mask: None,
                    });
                    rp.set_pipeline(pipeline);
                    if let Some(bg) = bind_group {
                        rp.set_bind_group(0, bg, &[]);
                    }
                    self.draw(&mut rp, geometry.as_deref(), *material);
                }
            }
            (
                PlannedStep::Pass { .. },
                Prepared::Compute {
                    pipeline,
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
                cp.set_pipeline(pipeline);
                for bind_group in bind_groups {
                    if let Some(bg) = bind_group {
                        cp.set_bind_group(0, bg, &[]);
                    }
                    cp.dispatch_workgroups(workgroups[0], workgroups[1], workgroups[2]);
                }
            }
            // prepare_pass never makes a Clear for a pass; keep the frame going regardless.
            (PlannedStep::Pass { .. }, Prepared::Clear) => {}
        }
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

    /// The scene's meshes (`slots`: the attribute bound at each vertex buffer slot), or the
    /// full-screen triangle.
    fn draw(&self, rp: &mut wgpu::RenderPass<'_>, slots: Option<&[usize]>, material: bool) {
        let Some(slots) = slots else {
            rp.draw(0..3, 0..1);
            return;
        };
        for (slot, &attribute) in slots.iter().enumerate() {
            rp.set_vertex_buffer(slot as u32, self.scene.attributes[attribute].slice(..));
        }
        rp.set_index_buffer(self.scene.indices.slice(..), wgpu::IndexFormat::Uint32);
        for (range, m) in &self.scene.draws {
            if material {
                let Some(group) = self.scene.materials.get(*m) else {
                    continue;
                };
                rp.set_bind_group(1, group, &[]);
            }
            rp.draw_indexed(range.clone(), 0, 0..1);
        }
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
