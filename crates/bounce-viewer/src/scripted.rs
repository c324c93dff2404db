//! The scripted mode (`--frames N`): window steps at given frames, one log line per frame and
//! the centre colour of the scene, which the viewer tests read.

use crate::script::{Action, LightTarget, Step};
use crate::viewer::Viewer;
use bounce_session::session::FrameRequest;
use winit::dpi::PhysicalSize;

impl Viewer {
    /// One step of `--script`: the window calls go through winit, and where a platform sends
    /// no event for them (a minimised window keeps its size on X11 and Wayland) the viewer's
    /// `Resized` path runs with the size that Windows would report.
    pub(crate) fn script_step(&mut self, step: Step) {
        eprintln!("script: frame {}: {}", step.frame, step.action);
        match step.action {
            Action::Move { object, to } => {
                // The names were checked against the scene when the script was read.
                self.controls.objects.move_to(&object, to.into());
            }
            Action::Light { light, to } => self.scripted_light(&light, to),
            Action::Drag { from, to } => self.scripted_drag(from, to),
            Action::Play => self.controls.objects.set_playing(true),
            Action::Pause => self.controls.objects.set_playing(false),
            Action::TimePasses => self.controls.time_each_pass = true,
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

    /// `light=`: the light's sliders set as a user would set them (the names and kinds were
    /// checked against the scene when the script was read).
    fn scripted_light(&mut self, name: &str, to: LightTarget) {
        let scene = &self.session.scene;
        let Some(i) = scene.lights.iter().position(|l| l.name() == name) else {
            return;
        };
        let Some(edit) = self.controls.lights.get_mut(i) else {
            return;
        };
        match to {
            LightTarget::Aim([yaw, pitch]) => edit.set_aim(yaw, pitch),
            LightTarget::Position(p) => edit.set_position(p.into()),
        };
        self.controls.selected_light = i;
    }

    /// `drag=`: the mouse's Ctrl-drag, pressed at one pixel's centre and released at another's
    /// (the log says what it picked and where the object went).
    fn scripted_drag(&mut self, from: [f32; 2], to: [f32; 2]) {
        let ppp = self.pixels_per_point;
        let at = |p: [f32; 2]| egui::pos2((p[0] + 0.5) / ppp, (p[1] + 0.5) / ppp);
        match self.begin_drag(at(from)) {
            Err(miss) => eprintln!("drag: picked nothing ({miss})"),
            Ok(picked) => {
                let p = picked.point;
                eprintln!(
                    "drag: picked {} at ({:.1}, {:.1}, {:.1})",
                    picked.name, p.x, p.y, p.z
                );
                match self.drag_to(at(to)) {
                    Some(t) => eprintln!(
                        "drag: {} moved to ({:.1}, {:.1}, {:.1})",
                        picked.name, t.x, t.y, t.z
                    ),
                    None => eprintln!("drag: {} stays (no place under the end point)", picked.name),
                }
            }
        }
        self.end_drag();
    }

    pub(crate) fn log_frame(&self, rendered: bool, request: &FrameRequest) {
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
    pub(crate) fn probe(&self) -> Option<[f32; 3]> {
        let r = self.scene_view.renderer()?;
        let name = &r.graph().resources[r.plan().output].name;
        r.read(&self.session.gpu, name)
            .ok()
            .map(|image| centre_mean(&image))
    }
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
