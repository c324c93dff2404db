//! Painting: egui's shapes and the scene's texture to the surface (and to a texture for a
//! screenshot), then present.

use crate::screenshot;
use crate::viewer::Viewer;
use anyhow::Result;
use std::path::Path;
use std::time::{Duration, Instant};

impl Viewer {
    /// Draws the panel and the scene to the surface (and, for a screenshot, to a texture).
    // Whole: one frame's GPU work in submission order (egui's textures, the pass, present).
    pub(crate) fn paint(
        &mut self,
        mut output: egui::FullOutput,
        screenshot: Option<&Path>,
    ) -> Result<()> {
        // Taken out at once: a TexturesDelta dropped with entries asserts.
        let set = std::mem::take(&mut output.textures_delta.set);
        let free = std::mem::take(&mut output.textures_delta.free);
        let frame = self.acquire();
        let gpu = &self.session.gpu;
        for (id, deltas) in &set {
            for delta in deltas {
                self.egui_renderer
                    .update_texture(&gpu.device, &gpu.queue, *id, delta);
            }
        }
        let jobs = self
            .egui_ctx
            .tessellate(output.shapes, output.pixels_per_point);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [self.config.width, self.config.height],
            pixels_per_point: output.pixels_per_point,
        };
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("viewer ui"),
            });
        let mut commands = self.egui_renderer.update_buffers(
            &gpu.device,
            &gpu.queue,
            &mut encoder,
            &jobs,
            &screen,
        );
        let shot = screenshot.map(|_| {
            screenshot::target(
                &gpu.device,
                self.config.format,
                (self.config.width, self.config.height),
            )
        });
        let mut targets: Vec<wgpu::TextureView> = Vec::new();
        if let Some(f) = &frame {
            targets.push(f.texture.create_view(&Default::default()));
        }
        if let Some(t) = &shot {
            targets.push(t.create_view(&Default::default()));
        }
        for view in &targets {
            let mut pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("viewer ui"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color {
                                r: 0.02,
                                g: 0.02,
                                b: 0.02,
                                a: 1.0,
                            }),
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    depth_stencil_attachment: None,
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                })
                .forget_lifetime();
            self.egui_renderer.render(&mut pass, &jobs, &screen);
        }
        commands.push(encoder.finish());
        gpu.queue.submit(commands);
        if let Some(f) = frame {
            gpu.queue.present(f);
        }
        for id in &free {
            self.egui_renderer.free_texture(id);
        }
        self.egui_state
            .handle_platform_output(&self.window, output.platform_output);
        if let Some(delay) = output
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map(|v| v.repaint_delay)
        {
            if delay.is_zero() {
                self.window.request_redraw();
            } else if delay < Duration::from_secs(10) {
                self.repaint_at = Some(Instant::now() + delay);
            }
        }
        if let (Some(path), Some(texture)) = (screenshot, &shot) {
            screenshot::save(&gpu.device, &gpu.queue, texture, path)?;
            eprintln!("wrote {}", path.display());
        }
        Ok(())
    }
}
