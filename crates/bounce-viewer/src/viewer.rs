//! The viewer's state and one frame: run the panel, render the scene if anything it depends on
//! changed, draw the panel and the scene, present.

use crate::app::{Flow, UserEvent, ViewerOptions};
use crate::controls::{Controls, render_size};
use crate::effects::EffectsState;
use crate::object_drag::Grab;
use crate::scene_view::SceneView;
use crate::script::Step;
use crate::watch::Watch;
use crate::{fonts, reload, surface};
use anyhow::{Context, Result, bail};
use bounce_gpu::{Gpu, GpuOptions};
use bounce_graph::Features;
use bounce_scene::Scene;
use bounce_session::session::{FrameRequest, Session};
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::dpi::PhysicalSize;
use winit::event_loop::{ActiveEventLoop, EventLoopProxy};
use winit::window::Window;

pub(crate) struct Viewer {
    pub(crate) options: ViewerOptions,
    // Field order is drop order: GPU objects before the window they draw to.
    pub(crate) egui_renderer: egui_wgpu::Renderer,
    pub(crate) scene_view: SceneView,
    pub(crate) surface: wgpu::Surface<'static>,
    pub(crate) config: wgpu::SurfaceConfiguration,
    pub(crate) session: Session,
    pub(crate) egui_state: egui_winit::State,
    pub(crate) egui_ctx: egui::Context,
    pub(crate) watch: Option<Watch>,
    pub(crate) controls: Controls,
    /// The Effects section: `--effects auto` in the viewer.
    pub(crate) effects: EffectsState,
    /// The last reload's error: shown until a reload succeeds.
    pub(crate) reload_error: Option<String>,
    pub(crate) features: Features,
    /// Scene area in physical pixels, from the last frame's layout.
    pub(crate) scene_area: (u32, u32),
    /// The same area in egui points, where the last frame laid it out: where a click or a
    /// scripted drag lands on the image.
    pub(crate) scene_rect: egui::Rect,
    /// The last frame's egui scale (a scripted drag's pixels become points with it).
    pub(crate) pixels_per_point: f32,
    /// A Ctrl-drag in progress on the scene view.
    pub(crate) grab: Option<Grab>,
    pub(crate) minimized: bool,
    /// Scripted mode: the window steps not yet run, in frame order.
    pub(crate) script: Vec<Step>,
    /// A suboptimal surface texture was shown: configure again before the next one.
    pub(crate) needs_configure: bool,
    pub(crate) frame: u64,
    pub(crate) last_redraw: Instant,
    pub(crate) repaint_at: Option<Instant>,
    pub(crate) ui_ms: f64,
    pub(crate) window: Arc<Window>,
}

impl Viewer {
    // Whole: the viewer's parts made in dependency order (window, device, session, egui).
    pub(crate) fn new(
        event_loop: &ActiveEventLoop,
        options: &ViewerOptions,
        scene: Scene,
        proxy: EventLoopProxy<UserEvent>,
    ) -> Result<Viewer> {
        let attributes = Window::default_attributes()
            .with_title(format!("bounce — {}", options.pipeline.display()))
            .with_inner_size(PhysicalSize::new(
                options.window_size.0,
                options.window_size.1,
            ));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .context("creating the window")?,
        );
        let (gpu, surface) = open_gpu(event_loop, &window, options)?;
        eprintln!("device: {}", gpu.description());
        let size = window.inner_size();
        let config = surface::configuration(&surface, &gpu, size)?;
        let format = config.format;
        let minimized = size.width == 0 || size.height == 0;
        if !minimized {
            surface.configure(&gpu.device, &config);
        }

        let session = Session::with_gpu(gpu, &options.pipeline, scene)?;
        // A plan change reruns only what it changed: textures given back to the cache keep the
        // record of what they hold.
        session.cache.set_carry_contents(true);
        let params = bounce_session::sets::parse_sets(&session.graph, &options.sets)?;
        check_view(&session, options)?;
        let mut controls = Controls::new(
            &session.graph,
            &session.scene,
            params,
            options.view.clone().unwrap_or_default(),
        );
        controls.render_scale = options.render_scale;
        let features: Features = session
            .scene
            .features()
            .into_iter()
            .map(str::to_owned)
            .collect();

