//! The window, its event loop and one frame: run the panel, render the scene if anything it
//! depends on changed, draw the panel and the scene, present. Also hot reload and the scripted mode.

use crate::controls::{Controls, render_size};
use crate::scene_view::SceneView;
use crate::script::{self, Action, Step};
use crate::watch::Watch;
use crate::{fonts, panel, screenshot};
use anyhow::{Context, Result, bail};
use bounce_gpu::{Gpu, GpuOptions};
use bounce_graph::{Features, Graph, ParamValues};
use bounce_scene::Scene;
use bounce_session::session::{FrameRequest, Session, load_pipeline, scene_lights};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::window::{Window, WindowId};

/// How the viewer starts.
#[derive(Debug, Clone)]
pub struct ViewerOptions {
    pub pipeline: PathBuf,
    /// The window's inner size in pixels.
    pub window_size: (u32, u32),
    pub view: Option<String>,
    /// `name=value` assignments of pipeline parameters.
    pub sets: Vec<String>,
    /// Scripted mode: exit after this many frames (each frame is logged to stderr).
    pub frames: Option<u64>,
    /// Scripted mode: write the last frame (panel and scene) to this PNG.
    pub screenshot: Option<PathBuf>,
    /// Scripted mode: window steps at given frames, `3:resize=320x240,5:minimize,7:restore`
    /// (see [`script::parse`]).
    pub script: Option<String>,
    pub render_scale: f32,
    pub backend: Option<String>,
    /// Watch the pipeline's files and reload on change.
    pub hot_reload: bool,
}

enum UserEvent {
    FilesChanged(Vec<PathBuf>),
}

/// Scripted frames are paced at about 60 per second so a long run does not spin a core.
const SCRIPTED_FRAME: Duration = Duration::from_millis(16);

/// Opens the window and runs until it is closed (or, scripted, until the last frame).
pub fn run(options: ViewerOptions, scene: Scene) -> Result<()> {
    if let Some(0) = options.frames {
        bail!("--frames must be at least 1");
    }
    if options.window_size.0 == 0 || options.window_size.1 == 0 {
        bail!("the window size must be at least 1x1");
    }
    let script = match &options.script {
        Some(_) if options.frames.is_none() => bail!("--script needs --frames"),
        Some(text) => script::parse(text)?,
        None => Vec::new(),
    };
    let event_loop = EventLoop::<UserEvent>::with_user_event()
        .build()
        .context("opening the window system (is DISPLAY or WAYLAND_DISPLAY set?)")?;
    let mut app = App {
        options,
        script,
        scene: Some(scene),
        proxy: event_loop.create_proxy(),
        viewer: None,
        result: Ok(()),
    };
    event_loop
        .run_app(&mut app)
        .context("running the event loop")?;
    app.result
}

struct App {
    options: ViewerOptions,
    script: Vec<Step>,
    /// The scene until the window exists, then the session's.
    scene: Option<Scene>,
    proxy: EventLoopProxy<UserEvent>,
    viewer: Option<Viewer>,
    result: Result<()>,
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, error: anyhow::Error) {
        self.result = Err(error);
        self.viewer = None;
        event_loop.exit();
    }
}

