//! The control panel. Pipeline parameters are generated from the pipeline's `parameters` (a new
//! parameter in the RON file is a new widget), grouped by their `group` and greyed out while their
//! `active_if` is false; the light and camera are the scene's; the frame section reports what the
//! last GPU frame did.

use crate::controls::Controls;
use crate::effects::EffectsState;
use crate::light_controls::{Aim, LightEdit, Strength};
use bounce_gpu::{FrameReport, TimeSource};
use bounce_graph::conditions::{Features, evaluate};
use bounce_graph::plan::format_bytes;
use bounce_graph::{Graph, ParamValue, Parameter, Plan};
use bounce_scene::Orbit;
use bounce_scene::glam::Vec3;

/// What the frame section shows.
pub struct FrameInfo<'a> {
    pub report: Option<&'a FrameReport>,
    pub plan: Option<&'a Plan>,
    pub timestamps: bool,
    pub ui_ms: f64,
    pub scene_renders: u64,
    pub render_size: (u32, u32),
    pub adapter: &'a str,
}

pub fn show(
    ui: &mut egui::Ui,
    controls: &mut Controls,
    effects: &mut EffectsState,
    graph: &Graph,
    features: &Features,
    frame: &FrameInfo,
) {
    egui::ScrollArea::vertical().show(ui, |ui| {
        if !controls.lights.is_empty() {
            // The graph's lights are the scene's, in its order, with their names.
            let names: Vec<String> = graph
                .lights
                .iter()
                .map(|l| format!("{} ({})", l.name, l.kind.as_str()))
                .collect();
            section(ui, "Light", |ui| light_section(ui, controls, &names));
        }
        section(ui, "Camera", |ui| camera_widgets(ui, &mut controls.orbit));
        if controls.objects.worth_showing() {
            section(ui, "Objects", |ui| controls.objects.ui(ui));
        }
        let decls = &graph.loaded.pipeline.parameters;
        if crate::effects::CHOSEN.iter().all(|n| decls.contains_key(n)) {
            section(ui, "Effects", |ui| effects.ui(ui));
        }
        parameter_sections(ui, controls, graph, features);
        section(ui, "Debug view", |ui| {
            for (name, view) in graph.loaded.pipeline.views.iter() {
                let label = if view.label.is_empty() {
                    name
                } else {
                    view.label.as_str()
                };
                ui.radio_value(&mut controls.view, name.to_owned(), label);
            }
        });
        section(ui, "Viewer", |ui| {
            ui.add(
                egui::Slider::new(
                    &mut controls.render_scale,
                    Controls::MIN_RENDER_SCALE..=Controls::MAX_RENDER_SCALE,
                )
                .text("Render scale"),
            );
            ui.label(format!(
                "rendering at {}x{}",
                frame.render_size.0, frame.render_size.1
            ));
        });
        section(ui, "Frame", |ui| {
            // Waits for each pass: slower, but a measurement on any device
            // (docs/backends.md#timings).
            ui.checkbox(
                &mut controls.time_each_pass,
                "Time each pass alone (wall clock)",
            );
            frame_widgets(ui, graph, frame)
        });
    });
}

fn section(ui: &mut egui::Ui, title: &str, add: impl FnOnce(&mut egui::Ui)) {
    egui::CollapsingHeader::new(title)
        .id_salt(("viewer section", title))
        .default_open(true)
        .show(ui, add);
}

/// A section of pipeline parameters: its own id space, so a group may share a title with one
/// of the viewer's sections.
fn group_section(ui: &mut egui::Ui, title: &str, add: impl FnOnce(&mut egui::Ui)) {
    egui::CollapsingHeader::new(title)
        .id_salt(("parameter group", title))
        .default_open(true)
        .show(ui, add);
}

