//! The panel's objects: pick one of the scene's objects, move, turn or scale it, and play or
//! pause the animations. A change is written into the scene ([`Scene::place_at`], which keeps
//! the CPU's world mesh and bounds up to date); the scene view hands the renderer the objects'
//! new transforms, and the passes that see the moved object rerun.

use bounce_scene::glam::{EulerRot, Quat, Vec3};
use bounce_scene::{Scene, SceneError, Transform};

/// One object as the panel edits it: its own transform, the rotation in the scene file's Euler
/// degrees (about world x, then y, then z), so that the numbers shown are the ones a user writes.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectEdit {
    pub name: String,
    pub translation: Vec3,
    pub rotation_degrees: Vec3,
    pub scale: Vec3,
    pub animated: bool,
}

impl ObjectEdit {
    fn transform(&self) -> Transform {
        let r = self.rotation_degrees * (std::f32::consts::PI / 180.0);
        Transform {
            translation: self.translation,
            rotation: Quat::from_euler(EulerRot::ZYX, r.z, r.y, r.x),
            scale: self.scale,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct ObjectControls {
    pub edits: Vec<ObjectEdit>,
    /// The object the panel shows (an index into `edits`).
    pub selected: usize,
    /// Whether the animations advance with the wall clock.
    pub playing: bool,
    /// The scene's time in seconds: where the animations stand.
    pub time: f32,
    /// Something changed since the scene was last placed.
    changed: bool,
    /// Whether any of the scene's lights has an animation (played with the objects').
    lights_animated: bool,
}

/// The smallest and largest scale the panel allows on an axis (the scene file refuses zero).
const SCALE_RANGE: std::ops::RangeInclusive<f32> = 1e-3..=1e3;

impl ObjectControls {
    pub fn new(scene: &Scene) -> ObjectControls {
        let edits = scene
            .objects
            .iter()
            .map(|o| {
                let (z, y, x) = o.transform.rotation.to_euler(EulerRot::ZYX);
                ObjectEdit {
                    name: o.name.clone(),
                    translation: o.transform.translation,
                    rotation_degrees: Vec3::new(x, y, z) * (180.0 / std::f32::consts::PI),
                    scale: o.transform.scale,
                    animated: o.animation.is_some(),
                }
            })
            .collect();
        ObjectControls {
            edits,
            selected: 0,
            playing: false,
            time: scene.time,
            changed: false,
            lights_animated: !scene.animated_lights.is_empty(),
        }
    }

    /// A scene of one unanimated mesh (any scene written before objects existed) has nothing
    /// for the panel to show.
    pub fn worth_showing(&self) -> bool {
        self.edits.len() > 1 || self.any_animated()
    }

    /// Whether anything plays: an animated object or an animated light.
    pub fn any_animated(&self) -> bool {
        self.lights_animated || self.edits.iter().any(|e| e.animated)
    }

    /// Moves the object named `name` to `translation` (the scripted form of a drag); false when
    /// there is no such object.
    pub fn move_to(&mut self, name: &str, translation: Vec3) -> bool {
        let Some(i) = self.edits.iter().position(|e| e.name == name) else {
            return false;
        };
        self.edits[i].translation = translation;
        self.selected = i;
        self.changed = true;
        true
    }

    pub fn set_playing(&mut self, playing: bool) {
        self.playing = playing;
    }

    /// Advances the animations by `dt` seconds while they play.
    pub fn advance(&mut self, dt: f32) {
        if self.playing && self.any_animated() && dt.is_finite() && dt > 0.0 {
            self.time += dt;
            self.changed = true;
        }
    }

    /// Writes the edited transforms into `scene` and places its objects at the current time, if
    /// anything changed; returns whether it did.
    pub fn apply(&mut self, scene: &mut Scene) -> Result<bool, SceneError> {
        if !self.changed {
            return Ok(false);
        }
        self.changed = false;
        for (edit, object) in self.edits.iter().zip(scene.objects.iter_mut()) {
            object.transform = edit.transform();
        }
        scene.place_at(self.time)?;
        Ok(true)
    }

    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let names: Vec<String> = self.edits.iter().map(|e| e.name.clone()).collect();
        let Some(current) = names.get(self.selected) else {
            return;
        };
        egui::ComboBox::from_label("Object")
            .selected_text(current.as_str())
            .show_ui(ui, |ui| {
                for (i, name) in names.iter().enumerate() {
                    ui.selectable_value(&mut self.selected, i, name);
                }
            });
        let edit = &mut self.edits[self.selected];
        let mut changed = false;
        changed |= vec3_row(ui, "Position", &mut edit.translation, 1.0, None);
        changed |= vec3_row(ui, "Rotation (°)", &mut edit.rotation_degrees, 0.5, None);
        changed |= vec3_row(ui, "Scale", &mut edit.scale, 0.01, Some(SCALE_RANGE));
        self.changed |= changed;
        if self.any_animated() {
            ui.horizontal(|ui| {
                ui.checkbox(&mut self.playing, "Play animations");
                ui.label(format!("t = {:.2} s", self.time));
            });
        }
    }
}

/// Three drag values on one row; returns whether one changed.
fn vec3_row(
    ui: &mut egui::Ui,
    label: &str,
    v: &mut Vec3,
    speed: f32,
    range: Option<std::ops::RangeInclusive<f32>>,
) -> bool {
    ui.horizontal(|ui| {
        let mut changed = false;
        for c in [&mut v.x, &mut v.y, &mut v.z] {
            let mut drag = egui::DragValue::new(c).speed(speed);
            if let Some(r) = range.clone() {
                drag = drag.range(r);
            }
            changed |= ui.add(drag).changed();
        }
        ui.label(label);
        changed
    })
    .inner
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> Scene {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../assets/scenes/cornell_box_cubes.ron");
        Scene::load(&path).expect("the shipped scene loads")
    }

    #[test]
    fn the_panel_reads_the_scene_files_angles_back() {
        let scene = scene();
        let controls = ObjectControls::new(&scene);
        for (edit, object) in controls.edits.iter().zip(&scene.objects) {
            let back = edit.transform();
            assert!(
                back.rotation.dot(object.transform.rotation).abs() > 1.0 - 1e-6,
                "{}: {:?} against {:?}",
                edit.name,
                back.rotation,
                object.transform.rotation
            );
            assert_eq!(back.translation, object.transform.translation);
        }
        assert!(controls.worth_showing());
    }

    #[test]
    fn a_move_places_the_object_and_only_then_the_scene_changes() {
        let mut scene = scene();
        let mut controls = ObjectControls::new(&scene);
        assert!(
            !controls.apply(&mut scene).expect("places"),
            "nothing changed"
        );
        let before = scene.bounds.expect("bounds");
        let name = scene.objects[1].name.clone();
        assert!(controls.move_to(&name, Vec3::new(0.0, 5000.0, 0.0)));
        assert!(!controls.move_to("no such object", Vec3::ZERO));
        assert!(controls.apply(&mut scene).expect("places"));
        assert_eq!(scene.objects[1].transform.translation.y, 5000.0);
        let after = scene.bounds.expect("bounds");
        assert!(
            after.max.y > before.max.y + 4000.0,
            "the world's bounds follow the moved object: {after:?}"
        );
    }

    #[test]
    fn animations_advance_only_while_playing() {
        let mut scene = scene();
        let mut controls = ObjectControls::new(&scene);
        controls.advance(1.0);
        assert!(!controls.apply(&mut scene).expect("places"), "paused");
        let at_rest = scene.mesh.positions.clone();
        controls.set_playing(true);
        controls.advance(1.0);
        assert_eq!(controls.time, 1.0);
        assert!(controls.apply(&mut scene).expect("places"));
        assert_ne!(scene.mesh.positions, at_rest, "the spinning cubes turned");
        assert_eq!(
            scene.mesh.positions,
            scene.world_geometry_at(1.0).expect("bakes").mesh.positions,
            "the scene as at one second"
        );
    }
}
