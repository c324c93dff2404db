//! Picking and dragging objects in the scene view. A click selects the object under the cursor
//! (the Objects panel shows it); a Ctrl-drag (Cmd on macOS) that starts on an object moves it
//! in the plane through the grabbed point parallel to the image, so that point stays under the
//! cursor. A plain drag still orbits: in a Cornell box every pixel shows some object (the box
//! is one), so "drag on an object moves it" would leave nowhere to orbit from.
//!
//! The mouse (once [`crate::gesture`] has read egui's pointer) and the scripted `drag=` step
//! call the same three methods ([`Viewer::begin_drag`], [`Viewer::drag_to`],
//! [`Viewer::end_drag`]): the scripted viewer test covers what a Ctrl-drag does to the scene,
//! the gesture tests how one is recognised.

use crate::controls::render_size;
use crate::gesture::{self, ObjectGesture};
use crate::pick::{self, Ray};
use crate::viewer::Viewer;
use bounce_scene::glam::{Vec2, Vec3};
use std::fmt;

/// An object held by a drag.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Held {
    pub(crate) name: String,
    /// The object's translation when the drag began: each step sets `start + offset` rather
    /// than adding deltas, so a long drag does not accumulate rounding.
    start: Vec3,
    /// The point of the object that was under the cursor; it follows the cursor.
    grabbed: Vec3,
    /// The camera's view direction at the start: the normal of the plane the object moves in.
    normal: Vec3,
}

/// A Ctrl-drag in progress: it holds an object, or it started on nothing and does nothing
/// (rather than turning into an orbit halfway).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Grab {
    Object(Held),
    Nothing,
}

/// Why a point picked nothing (the scripted log says which).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Miss {
    /// The point is not on the scene view.
    OutsideView,
    /// No ray could be made: no image yet, or a camera that cannot render.
    NoRay,
    /// The ray hits no object.
    NoObject,
    /// The object hit has no entry in the Objects panel (cannot happen for a loaded scene).
    NotEditable,
}

impl fmt::Display for Miss {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Miss::OutsideView => "the point is outside the scene view",
            Miss::NoRay => "no camera ray through the point",
            Miss::NoObject => "no object under the point",
            Miss::NotEditable => "the object is not in the Objects panel",
        })
    }
}

/// What a point picked: the object and the hit point on it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Picked {
    pub(crate) name: String,
    pub(crate) point: Vec3,
}

impl Viewer {
    /// The ray through `pos` (window coordinates in egui points) with the camera and aspect of
    /// the image the scene view shows, or why there is none.
    fn ray_at(&self, pos: egui::Pos2) -> Result<Ray, Miss> {
        let rect = self.scene_rect;
        if !rect.is_positive() {
            return Err(Miss::NoRay);
        }
        let uv = (pos - rect.min) / rect.size();
        let uv = Vec2::new(uv.x, uv.y);
        let size = render_size(self.scene_area, self.controls.render_scale);
        let aspect = size.0 as f32 / size.1.max(1) as f32;
        let camera = self.controls.camera();
        Ray::through_image(&camera, aspect, self.session.scene.bounds.as_ref(), uv)
            .ok_or(Miss::NoRay)
    }

    /// The object under `pos` and where the ray meets it.
    pub(crate) fn pick_at(&self, pos: egui::Pos2) -> Result<Picked, Miss> {
        if !self.scene_rect.contains(pos) {
            return Err(Miss::OutsideView);
        }
        let ray = self.ray_at(pos)?;
        let scene = &self.session.scene;
        let targets = pick::scene_targets(scene, self.controls.objects.time);
        let hit = pick::nearest(&targets, &ray).ok_or(Miss::NoObject)?;
        let name = scene
            .objects
            .get(hit.index)
            .map(|o| o.name.clone())
            .ok_or(Miss::NotEditable)?;
        Ok(Picked {
            name,
            point: hit.point,
        })
    }

    /// A click: the object under `pos` becomes the one the Objects panel shows.
    pub(crate) fn select_at(&mut self, pos: egui::Pos2) -> Result<Picked, Miss> {
        let picked = self.pick_at(pos)?;
        let objects = &mut self.controls.objects;
        objects.selected = objects
            .edits
            .iter()
            .position(|e| e.name == picked.name)
            .ok_or(Miss::NotEditable)?;
        Ok(picked)
    }

    /// Starts a drag at `pos`: holds the object under it, or nothing.
    pub(crate) fn begin_drag(&mut self, pos: egui::Pos2) -> Result<Picked, Miss> {
        self.grab = Some(Grab::Nothing);
        let picked = self.select_at(pos)?;
        let objects = &self.controls.objects;
        let start = objects
            .edits
            .get(objects.selected)
            .map(|e| e.translation)
            .ok_or(Miss::NotEditable)?;
        self.grab = Some(Grab::Object(Held {
            name: picked.name.clone(),
            start,
            grabbed: picked.point,
            normal: self.controls.camera().forward(),
        }));
        Ok(picked)
    }

    /// Moves the held object so that its grabbed point is under `pos`; returns its new
    /// translation, `None` when nothing is held or the cursor's ray misses the plane.
    pub(crate) fn drag_to(&mut self, pos: egui::Pos2) -> Option<Vec3> {
        let Some(Grab::Object(held)) = &self.grab else {
            return None;
        };
        let ray = self.ray_at(pos).ok()?;
        let under = ray.meets_plane(held.grabbed, held.normal)?;
        let to = held.start + (under - held.grabbed);
        if !to.is_finite() {
            return None;
        }
        let name = held.name.clone();
        self.controls.objects.move_to(&name, to).then_some(to)
    }

    pub(crate) fn end_drag(&mut self) {
        self.grab = None;
    }

    /// The scene view's mouse gestures on objects ([`gesture::read`]); returns whether a
    /// Ctrl-drag owns the pointer this frame (then the camera does not move).
    pub(crate) fn object_gestures(&mut self, ui: &egui::Ui, response: &egui::Response) -> bool {
        let holding = self.grab.is_some();
        for g in gesture::read(ui, response, holding) {
            // What a gesture picked or missed matters only to the scripted log; a click or a
            // Ctrl-drag on nothing simply does nothing.
            match g {
                ObjectGesture::Select(pos) => drop(self.select_at(pos)),
                ObjectGesture::Begin(pos) => drop(self.begin_drag(pos)),
                ObjectGesture::DragTo(pos) => drop(self.drag_to(pos)),
                ObjectGesture::End => self.end_drag(),
            }
        }
        holding || self.grab.is_some()
    }
}