/// The selected light's widgets, with a choice of light when the scene has several.
fn light_section(ui: &mut egui::Ui, controls: &mut Controls, names: &[String]) {
    let count = controls.lights.len();
    controls.selected_light = controls.selected_light.min(count.saturating_sub(1));
    if count > 1 {
        let name = |i: usize| {
            names
                .get(i)
                .cloned()
                .unwrap_or_else(|| format!("light {i}"))
        };
        egui::ComboBox::from_id_salt("viewer light")
            .selected_text(name(controls.selected_light))
            .show_ui(ui, |ui| {
                for i in 0..count {
                    ui.selectable_value(&mut controls.selected_light, i, name(i));
                }
            });
    }
    let Some(light) = controls.lights.get_mut(controls.selected_light) else {
        return;
    };
    match light {
        LightEdit::Directional { towards, strength } => {
            aim_widgets(ui, towards);
            strength_widgets(ui, strength, LightEdit::MAX_IRRADIANCE, "Intensity (W/m²)");
        }
        LightEdit::Spot {
            position,
            aim,
            strength,
            outer_deg,
            inner_deg,
        } => {
            position_widgets(ui, position);
            aim_widgets(ui, aim);
            strength_widgets(ui, strength, LightEdit::MAX_INTENSITY, "Intensity (W/sr)");
            ui.add(
                egui::Slider::new(outer_deg, LightEdit::MIN_CONE_DEG..=LightEdit::MAX_CONE_DEG)
                    .text("Cone (°)"),
            );
            ui.add(egui::Slider::new(inner_deg, 0.0..=*outer_deg).text("Core (°)"));
        }
        LightEdit::Point { position, strength } => {
            position_widgets(ui, position);
            strength_widgets(ui, strength, LightEdit::MAX_INTENSITY, "Intensity (W/sr)");
        }
    }
}

fn aim_widgets(ui: &mut egui::Ui, aim: &mut Aim) {
    ui.add(egui::Slider::new(&mut aim.yaw_deg, -180.0..=180.0).text("Yaw (°)"));
    ui.add(egui::Slider::new(&mut aim.pitch_deg, -90.0..=90.0).text("Pitch (°)"));
}

fn position_widgets(ui: &mut egui::Ui, position: &mut Vec3) {
    ui.horizontal(|ui| {
        ui.label("Position");
        for c in position.as_mut() {
            ui.add(egui::DragValue::new(c).speed(1.0));
        }
    });
}

fn strength_widgets(ui: &mut egui::Ui, strength: &mut Strength, max: f32, label: &str) {
    ui.horizontal(|ui| {
        ui.color_edit_button_rgb(&mut strength.colour);
        ui.label("Colour");
    });
    ui.add(
        egui::Slider::new(&mut strength.intensity, 0.0..=max)
            .logarithmic(true)
            .text(label),
    );
}

fn camera_widgets(ui: &mut egui::Ui, orbit: &mut Orbit) {
    ui.add(egui::Slider::new(&mut orbit.yaw_deg, -180.0..=180.0).text("Yaw (°)"));
    ui.add(
        egui::Slider::new(
            &mut orbit.pitch_deg,
            -Orbit::MAX_PITCH_DEG..=Orbit::MAX_PITCH_DEG,
        )
        .text("Pitch (°)"),
    );
    ui.add(
        egui::Slider::new(&mut orbit.distance, Orbit::MIN_DISTANCE..=1000.0)
            .logarithmic(true)
            .text("Distance"),
    );
    ui.horizontal(|ui| {
        ui.label("Target");
        for c in orbit.target.as_mut() {
            ui.add(egui::DragValue::new(c).speed(0.01));
        }
    });
    *orbit = orbit.clamped();
}

/// One collapsing section per `group`, in the order groups first appear in the file.
fn parameter_sections(
    ui: &mut egui::Ui,
    controls: &mut Controls,
    graph: &Graph,
    features: &Features,
) {
    let decls = &graph.loaded.pipeline.parameters;
    let mut groups: Vec<&str> = Vec::new();
    for (_, p) in decls.iter() {
        if !groups.contains(&p.group()) {
            groups.push(p.group());
        }
    }
    for group in groups {
        let title = if group.is_empty() {
            "Parameters"
        } else {
            group
        };
        group_section(ui, title, |ui| {
            for (name, p) in decls.iter().filter(|(_, p)| p.group() == group) {
                let active = p
                    .active_if()
                    .is_none_or(|c| evaluate(c, &controls.params, features, None));
                let Some(current) = controls.params.get(name).cloned() else {
                    continue;
                };
                let mut changed = None;
                ui.add_enabled_ui(active, |ui| {
                    changed = parameter_widget(ui, p, current);
                });
                if let Some(value) = changed {
                    // Widgets stay within the declared range; a refused value leaves the old one.
                    let _ = controls.params.set(decls, name, value);
                }
            }
        });
    }
}