impl ApplicationHandler<UserEvent> for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.viewer.is_some() {
            return;
        }
        let Some(scene) = self.scene.take() else {
            return;
        };
        match Viewer::new(event_loop, &self.options, scene, self.proxy.clone()) {
            Ok(mut viewer) => {
                viewer.script = std::mem::take(&mut self.script);
                self.viewer = Some(viewer);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn user_event(&mut self, _: &ActiveEventLoop, event: UserEvent) {
        let Some(viewer) = &mut self.viewer else {
            return;
        };
        match event {
            UserEvent::FilesChanged(paths) => viewer.reload(&paths),
        }
        viewer.window.request_redraw();
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let Some(viewer) = &mut self.viewer else {
            return;
        };
        let response = viewer.egui_state.on_window_event(&viewer.window, &event);
        if response.repaint {
            viewer.window.request_redraw();
        }
        match event {
            WindowEvent::CloseRequested => {
                // Drop the GPU objects while the window still exists.
                self.viewer = None;
                event_loop.exit();
            }
            WindowEvent::Resized(size) => viewer.resize(size),
            WindowEvent::RedrawRequested => match viewer.redraw() {
                Ok(Flow::Continue) => {}
                Ok(Flow::Exit) => {
                    self.viewer = None;
                    event_loop.exit();
                }
                Err(e) => self.fail(event_loop, e),
            },
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let Some(viewer) = &mut self.viewer else {
            return;
        };
        let next = if viewer.options.frames.is_some() {
            Some(viewer.last_redraw + SCRIPTED_FRAME)
        } else {
            viewer.repaint_at
        };
        match next {
            Some(at) if at <= Instant::now() => {
                viewer.repaint_at = None;
                viewer.window.request_redraw();
                event_loop.set_control_flow(ControlFlow::Wait);
            }
            Some(at) => event_loop.set_control_flow(ControlFlow::WaitUntil(at)),
            None => event_loop.set_control_flow(ControlFlow::Wait),
        }
    }
}

enum Flow {
    Continue,
    Exit,
}

struct Viewer {
    options: ViewerOptions,
    // Field order is drop order: GPU objects before the window they draw to.
    egui_renderer: egui_wgpu::Renderer,
    scene_view: SceneView,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    session: Session,
    egui_state: egui_winit::State,
    egui_ctx: egui::Context,
    watch: Option<Watch>,
    controls: Controls,
    /// The last reload's error: shown until a reload succeeds.
    reload_error: Option<String>,
    features: Features,
    /// Scene area in physical pixels, from the last frame's layout.
    scene_area: (u32, u32),
    minimized: bool,
    /// Scripted mode: the window steps not yet run, in frame order.
    script: Vec<Step>,
    /// A suboptimal surface texture was shown: configure again before the next one.
    needs_configure: bool,
    frame: u64,
    last_redraw: Instant,
    repaint_at: Option<Instant>,
    ui_ms: f64,
    window: Arc<Window>,
}

impl Viewer {
    fn new(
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
        eprintln!("device: {}", gpu.description());
        let caps = surface.get_capabilities(&gpu.adapter);
        // The pipeline's output already holds sRGB-encoded values: a non-sRGB surface shows
        // them as they are (an sRGB one would encode them a second time).
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| {
                matches!(
                    f,
                    wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Rgba8Unorm
                )
            })
            .context("the surface offers no Bgra8Unorm or Rgba8Unorm format")?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            color_space: wgpu::SurfaceColorSpace::Auto,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
        };
        let minimized = size.width == 0 || size.height == 0;
        if !minimized {
            surface.configure(&gpu.device, &config);
        }

        let session = Session::with_gpu(gpu, &options.pipeline, scene)?;
        let params = parse_sets(&session.graph, &options.sets)?;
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

        let watch = if options.hot_reload {
            match Watch::new(move |paths| {
                let _ = proxy.send_event(UserEvent::FilesChanged(paths));
            }) {
                Ok(mut w) => {
                    w.set_dirs(watched_dirs(&options.pipeline, &session.graph, &session.shaders));
                    Some(w)
                }
                Err(e) => {
                    eprintln!("warning: hot reload is off: cannot watch files: {e}");
                    None
                }
            }
        } else {
            None
        };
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
            reload_error: None,
            features,
            scene_area: (1, 1),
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

    fn resize(&mut self, size: PhysicalSize<u32>) {
        if self.options.frames.is_some() {
            eprintln!("resized: {}x{}", size.width, size.height);
        }
        self.minimized = size.width == 0 || size.height == 0;
        if self.minimized {
            return;
        }
        self.config.width = size.width;
        self.config.height = size.height;
        self.surface
            .configure(&self.session.gpu.device, &self.config);
        self.window.request_redraw();
    }

    fn request(&self) -> FrameRequest {
        FrameRequest {
            view: Some(self.controls.view.clone()),
            size: render_size(self.scene_area, self.controls.render_scale),
            params: self.controls.params.clone(),
            keep_all: false,
        }
    }

    /// Re-parses, re-validates and re-compiles the pipeline, builds its GPU objects and renders
    /// one frame with them; only if all of that succeeded does it replace the running pipeline.
    fn reload(&mut self, paths: &[PathBuf]) {
        let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
        eprintln!("reload: changed {}", names.join(", "));
        let started = Instant::now();
        match self.try_reload() {
            Ok(()) => {
                let probe = match self.options.frames.and_then(|_| self.probe()) {
                    Some([r, g, b]) => format!(" centre rgb {r:.3} {g:.3} {b:.3}"),
                    None => String::new(),
                };
                eprintln!(
                    "reload: ok, swapped in the new pipeline ({:.0} ms){probe}",
                    started.elapsed().as_secs_f64() * 1e3
                );
                self.reload_error = None;
            }
            Err(e) => {
                eprintln!("reload failed; still rendering the last good pipeline:\n{e:#}");
                self.reload_error = Some(format!("{e:#}"));
            }
        }
    }

    fn try_reload(&mut self) -> Result<()> {
        let (graph, shaders) = load_pipeline(
            &self.options.pipeline,
            &self.session.gpu,
            &scene_lights(&self.session.scene),
        )?;
        let graph = Arc::new(graph);
        let mut controls = self.controls.clone();
        controls.adopt(&graph);
        let old_graph = std::mem::replace(&mut self.session.graph, graph);
        let old_shaders = std::mem::replace(&mut self.session.shaders, shaders);
        let request = FrameRequest {
            view: Some(controls.view.clone()),
            size: render_size(self.scene_area, controls.render_scale),
            params: controls.params.clone(),
            keep_all: false,
        };
        match self
            .scene_view
            .try_fresh(&self.session, &request, &mut self.egui_renderer)
        {
            Ok(()) => {
                self.controls = controls;
                if let Some(w) = &mut self.watch {
                    w.set_dirs(watched_dirs(
                        &self.options.pipeline,
                        &self.session.graph,
                        &self.session.shaders,
                    ));
                }
                Ok(())
            }
            Err(e) => {
                self.session.graph = old_graph;
                self.session.shaders = old_shaders;
                Err(e)
            }
        }
    }

    fn redraw(&mut self) -> Result<Flow> {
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
        let request = self.request();
        let rendered = self
            .scene_view
            .update(&self.session, &request, &mut self.egui_renderer);
        if rendered {
            // The image drawn this frame already shows the new texture contents, except on the
            // first frame (no texture existed when the panel was laid out).
            if shown.is_none() {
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

    /// One step of `--script`: the window calls go through winit, and where a platform sends
    /// no event for them (a minimised window keeps its size on X11 and Wayland) the viewer's
    /// `Resized` path runs with the size that Windows would report.
    fn script_step(&mut self, step: Step) {
        eprintln!("script: frame {}: {}", step.frame, step.action);
        match step.action {
            Action::Resize(w, h) => {
                // `None`: the size changes when the `Resized` event comes.
                if let Some(size) = self.window.request_inner_size(PhysicalSize::new(w, h)) {
                    self.resize(size);
                }
            }
            Action::Minimize => {
                self.window.set_minimized(true);
                self.resize(PhysicalSize::new(0, 0));
            }
            Action::Restore => {
                self.window.set_minimized(false);
                self.resize(self.window.inner_size());
            }
        }
    }

    fn log_frame(&self, rendered: bool, request: &FrameRequest) {
        let surface = format!("surface {}x{}", self.config.width, self.config.height);
        if !rendered {
            eprintln!("frame {}: {surface}, scene unchanged", self.frame);
            return;
        }
        let centre = self.probe();
        let error = self.scene_view.error.as_deref().unwrap_or("");
        let passes = self
            .scene_view
            .report
            .as_ref()
            .map(|r| format!("({}) ", crate::panel::pass_counts(r)))
            .unwrap_or_default();
        match centre {
            Some([r, g, b]) => eprintln!(
                "frame {}: {surface}, scene rendered {}x{} view {} centre rgb {r:.3} {g:.3} {b:.3} {passes}{error}",
                self.frame, request.size.0, request.size.1, self.controls.view
            ),
            None => eprintln!(
                "frame {}: {surface}, scene not rendered {error}",
                self.frame
            ),
        }
    }

    /// The mean colour at the centre of the last scene frame (scripted mode's log).
    fn probe(&self) -> Option<[f32; 3]> {
        let r = self.scene_view.renderer()?;
        let name = &r.graph().resources[r.plan().output].name;
        r.read(&self.session.gpu, name)
            .ok()
            .map(|image| centre_mean(&image))
    }

    /// Lays out the panel and the scene area; returns the scene area's rectangle in points.
    fn ui(&mut self, ui: &mut egui::Ui, texture: Option<egui::TextureId>) -> egui::Rect {
        let renderer = self.scene_view.renderer();
        let adapter = self.session.gpu.adapter.get_info().name;
        let info = panel::FrameInfo {
            report: self.scene_view.report.as_ref(),
            plan: renderer.map(|r| r.plan()),
            timestamps: self.session.gpu.timestamps,
            ui_ms: self.ui_ms,
            scene_renders: self.scene_view.renders,
            render_size: render_size(self.scene_area, self.controls.render_scale),
            adapter: &adapter,
        };
        let graph = self.session.graph.clone();
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(250.0)
            .show(ui, |ui| {
                panel::show(ui, &mut self.controls, &graph, &self.features, &info);
            });
        let mut rect = egui::Rect::NOTHING;
        egui::CentralPanel::no_frame().show(ui, |ui| {
            rect = ui.max_rect();
            let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
            match texture {
                Some(id) => {
                    ui.painter().image(
                        id,
                        rect,
                        egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                        egui::Color32::WHITE,
                    );
                }
                None => {
                    ui.painter().text(
                        rect.center(),
                        egui::Align2::CENTER_CENTER,
                        "rendering…",
                        egui::FontId::proportional(16.0),
                        egui::Color32::GRAY,
                    );
                }
            }
            self.mouse(ui, &response, rect);
            let errors: Vec<(&str, &str)> = [
                (
                    "Hot reload failed — still rendering the last good pipeline",
                    self.reload_error.as_deref(),
                ),
                ("Frame failed", self.scene_view.error.as_deref()),
            ]
            .into_iter()
            .filter_map(|(title, e)| e.map(|e| (title, e)))
            .collect();
            if !errors.is_empty() {
                let overlay = egui::UiBuilder::new().max_rect(rect.shrink(8.0));
                ui.scope_builder(overlay, |ui| {
                    egui::Frame::new()
                        .fill(egui::Color32::from_black_alpha(220))
                        .inner_margin(8.0)
                        .corner_radius(4.0)
                        .show(ui, |ui| {
                            for (title, e) in errors {
                                ui.colored_label(egui::Color32::from_rgb(255, 140, 120), title);
                                ui.label(egui::RichText::new(e).monospace());
                            }
                        });
                });
            }
        });
        rect
    }

    /// Drag rotates, shift-drag or right/middle-drag pans, the wheel zooms.
    fn mouse(&mut self, ui: &egui::Ui, response: &egui::Response, rect: egui::Rect) {
        let shift = ui.input(|i| i.modifiers.shift);
        let delta = response.drag_delta();
        let orbit = &mut self.controls.orbit;
        if response.dragged_by(egui::PointerButton::Primary) && !shift {
            orbit.rotate(-delta.x * 0.3, delta.y * 0.3);
        } else if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
            || (response.dragged_by(egui::PointerButton::Primary) && shift)
        {
            self.controls.pan(delta.x, delta.y, rect.height());
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.controls.orbit.zoom((-scroll * 0.002).exp());
            }
        }
    }

    /// Draws the panel and the scene to the surface (and, for a screenshot, to a texture).
    fn paint(&mut self, mut output: egui::FullOutput, screenshot: Option<&Path>) -> Result<()> {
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

    /// The surface's next texture, or `None` for a frame that cannot be shown (occluded, timed
    /// out, outdated or lost: the surface is reconfigured or recreated for the next frame).
    fn acquire(&mut self) -> Option<wgpu::SurfaceTexture> {
        let device = &self.session.gpu.device;
        if std::mem::take(&mut self.needs_configure) {
            let size = self.window.inner_size();
            if size.width == 0 || size.height == 0 {
                return None;
            }
            self.config.width = size.width;
            self.config.height = size.height;
            self.surface.configure(device, &self.config);
        }
        let texture = self.surface.get_current_texture();
        if self.options.frames.is_some() {
            let kind = match &texture {
                wgpu::CurrentSurfaceTexture::Success(_) => None,
                wgpu::CurrentSurfaceTexture::Suboptimal(_) => Some("suboptimal"),
                wgpu::CurrentSurfaceTexture::Timeout => Some("timeout"),
                wgpu::CurrentSurfaceTexture::Occluded => Some("occluded"),
                wgpu::CurrentSurfaceTexture::Outdated => Some("outdated"),
                wgpu::CurrentSurfaceTexture::Lost => Some("lost"),
                wgpu::CurrentSurfaceTexture::Validation => Some("validation"),
            };
            if let Some(kind) = kind {
                eprintln!("surface texture: {kind}");
            }
        }
        match texture {
            wgpu::CurrentSurfaceTexture::Success(t) => Some(t),
            wgpu::CurrentSurfaceTexture::Suboptimal(t) => {
                // Shown as is; the next frame gets a surface that matches the window again.
                self.window.request_redraw();
                self.needs_configure = true;
                Some(t)
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                self.repaint_at = Some(Instant::now() + Duration::from_millis(100));
                None
            }
            wgpu::CurrentSurfaceTexture::Outdated => {
                self.surface.configure(device, &self.config);
                self.window.request_redraw();
                None
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                match self
                    .session
                    .gpu
                    .instance
                    .create_surface(self.window.clone())
                {
                    Ok(surface) => {
                        surface.configure(device, &self.config);
                        self.surface = surface;
                    }
                    Err(e) => {
                        eprintln!("warning: the surface was lost and cannot be recreated: {e}")
                    }
                }
                self.window.request_redraw();
                None
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                eprintln!("warning: acquiring the surface texture raised a validation error");
                self.repaint_at = Some(Instant::now() + Duration::from_millis(100));
                None
            }
        }
    }
}
/// `name=value` assignments against the pipeline's parameters.
fn parse_sets(graph: &Graph, sets: &[String]) -> Result<ParamValues> {
    let decls = &graph.loaded.pipeline.parameters;
    let mut values = ParamValues::defaults(decls);
    for arg in sets {
        values
            .set_assignment(decls, arg)
            .with_context(|| format!("--set {arg}"))?;
    }
    Ok(values)
}

/// The directories of the pipeline file and of every file it extends, of its shaders and of every
/// module they import.
fn watched_dirs(
    pipeline: &Path,
    graph: &Graph,
    shaders: &bounce_shader::PipelineShaders,
) -> BTreeSet<PathBuf> {
    let mut files = vec![pipeline.to_owned()];
    files.extend(graph.loaded.files().into_iter().map(Path::to_owned));
    files.extend(shaders.files());
    files
        .iter()
        .filter_map(|f| f.parent())
        .map(|d| {
            let d = if d.as_os_str().is_empty() {
                Path::new(".")
            } else {
                d
            };
            std::fs::canonicalize(d).unwrap_or_else(|_| d.to_owned())
        })
        .collect()
}

/// The mean colour of the central quarter of an image (the scripted mode's log).
fn centre_mean(image: &bounce_gpu::ImageF32) -> [f32; 3] {
    let (w, h) = (image.width, image.height);
    let mut sum = [0.0f64; 3];
    let mut n = 0u32;
    for y in h / 4..(3 * h / 4).max(h / 4 + 1) {
        for x in w / 4..(3 * w / 4).max(w / 4 + 1) {
            if let Some(p) = image.get(x, y) {
                for c in 0..3 {
                    sum[c] += f64::from(p[c]);
                }
                n += 1;
            }
        }
    }
    let n = f64::from(n.max(1));
    [
        (sum[0] / n) as f32,
        (sum[1] / n) as f32,
        (sum[2] / n) as f32,
    ]
}
