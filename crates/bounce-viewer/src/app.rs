//! The window's event loop: creates the [`Viewer`] once the window system is ready and hands
//! it the window's events.

use crate::effects::{AutoEffects, EffectsState};
use crate::script::{self, Step};
use crate::viewer::Viewer;
use anyhow::{Context, Result, bail};
use bounce_scene::Scene;
use std::path::PathBuf;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::window::WindowId;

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
    /// Start with the Effects section's auto on, at this budget in seed frames (`--effects
    /// auto --budget-x F`).
    pub effects_budget: Option<f64>,
}

pub(crate) enum UserEvent {
    FilesChanged(Vec<PathBuf>),
}

/// Scripted frames are paced at about 60 per second so a long run does not spin a core.
pub(crate) const SCRIPTED_FRAME: Duration = Duration::from_millis(16);

/// Opens the window and runs until it is closed (or, scripted, until the last frame).
pub fn run(options: ViewerOptions, scene: Scene) -> Result<()> {
    run_with(options, scene, None)
}

/// [`run`] with the estimates and choice of `--effects auto` for the Effects section.
pub fn run_with(
    options: ViewerOptions,
    scene: Scene,
    effects: Option<Box<dyn AutoEffects>>,
) -> Result<()> {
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
    for step in &script {
        check_names(&step.action, &scene)?;
    }
    let event_loop = EventLoop::<UserEvent>::with_user_event()
        .build()
        .context("opening the window system (is DISPLAY or WAYLAND_DISPLAY set?)")?;
    let mut app = App {
        options,
        script,
        scene: Some(scene),
        effects,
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
    /// `--effects auto`'s hook until the window exists, then the viewer's.
    effects: Option<Box<dyn AutoEffects>>,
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
                viewer.effects = EffectsState::new(
                    self.effects.take(),
                    &self.options.sets,
                    self.options.effects_budget,
                );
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

pub(crate) enum Flow {
    Continue,
    Exit,
}

/// A script's object and light names are the scene's, and a light step gives what the light's
/// kind has (a sun no position, a point light no aim).
fn check_names(action: &script::Action, scene: &Scene) -> Result<()> {
    match action {
        script::Action::Move { object, .. } if scene.object(object).is_none() => {
            let names: Vec<&str> = scene.objects.iter().map(|o| o.name.as_str()).collect();
            bail!(
                "--script: the scene has no object `{object}` (it has: {})",
                names.join(", ")
            );
        }
        script::Action::Light { light, to } => {
            let Some(found) = scene.lights.iter().find(|l| l.name() == light.as_str()) else {
                let names: Vec<&str> = scene.lights.iter().map(|l| l.name()).collect();
                bail!(
                    "--script: the scene has no light `{light}` (it has: {})",
                    names.join(", ")
                );
            };
            let fits = match to {
                script::LightTarget::Aim(_) => found.kind() != bounce_scene::LightKind::Point,
                script::LightTarget::Position(_) => {
                    found.kind() != bounce_scene::LightKind::Directional
                }
            };
            if !fits {
                bail!(
                    "--script `{action}`: a {} light takes {}",
                    found.kind().as_str(),
                    match found.kind() {
                        bounce_scene::LightKind::Directional => "yaw,pitch (it has no position)",
                        _ => "x,y,z (it has no aim)",
                    }
                );
            }
            Ok(())
        }
        _ => Ok(()),
    }
}