/// The widget of one parameter; the new value if the user changed it.
fn parameter_widget(ui: &mut egui::Ui, p: &Parameter, current: ParamValue) -> Option<ParamValue> {
    let label = p.label();
    match (p, current) {
        (Parameter::Bool { .. }, ParamValue::Bool(mut b)) => ui
            .checkbox(&mut b, label)
            .changed()
            .then_some(ParamValue::Bool(b)),
        (Parameter::Int { range, .. }, ParamValue::Int(mut v)) => ui
            .add(
                egui::Slider::new(&mut v, range.0..=range.1)
                    .logarithmic(range.1 - range.0 > 1000)
                    .text(label),
            )
            .changed()
            .then_some(ParamValue::Int(v)),
        (
            Parameter::Float {
                range, logarithmic, ..
            },
            ParamValue::Float(mut v),
        ) => ui
            .add(
                egui::Slider::new(&mut v, range.0..=range.1)
                    .logarithmic(*logarithmic)
                    .text(label),
            )
            .changed()
            .then_some(ParamValue::Float(v)),
        (Parameter::Color { .. }, ParamValue::Vec3(mut c)) => ui
            .horizontal(|ui| {
                let r = ui.color_edit_button_rgb(&mut c);
                ui.label(label);
                r.changed()
            })
            .inner
            .then_some(ParamValue::Vec3(c)),
        (Parameter::Vec3 { .. }, ParamValue::Vec3(mut v)) => ui
            .horizontal(|ui| {
                let mut changed = false;
                for c in &mut v {
                    changed |= ui.add(egui::DragValue::new(c).speed(0.01)).changed();
                }
                ui.label(label);
                changed
            })
            .inner
            .then_some(ParamValue::Vec3(v)),
        (Parameter::Enum { options, .. }, ParamValue::Enum(selected, _)) => {
            let mut choice = None;
            egui::ComboBox::from_label(label)
                .selected_text(selected.as_str())
                .show_ui(ui, |ui| {
                    for (i, option) in options.iter().enumerate() {
                        if ui.selectable_label(*option == selected, option).clicked() {
                            choice = Some(ParamValue::Enum(option.clone(), i as u32));
                        }
                    }
                });
            choice.filter(|c| !matches!(c, ParamValue::Enum(s, _) if *s == selected))
        }
        (_, other) => {
            ui.label(format!("{label}: {other} (type mismatch)"));
            None
        }
    }
}

fn frame_widgets(ui: &mut egui::Ui, graph: &Graph, frame: &FrameInfo) {
    ui.label(frame.adapter);
    ui.label(format!(
        "UI frame {:.1} ms; scene frames rendered: {}",
        frame.ui_ms, frame.scene_renders
    ));
    let Some(report) = frame.report else {
        ui.label("no scene frame yet");
        return;
    };
    let wall_clock = report
        .times
        .as_ref()
        .is_some_and(|t| t.source == TimeSource::WallClock);
    if wall_clock {
        ui.label(format!(
            "scene frame {:.1} ms, submission to completion",
            report.wall_ms
        ));
    } else {
        ui.label(format!(
            // The viewer does not wait for the GPU (Renderer::render_async): this is the CPU's
            // share, and the GPU's times per pass below arrive a frame or two late.
            "scene frame {:.1} ms to encode and submit (GPU times below)",
            report.wall_ms
        ));
    }
    ui.label(pass_counts(report));
    if !report.skipped.is_empty() {
        // Change-driven execution: nothing these depend on changed, their outputs are reused.
        ui.label(format!("skipped: {}", report.skipped.join(", ")));
    }
    pass_times(ui, report, frame.timestamps);
    if let Some(plan) = frame.plan {
        if plan.culled.is_empty() {
            ui.label("culled: none");
        } else {
            ui.label("culled:");
            for (pass, reason) in &plan.culled {
                let name = graph.passes.get(*pass).map_or("?", |p| p.name.as_str());
                ui.label(format!("  {name}: {reason}"));
            }
        }
        let pooled = plan.bytes_pooled();
        let unpooled = plan.bytes_unpooled();
        ui.label(format!(
            "textures: {} with pooling, {} without",
            format_bytes(pooled),
            format_bytes(unpooled)
        ));
    }
}