        let egui_ctx = egui::Context::default();
        fonts::install(&egui_ctx);
        let egui_state = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(session.gpu.max_texture_side() as usize),
        );
        let egui_renderer = egui_wgpu::Renderer::new(
            &session.gpu.device,
            format,
            egui_wgpu::RendererOptions::default(),
        );
        let watch = options
            .hot_reload
            .then(|| start_watch(options, &session, proxy))
            .flatten();
        window.request_redraw();
        Ok(Viewer {
            options: options.clone(),
            egui_renderer,
            scene_view: SceneView::default(),
            surface,
            config,
            session,
            egui_state,
            egui_ctx,
            watch,
            controls,
            effects: EffectsState::new(None, &options.sets, None),
            reload_error: None,
            features,
            scene_area: (1, 1),
            scene_rect: egui::Rect::NOTHING,
            pixels_per_point: window.scale_factor() as f32,
            grab: None,
            minimized,
            script: Vec::new(),
            needs_configure: false,
            frame: 0,
            last_redraw: Instant::now(),
            repaint_at: None,
            ui_ms: 0.0,
            window,
        })
    }

    pub(crate) fn request(&self) -> FrameRequest {
        FrameRequest {
            view: Some(self.controls.view.clone()),
            size: render_size(self.scene_area, self.controls.render_scale),
            params: self.controls.params.clone(),
            keep_all: false,
        }
    }

    // Whole: one frame's steps in order: animate, run the panel, render if needed, paint.
    pub(crate) fn redraw(&mut self) -> Result<Flow> {
        // Animations advance with the wall clock, or by one paced frame each in scripted mode
        // (so a scripted run is the same on any machine).
        let dt = if self.options.frames.is_some() {
            crate::app::SCRIPTED_FRAME.as_secs_f32()
        } else {
            self.last_redraw.elapsed().as_secs_f32().min(0.1)
        };
        self.last_redraw = Instant::now();
        while self
            .script
            .first()
            .is_some_and(|s| s.frame <= self.frame + 1)
        {
            let step = self.script.remove(0);
            self.script_step(step);
        }
        if self.minimized {
            // Scripted, a frame of a minimised window counts (so a later step can restore it).
            if let Some(n) = self.options.frames {
                self.frame += 1;
                eprintln!("frame {}: minimized, nothing drawn", self.frame);
                if self.frame >= n {
                    bail!("the window is still minimized at the last frame ({n})");
                }
            }
            return Ok(Flow::Continue);
        }
        self.frame += 1;
        let started = Instant::now();
        let raw = self.egui_state.take_egui_input(&self.window);
        let ctx = self.egui_ctx.clone();
        let shown = self.scene_view.texture();
        let mut area = None;
        let output = ctx.run_ui(raw, |ui| {
            area = Some(self.ui(ui, shown.map(|(id, _)| id)));
        });
        if let Some(rect) = area {
            let ppp = output.pixels_per_point;
            self.pixels_per_point = ppp;
            let w = (rect.width() * ppp).round().max(1.0) as u32;
            let h = (rect.height() * ppp).round().max(1.0) as u32;
            if (self.frame == 1 || self.scene_area != (w, h)) && self.options.frames.is_some() {
                eprintln!(
                    "scene rect: {} {} {w} {h} (pixels)",
                    (rect.min.x * ppp).round(),
                    (rect.min.y * ppp).round()
                );
            }
            self.scene_area = (w, h);
        }
        self.controls.apply_to_scene(&mut self.session.scene);
        self.controls.objects.advance(dt);
        // A move reaches the renderer as the objects' new transforms (the scene view's key
        // holds them): the passes that see the object rerun, nothing is rebuilt. Animated
        // lights move with the objects; the panel's sliders follow them.
        match self.controls.objects.apply(&mut self.session.scene) {
            Ok(true) => self.controls.follow_animated_lights(&self.session.scene),
            Ok(false) => {}
            Err(e) => self.scene_view.error = Some(format!("{e:#}")),
        }
        if self.controls.objects.playing && self.controls.objects.any_animated() {
            self.window.request_redraw();
        }
        // Auto's choice follows the scene: chosen when asked, estimated again when a light or
        // an object moved far (docs/effects.md#in-the-viewer).
        let size = render_size(self.scene_area, self.controls.render_scale);
        let decls = &self.session.graph.loaded.pipeline.parameters;
        if self
            .effects
            .step(&self.session, size, &mut self.controls.params, decls)
            && self.options.frames.is_some()
            && let Some(choice) = &self.effects.last
        {
            eprintln!("frame {}: {}", self.frame, choice.lines.join("\n"));
        }
        let request = self.request();
        self.scene_view.time_each_pass = self.controls.time_each_pass;
        let rendered = self
            .scene_view
            .update(&self.session, &request, &mut self.egui_renderer);
        // Frames are not waited for: their GPU times come a frame or two later. Until they
        // have, look again shortly (the panel shows them).
        self.scene_view.poll_timings(&self.session);
        if self.scene_view.timings_pending() && self.repaint_at.is_none() {
            self.repaint_at = Some(Instant::now() + Duration::from_millis(15));
        }
        if rendered {
            // The image drawn this frame already shows the new texture contents, except on the
            // first frame (no texture existed when the panel was laid out). An accumulation
            // goes on until its history is full.
            if shown.is_none() || self.scene_view.converging() {
                self.window.request_redraw();
            }
        }
        if self.options.frames.is_some() {
            self.log_frame(rendered, &request);
        }
        let last = self.options.frames.is_some_and(|n| self.frame >= n) && shown.is_some();
        let screenshot = if last {
            self.options.screenshot.clone()
        } else {
            None
        };
        self.paint(output, screenshot.as_deref())?;
        self.ui_ms = started.elapsed().as_secs_f64() * 1e3;
        Ok(if last { Flow::Exit } else { Flow::Continue })
    }
}

