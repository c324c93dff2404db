//! The scene as the viewer shows it: the pipeline's output, rendered only when something it
//! depends on changed, copied into a texture egui draws (scaled) in the central panel.

use anyhow::{Context, Result};
use bounce_gpu::{FrameInputs, FrameReport, Renderer};
use bounce_scene::Transform;
use bounce_session::session::{FrameRequest, Session};

/// The last frame's output, in a texture egui can sample. The pipeline's output is Rgba8Unorm
/// holding sRGB-encoded values, which is what egui expects of a user texture ("gamma" values in
/// a non-sRGB texture); the surface is non-sRGB too, so nothing is encoded twice.
struct Display {
    texture: wgpu::Texture,
    id: egui::TextureId,
    size: (u32, u32),
}

/// What decides whether a frame needs GPU work: equal keys, equal images.
#[derive(Debug, Clone, PartialEq)]
struct Key {
    request: FrameRequest,
    inputs: FrameInputs,
    /// Where the objects stand: a move renders a frame with the same renderer.
    objects: Vec<Transform>,
    generation: u64,
}

#[derive(Default)]
pub struct SceneView {
    renderer: Option<Renderer>,
    display: Option<Display>,
    last: Option<Key>,
    /// Bumped by a pipeline swap: the next frame renders with fresh GPU objects.
    generation: u64,
    pub report: Option<FrameReport>,
    /// Why the last attempt to render failed (the previous image stays on screen).
    pub error: Option<String>,
    /// Frames that did GPU work for the scene.
    pub renders: u64,
    /// The renderer's number of the frame `report` describes.
    shown_frame: u64,
    /// Each pass submitted alone and timed by the wall clock (`Renderer::render_timed`).
    pub time_each_pass: bool,
}

impl SceneView {
    pub fn texture(&self) -> Option<(egui::TextureId, (u32, u32))> {
        self.display.as_ref().map(|d| (d.id, d.size))
    }

    pub fn renderer(&self) -> Option<&Renderer> {
        self.renderer.as_ref()
    }

    /// The next [`SceneView::update`] renders even if its request is unchanged.
    pub fn invalidate(&mut self) {
        self.generation += 1;
    }

    /// Renders `request` if it differs from the last frame's (or the pipeline changed); returns
    /// whether the GPU did any work for the scene.
    pub fn update(
        &mut self,
        session: &Session,
        request: &FrameRequest,
        egui: &mut egui_wgpu::Renderer,
    ) -> bool {
        let inputs = match session.frame_inputs(request) {
            Ok(inputs) => inputs,
            Err(e) => {
                self.error = Some(format!("{e:#}"));
                return false;
            }
        };
        let key = Key {
            request: request.clone(),
            inputs,
            objects: session.scene.object_transforms(),
            generation: self.generation,
        };
        if self.last.as_ref() == Some(&key) && !self.converging() {
            return false;
        }
        let rebuild = self
            .last
            .as_ref()
            .is_none_or(|l| l.generation != key.generation);
        let result = self.render(session, &key, rebuild, egui);
        self.last = Some(key);
        match result {
            Ok(()) => self.error = None,
            Err(e) => self.error = Some(format!("{e:#}")),
        }
        true
    }

    /// Builds a renderer for `session`'s current pipeline and renders one frame with it; on
    /// success it replaces the current one (hot reload: the caller restores the old pipeline on
    /// failure, and the next frame rebuilds it from the cache).
    pub fn try_fresh(
        &mut self,
        session: &Session,
        request: &FrameRequest,
        egui: &mut egui_wgpu::Renderer,
    ) -> Result<()> {
        let key = Key {
            inputs: session.frame_inputs(request)?,
            request: request.clone(),
            objects: session.scene.object_transforms(),
            generation: self.generation + 1,
        };
        if let Err(e) = self.render(session, &key, true, egui) {
            // The old renderer gave its textures back for the new one: the next frame builds
            // the last good pipeline again (from the cache: no upload, no compile).
            self.last = None;
            return Err(e);
        }
        self.generation += 1;
        self.last = Some(key);
        self.error = None;
        Ok(())
    }

