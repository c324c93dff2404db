//! What the panel and the mouse change: pipeline parameters, the view, and the scene's light
//! and camera (scene state, not pipeline parameters), plus the internal render scale.

use crate::light_controls::LightEdit;
use crate::object_controls::ObjectControls;
use bounce_graph::{Graph, ParamValues};
use bounce_scene::glam::Vec3;
use bounce_scene::{Camera, Orbit, Scene};

#[derive(Debug, Clone, PartialEq)]
pub struct Controls {
    pub params: ParamValues,
    pub view: String,
    pub orbit: Orbit,
    pub fov_y_degrees: f32,
    pub up: Vec3,
    /// One per scene light, in the scene's order.
    pub lights: Vec<LightEdit>,
    /// What [`Controls::apply_to_scene`] last wrote of each light (`None`: nothing yet).
    written_lights: Vec<Option<LightEdit>>,
    /// The light the panel shows (an index into `lights`).
    pub selected_light: usize,
    /// The scene renders at this fraction of the area it is shown in.
    pub render_scale: f32,
    /// The scene's objects and the time their animations stand at.
    pub objects: ObjectControls,
    /// Submit each pass alone and time it by the wall clock (the frame then waits for the
    /// GPU): what the Frame section shows where this device's timestamps do not measure passes.
    pub time_each_pass: bool,
}

impl Controls {
    pub const MIN_RENDER_SCALE: f32 = 0.1;
    pub const MAX_RENDER_SCALE: f32 = 1.0;

    pub fn new(graph: &Graph, scene: &Scene, params: ParamValues, view: String) -> Controls {
        let lights = scene.lights.iter().map(LightEdit::from_light).collect();
        Controls {
            params,
            view: if graph.view(&view).is_some() {
                view
            } else {
                graph.default_view().unwrap_or_default().to_owned()
            },
            orbit: Orbit::from_camera(&scene.camera),
            fov_y_degrees: scene.camera.fov_y_degrees,
            up: scene.camera.up,
            lights,
            written_lights: Vec::new(),
            selected_light: 0,
            render_scale: 0.5,
            objects: ObjectControls::new(scene),
            time_each_pass: false,
        }
    }

    pub fn camera(&self) -> Camera {
        self.orbit.clamped().to_camera(self.fov_y_degrees, self.up)
    }

    /// Writes the camera and the lights whose controls changed since they were last written
    /// into the scene (they are its state); returns the lights it wrote. An animated light
    /// written so rests where the animation takes it to the controls' values (the animation
    /// goes on from there).
    pub fn apply_to_scene(&mut self, scene: &mut Scene) -> Vec<usize> {
        let camera = self.camera();
        if camera.validate().is_ok() {
            scene.camera = camera;
        }
        self.written_lights.resize(self.lights.len(), None);
        let mut wrote = Vec::new();
        for (i, (edit, light)) in self.lights.iter().zip(scene.lights.iter_mut()).enumerate() {
            if self.written_lights[i].as_ref() != Some(edit) {
                edit.apply(light);
                self.written_lights[i] = Some(edit.clone());
                wrote.push(i);
            }
        }
        for &i in &wrote {
            scene.rest_light_where_it_stands(i);
        }
        wrote
    }

    /// The animated lights' controls follow where the scene's animations put them (after
    /// [`crate::object_controls::ObjectControls::apply`] placed the scene), so the panel shows
    /// them and writes nothing back.
    pub fn follow_animated_lights(&mut self, scene: &Scene) {
        self.written_lights.resize(self.lights.len(), None);
        for animated in &scene.animated_lights {
            let (Some(edit), Some(light)) = (
                self.lights.get_mut(animated.index),
                scene.lights.get(animated.index),
            ) else {
                continue;
            };
            *edit = LightEdit::from_light(light);
            self.written_lights[animated.index] = Some(edit.clone());
        }
    }

    /// Pans the orbit's target in the view plane by a drag of `(dx, dy)` pixels in a view
    /// `height` pixels tall (the target follows the mouse).
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        let camera = self.camera();
        let forward = camera.forward();
        let right = forward.cross(camera.up).normalize_or_zero();
        let up = right.cross(forward).normalize_or_zero();
        let half_fov = (self.fov_y_degrees.to_radians() * 0.5).tan();
        let world_per_pixel = 2.0 * self.orbit.distance * half_fov / height.max(1.0);
        let moved = self.orbit.target + (-right * dx + up * dy) * world_per_pixel;
        if moved.is_finite() {
            self.orbit.target = moved;
        }
    }

    /// Carries values over to a reloaded pipeline: parameters that still exist and still accept
    /// their value keep it, the others take the new defaults; an unknown view becomes the default.
    pub fn adopt(&mut self, graph: &Graph) {
        let decls = &graph.loaded.pipeline.parameters;
        let mut params = ParamValues::defaults(decls);
        for (name, value) in self.params.iter() {
            let _ = params.set_text(decls, name, &value.to_string());
        }
        self.params = params;
        if graph.view(&self.view).is_none() {
            self.view = graph.default_view().unwrap_or_default().to_owned();
        }
    }
}

/// The size the scene renders at for a display area of `area` pixels.
pub fn render_size(area: (u32, u32), scale: f32) -> (u32, u32) {
    let scale = if scale.is_finite() {
        scale.clamp(Controls::MIN_RENDER_SCALE, Controls::MAX_RENDER_SCALE)
    } else {
        1.0
    };
    let s = |v: u32| ((v as f32 * scale).round() as u32).max(1);
    (s(area.0), s(area.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn render_size_is_never_zero_and_clamps_the_scale() {
        assert_eq!(render_size((0, 0), 0.5), (1, 1));
        assert_eq!(render_size((100, 50), 0.5), (50, 25));
        assert_eq!(render_size((100, 50), 7.0), (100, 50));
        assert_eq!(render_size((100, 50), f32::NAN), (100, 50));
        assert_eq!(render_size((100, 100), 0.0), (10, 10));
    }
}