/// The window's surface and a device that can present to it, on `--backend` if given.
fn open_gpu(
    event_loop: &ActiveEventLoop,
    window: &Arc<Window>,
    options: &ViewerOptions,
) -> Result<(Gpu, wgpu::Surface<'static>)> {
    let mut desc = wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
        event_loop.owned_display_handle(),
    ));
    if let Some(name) = &options.backend {
        desc.backends = wgpu::Backends::from_comma_list(name);
        if desc.backends.is_empty() {
            bail!("unknown backend `{name}` (try vulkan, gl)");
        }
    }
    let instance = wgpu::Instance::new(desc);
    let surface = instance
        .create_surface(window.clone())
        .context("creating the window's surface")?;
    let gpu = Gpu::with_instance(
        instance,
        &GpuOptions {
            backend: options.backend.clone(),
            force_fallback: false,
        },
        Some(&surface),
    )
    .context("opening the GPU")?;
    Ok((gpu, surface))
}

/// `--view` names one of the pipeline's views.
fn check_view(session: &Session, options: &ViewerOptions) -> Result<()> {
    if let Some(view) = &options.view
        && session.graph.view(view).is_none()
    {
        bail!(
            "--view {view}: the pipeline has no such view (views: {})",
            session
                .graph
                .loaded
                .pipeline
                .views
                .keys()
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(())
}

/// Watches the pipeline's and shaders' folders, sending each change to the event loop; `None`
/// (with a warning) where files cannot be watched.
fn start_watch(
    options: &ViewerOptions,
    session: &Session,
    proxy: EventLoopProxy<UserEvent>,
) -> Option<Watch> {
    match Watch::new(move |paths| {
        let _ = proxy.send_event(UserEvent::FilesChanged(paths));
    }) {
        Ok(mut w) => {
            w.set_dirs(reload::watched_dirs(
                &options.pipeline,
                &session.graph,
                &session.shaders,
            ));
            Some(w)
        }
        Err(e) => {
            eprintln!("warning: hot reload is off: cannot watch files: {e}");
            None
        }
    }
}
