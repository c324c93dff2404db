//! Reads the scene view's pointer into what it does to objects: a click selects, a Ctrl-drag
//! (Cmd on macOS) begins a grab at the press, follows the pointer and ends on release. Kept
//! apart from the viewer so that the reading runs under a headless egui in unit tests; the
//! viewer ([`crate::object_drag`]) acts on the result.

/// One thing the pointer did this frame, in egui points (window coordinates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum ObjectGesture {
    /// A click (press and release within egui's drag threshold): select what is there.
    Select(egui::Pos2),
    /// A Ctrl-drag began; the position is the press, not where the pointer is once it has
    /// moved past the threshold.
    Begin(egui::Pos2),
    /// The grab follows the pointer here.
    DragTo(egui::Pos2),
    /// The button was let go.
    End,
}

/// This frame's object gestures on the scene view's `response`, in the order to act on them;
/// `holding`: a grab is in progress since an earlier frame.
pub(crate) fn read(ui: &egui::Ui, response: &egui::Response, holding: bool) -> Vec<ObjectGesture> {
    let primary = egui::PointerButton::Primary;
    let mut gestures = Vec::new();
    if response.clicked_by(primary)
        && let Some(pos) = response.interact_pointer_pos()
    {
        gestures.push(ObjectGesture::Select(pos));
    }
    let began = response.drag_started_by(primary) && ui.input(|i| i.modifiers.command);
    if began {
        let origin = ui.input(|i| i.pointer.press_origin());
        if let Some(pos) = origin.or(response.interact_pointer_pos()) {
            gestures.push(ObjectGesture::Begin(pos));
        }
    }
    if !(holding || began) {
        return gestures;
    }
    // The release's frame too: a slow frame gets the last move and the release together, and
    // the object should end where the pointer let go of it.
    if response.dragged_by(primary) || response.drag_stopped() {
        let latest = ui.input(|i| i.pointer.latest_pos());
        if let Some(pos) = response.interact_pointer_pos().or(latest) {
            gestures.push(ObjectGesture::DragTo(pos));
        }
    }
    if !response.dragged() {
        gestures.push(ObjectGesture::End);
    }
    gestures
}

#[cfg(test)]
mod tests {
    use super::*;
    use ObjectGesture::{Begin, DragTo, End, Select};
    use egui::{Event, Modifiers, PointerButton, Pos2, RawInput, Rect, pos2, vec2};

    /// A headless egui: each call is one frame with these events, the scene view a rectangle
    /// that senses clicks and drags as the viewer's does.
    struct Frames {
        ctx: egui::Context,
        time: f64,
        holding: bool,
    }

    const VIEW: Rect = Rect::from_min_max(pos2(100.0, 0.0), pos2(400.0, 300.0));

    impl Frames {
        fn new() -> Frames {
            Frames {
                ctx: egui::Context::default(),
                time: 0.0,
                holding: false,
            }
        }

        fn frame(&mut self, modifiers: Modifiers, events: Vec<Event>) -> Vec<ObjectGesture> {
            self.time += 0.05;
            let raw = RawInput {
                screen_rect: Some(Rect::from_min_size(Pos2::ZERO, vec2(400.0, 300.0))),
                time: Some(self.time),
                focused: true,
                events: std::iter::once(Event::ModifiersChanged(modifiers))
                    .chain(events)
                    .collect(),
                ..RawInput::default()
            };
            let mut out = Vec::new();
            let holding = self.holding;
            let mut output = self.ctx.run_ui(raw, |ui| {
                let response = ui.allocate_rect(VIEW, egui::Sense::click_and_drag());
                out = read(ui, &response, holding);
            });
            // Nothing draws here: the font atlas egui uploads on the first frame is let go.
            output.textures_delta.clear();
            // As the viewer does: a begin holds (here, whatever it picked), an end lets go.
            for g in &out {
                match g {
                    Begin(_) => self.holding = true,
                    End => self.holding = false,
                    _ => {}
                }
            }
            out
        }
    }

    fn moved(p: Pos2) -> Event {
        Event::PointerMoved(p)
    }

    fn button(p: Pos2, pressed: bool, modifiers: Modifiers) -> Event {
        Event::PointerButton {
            pos: p,
            button: PointerButton::Primary,
            pressed,
            modifiers,
        }
    }

    /// Press at `from`, move in steps to `to`, release there; every frame's gestures.
    fn drag(modifiers: Modifiers, from: Pos2, to: Pos2) -> Vec<ObjectGesture> {
        let mut frames = Frames::new();
        let mut all = frames.frame(modifiers, vec![moved(from)]);
        all.extend(frames.frame(modifiers, vec![button(from, true, modifiers)]));
        for k in 1..=4 {
            let p = from + (to - from) * (k as f32 / 4.0);
            all.extend(frames.frame(modifiers, vec![moved(p)]));
        }
        all.extend(frames.frame(modifiers, vec![button(to, false, modifiers)]));
        all.extend(frames.frame(modifiers, vec![]));
        all
    }

    #[test]
    fn a_ctrl_drag_grabs_at_the_press_follows_and_ends_at_the_release() {
        let (from, to) = (pos2(200.0, 200.0), pos2(200.0, 120.0));
        let gestures = drag(Modifiers::COMMAND, from, to);
        assert_eq!(gestures.first(), Some(&Begin(from)), "{gestures:?}");
        assert_eq!(gestures.last(), Some(&End), "{gestures:?}");
        let last_move = gestures.iter().rev().find_map(|g| match g {
            DragTo(p) => Some(*p),
            _ => None,
        });
        assert_eq!(last_move, Some(to), "{gestures:?}");
        assert_eq!(gestures.iter().filter(|g| **g == End).count(), 1);
        assert!(!gestures.iter().any(|g| matches!(g, Select(_))));
    }

    #[test]
    fn a_plain_drag_leaves_objects_alone_for_the_camera() {
        let gestures = drag(Modifiers::NONE, pos2(200.0, 200.0), pos2(260.0, 200.0));
        assert_eq!(gestures, []);
        let shifted = drag(Modifiers::SHIFT, pos2(200.0, 200.0), pos2(260.0, 200.0));
        assert_eq!(shifted, []);
    }

    #[test]
    fn a_click_selects_and_grabs_nothing() {
        let p = pos2(250.0, 150.0);
        for modifiers in [Modifiers::NONE, Modifiers::COMMAND] {
            let mut frames = Frames::new();
            let mut gestures = frames.frame(modifiers, vec![moved(p)]);
            gestures.extend(frames.frame(modifiers, vec![button(p, true, modifiers)]));
            gestures.extend(frames.frame(modifiers, vec![button(p, false, modifiers)]));
            assert_eq!(gestures, [Select(p)], "{modifiers:?}");
        }
    }

    #[test]
    fn a_drag_that_starts_on_the_panel_is_not_the_scene_views() {
        let gestures = drag(Modifiers::COMMAND, pos2(50.0, 200.0), pos2(250.0, 200.0));
        assert_eq!(gestures, []);
    }
}
