//! The frame's layout: the panel on the left, the scene in the centre (with the error overlay),
//! and what the mouse does over the scene.

use crate::controls::render_size;
use crate::panel;
use crate::viewer::Viewer;

impl Viewer {
    /// Lays out the panel and the scene area; returns the scene area's rectangle in points.
    pub(crate) fn ui(&mut self, ui: &mut egui::Ui, texture: Option<egui::TextureId>) -> egui::Rect {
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
                panel::show(
                    ui,
                    &mut self.controls,
                    &mut self.effects,
                    &graph,
                    &self.features,
                    &info,
                );
            });
        let mut rect = egui::Rect::NOTHING;
        egui::CentralPanel::no_frame().show(ui, |ui| {
            rect = ui.max_rect();
            self.scene_rect = rect;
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

    /// A click selects the object under it, Ctrl-drag moves it ([`crate::object_drag`]); drag
    /// rotates, shift-drag or right/middle-drag pans, the wheel zooms.
    pub(crate) fn mouse(&mut self, ui: &egui::Ui, response: &egui::Response, rect: egui::Rect) {
        // The camera stays put while an object is dragged: the drag's plane is fixed to it.
        let holding = self.object_gestures(ui, response);
        let shift = ui.input(|i| i.modifiers.shift);
        let delta = response.drag_delta();
        let orbit = &mut self.controls.orbit;
        let dragged = |button| !holding && response.dragged_by(button);
        if dragged(egui::PointerButton::Primary) && !shift {
            orbit.rotate(-delta.x * 0.3, delta.y * 0.3);
        } else if dragged(egui::PointerButton::Secondary)
            || dragged(egui::PointerButton::Middle)
            || (dragged(egui::PointerButton::Primary) && shift)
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
}