    /// Merges the GPU times of the shown frame once the GPU has them (frames are not waited
    /// for, so they arrive a frame or two late); returns whether they did.
    pub fn poll_timings(&mut self, session: &Session) -> bool {
        let (Some(renderer), Some(report)) = (&self.renderer, &mut self.report) else {
            return false;
        };
        let mut updated = false;
        while let Some(late) = renderer.late_timings(&session.gpu) {
            if late.frame == self.shown_frame && late.steps == report.steps {
                report.times = Some(bounce_gpu::PassTimes {
                    source: bounce_gpu::TimeSource::Timestamps,
                    ms: late.ms,
                });
                updated = true;
            }
        }
        updated
    }

    /// Whether the shown frame is part of an accumulation that has not converged: the plan
    /// keeps history and the last frame ran something, so the next one will add to it (a
    /// still view's frames run nothing once its history is full).
    pub fn converging(&self) -> bool {
        self.renderer.as_ref().is_some_and(|r| r.has_history())
            && self.report.as_ref().is_some_and(|r| !r.steps.is_empty())
    }

    /// Whether GPU times of a rendered frame are still to come.
    pub fn timings_pending(&self) -> bool {
        self.renderer.as_ref().is_some_and(|r| r.timings_pending())
    }

    fn render(
        &mut self,
        session: &Session,
        key: &Key,
        rebuild: bool,
        egui: &mut egui_wgpu::Renderer,
    ) -> Result<()> {
        let plan = session.compile(&key.request)?;
        let reuse = !rebuild && self.renderer.as_ref().is_some_and(|r| r.plan() == &plan);
        if !reuse {
            // Dropped first, so its textures (and the record of what they hold) go back to the
            // cache for the new plan: what the new plan shares with the old one does not rerun.
            self.renderer = None;
            self.renderer = Some(Renderer::with_cache(
                &session.gpu,
                &session.cache,
                session.graph.clone(),
                &session.shaders,
                plan,
                &bounce_gpu::SceneGeometry::of_scene(&session.scene),
            )?);
        }
        let renderer = self.renderer.as_ref().context("internal: no renderer")?;
        renderer.set_transforms(&key.objects)?;
        let report = if self.time_each_pass {
            renderer.render_timed(&session.gpu, &key.inputs)?
        } else {
            renderer.render_async(&session.gpu, &key.inputs)?
        };
        self.shown_frame = renderer.frames();
        let output = renderer
            .output_texture()
            .context("the plan has no output texture")?;
        show(&mut self.display, session, output, egui)?;
        self.report = Some(report);
        self.renders += 1;
        Ok(())
    }
}

/// Copies the output into the display texture (made, or remade at a new size, here).
fn show(
    slot: &mut Option<Display>,
    session: &Session,
    output: &wgpu::Texture,
    egui: &mut egui_wgpu::Renderer,
) -> Result<()> {
    let gpu = &session.gpu;
    let size = (output.width(), output.height());
    if output.format() != wgpu::TextureFormat::Rgba8Unorm {
        anyhow::bail!(
            "the pipeline's output is {:?}; the viewer shows Rgba8Unorm (sRGB-encoded) outputs",
            output.format()
        );
    }
    if slot.as_ref().is_none_or(|d| d.size != size) {
        let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("viewer scene"),
            size: wgpu::Extent3d {
                width: size.0,
                height: size.1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_DST
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        let id = match slot.as_ref() {
            Some(old) => {
                egui.update_egui_texture_from_wgpu_texture(
                    &gpu.device,
                    &view,
                    wgpu::FilterMode::Linear,
                    old.id,
                );
                old.id
            }
            None => egui.register_native_texture(&gpu.device, &view, wgpu::FilterMode::Linear),
        };
        *slot = Some(Display { texture, id, size });
    }
    let display = slot.as_ref().context("internal: no display texture")?;
    let mut encoder = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("viewer copy"),
        });
    encoder.copy_texture_to_texture(
        output.as_image_copy(),
        display.texture.as_image_copy(),
        wgpu::Extent3d {
            width: size.0,
            height: size.1,
            depth_or_array_layers: 1,
        },
    );
    gpu.queue.submit([encoder.finish()]);
    Ok(())
}