/// The time of each pass the frame ran (or `unreliable` where this device's timestamps do not
/// measure it), with the part a partial render redid.
fn pass_times(ui: &mut egui::Ui, report: &FrameReport, timestamps: bool) {
    match &report.times {
        Some(times) => {
            egui::Grid::new("pass times")
                .num_columns(3)
                .striped(true)
                .show(ui, |ui| {
                    for (k, (name, ms)) in report.steps.iter().zip(&times.ms).enumerate() {
                        ui.label(name);
                        match ms {
                            Some(ms) => ui.label(format!("{ms:.2} ms")),
                            None => ui.label("unreliable"),
                        };
                        match report.partial.get(k).and_then(Option::as_ref) {
                            Some(faces) => ui.label(partial_note(faces)),
                            None => ui.label(""),
                        };
                        ui.end_row();
                    }
                });
            ui.small(match times.source {
                TimeSource::Timestamps => "GPU time per pass from timestamp queries",
                TimeSource::WallClock => "each pass submitted alone, wall clock",
            });
            if !times.complete() {
                // Never a number that is not a measurement (docs/backends.md#timings).
                ui.small(
                    "unreliable: this device's timestamps do not measure that kind of pass; \
                     time each pass alone (above) to measure them",
                );
            }
        }
        None => {
            let why = if timestamps {
                "timestamps were not read back"
            } else {
                "this device has no timestamp queries"
            };
            ui.label(format!("passes run: {} ({why})", report.steps.join(", ")));
        }
    }
}

/// What part of its targets a pass re-rendered because objects moved: `part: 214x199` (the
/// rectangles of texels), or for a cube `part: 2 of 6 faces, 96x80 + 40x12`.
pub fn partial_note(faces: &[Vec<bounce_gpu::culling::Rect>]) -> String {
    let rects: Vec<String> = faces
        .iter()
        .flatten()
        .map(|r| format!("{}x{}", r.width(), r.height()))
        .collect();
    if faces.len() == 1 {
        format!("part: {}", rects.join(" + "))
    } else {
        let touched = faces.iter().filter(|f| !f.is_empty()).count();
        format!(
            "part: {touched} of {} faces{}{}",
            faces.len(),
            if rects.is_empty() { "" } else { ", " },
            rects.join(" + ")
        )
    }
}

/// `passes run 3 / skipped 4`: how much of the plan the last scene frame executed, and for a
/// frame of an accumulation its place in the history (`· history frame 12`).
pub fn pass_counts(report: &FrameReport) -> String {
    let history = if report.clock.index > 0 {
        format!(" · history frame {}", report.clock.index + 1)
    } else {
        String::new()
    };
    format!(
        "passes run {} / skipped {}{history}",
        report.steps.len(),
        report.skipped.len()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_counts_are_of_executed_and_skipped_steps() {
        let report = FrameReport {
            clock: Default::default(),
            steps: vec!["gbuffer".into(), "direct".into(), "display".into()],
            drawn: vec![Default::default(); 3],
            partial: vec![None; 3],
            skipped: vec!["shadow".into(), "rsm".into()],
            overlapped: Vec::new(),
            times: None,
            wall_ms: 1.0,
        };
        assert_eq!(pass_counts(&report), "passes run 3 / skipped 2");
    }

    #[test]
    fn a_partial_pass_says_which_part() {
        use bounce_gpu::culling::Rect;
        let r = |x0, y0, x1, y1| Rect { x0, y0, x1, y1 };
        assert_eq!(partial_note(&[vec![r(10, 20, 30, 25)]]), "part: 20x5");
        let mut cube = vec![Vec::new(); 6];
        cube[3] = vec![r(0, 0, 96, 80)];
        cube[5] = vec![r(4, 4, 44, 16), r(50, 4, 52, 5)];
        assert_eq!(
            partial_note(&cube),
            "part: 2 of 6 faces, 96x80 + 40x12 + 2x1"
        );
        assert_eq!(partial_note(&vec![Vec::new(); 6]), "part: 0 of 6 faces");
    }
}
