//! The scripted mode's steps, `--script "3:resize=320x240,5:minimize,7:restore"`: at the start
//! of the given frames the viewer resizes, minimises or restores its own window, so the paths for
//! a new surface size and for a 0x0 window run under a test; `4:move=bunny:300,-33,131` moves an
//! object as the panel's position fields would, `6:drag=120,300:120,220` drags whatever is under
//! window pixel (120, 300) to (120, 220) as a Ctrl-drag of the mouse does (the same code), and
//! `play` / `pause` start and stop the animations, `5:light=sun:30,60` turns a light as the
//! panel's sliders would (where a sun comes from, or where a spot points: yaw and pitch in
//! degrees) and `5:light=lamp:300,450,200` moves a spot or a point light, and `time-passes`
//! ticks the Frame section's "time each pass alone" box.

use anyhow::{Context, Result, bail};
use std::fmt;

#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// winit's `request_inner_size` (the `Resized` event may come a frame or two later).
    Resize(u32, u32),
    /// winit's `set_minimized(true)`, then a 0x0 `Resized`, as Windows sends on minimise
    /// (X11 and Wayland keep the size, and without a window manager nothing happens at all).
    Minimize,
    /// winit's `set_minimized(false)`, then a `Resized` with the window's inner size.
    Restore,
    /// The object's translation becomes this (world units).
    Move {
        object: String,
        to: [f32; 3],
    },
    /// A Ctrl-drag from one window pixel to another (physical pixels, the scene view's
    /// `scene rect` in the log says where it is): picks the object under `from` and moves it.
    Drag {
        from: [f32; 2],
        to: [f32; 2],
    },
    /// A light's sliders set to these values (the panel's: yaw and pitch in degrees, or a
    /// position in world units).
    Light {
        light: String,
        to: LightTarget,
    },
    Play,
    Pause,
    /// The Frame section's "time each pass alone" box, ticked.
    TimePasses,
}

/// What a `light=` step sets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightTarget {
    /// Yaw and pitch in degrees: where a sun comes from, where a spot points.
    Aim([f32; 2]),
    /// A spot's or a point light's position.
    Position([f32; 3]),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Runs at the start of this frame (frames count from 1).
    pub frame: u64,
    pub action: Action,
}

impl fmt::Display for Action {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Action::Resize(w, h) => write!(f, "resize={w}x{h}"),
            Action::Minimize => f.write_str("minimize"),
            Action::Restore => f.write_str("restore"),
            Action::Move { object, to } => write!(f, "move={object}:{},{},{}", to[0], to[1], to[2]),
            Action::Drag { from, to } => {
                write!(f, "drag={},{}:{},{}", from[0], from[1], to[0], to[1])
            }
            Action::Light { light, to } => match to {
                LightTarget::Aim([yaw, pitch]) => write!(f, "light={light}:{yaw},{pitch}"),
                LightTarget::Position([x, y, z]) => write!(f, "light={light}:{x},{y},{z}"),
            },
            Action::Play => f.write_str("play"),
            Action::Pause => f.write_str("pause"),
            Action::TimePasses => f.write_str("time-passes"),
        }
    }
}

/// `FRAME:ACTION` items separated by commas; ACTION is `resize=WxH`, `minimize`, `restore`,
/// `move=OBJECT:x,y,z`, `drag=X0,Y0:X1,Y1`, `light=LIGHT:yaw,pitch`, `light=LIGHT:x,y,z`, `play`,
/// `pause` or `time-passes`. A piece that is not `FRAME:`
/// followed by a letter continues the item before it: the commas of `move`'s coordinates and
/// `drag`'s pixels (whose `Y0:X1` looks like a frame and an action but for the digit). The
/// steps come back in frame order (steps of one frame in the order given).
// Whole: one tokenizer over the items; each action's case is a few lines.
pub fn parse(text: &str) -> Result<Vec<Step>> {
    let starts_item = |piece: &str| {
        piece.split_once(':').is_some_and(|(_, action)| {
            action
                .trim_start()
                .starts_with(|c: char| c.is_ascii_alphabetic())
        })
    };
    let mut items: Vec<String> = Vec::new();
    for piece in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        match items.last_mut() {
            Some(last) if !starts_item(piece) => {
                last.push(',');
                last.push_str(piece);
            }
            _ => items.push(piece.to_owned()),
        }
    }
    let mut steps = Vec::new();
    for item in items.iter().map(String::as_str) {
        let context = || format!("--script `{item}`");
        let (frame, action) = item
            .split_once(':')
            .with_context(|| format!("{}: expected FRAME:ACTION", context()))?;
        let frame: u64 = frame
            .trim()
            .parse()
            .with_context(|| format!("{}: the frame is not a number", context()))?;
        if frame == 0 {
            bail!("{}: frames count from 1", context());
        }
        let action = match action.trim() {
            "minimize" => Action::Minimize,
            "restore" => Action::Restore,
            "play" => Action::Play,
            "pause" => Action::Pause,
            "time-passes" => Action::TimePasses,
            other if other.starts_with("move=") => {
                let spec = &other["move=".len()..];
                let parsed = spec.split_once(':').and_then(|(object, xyz)| {
                    let v: Vec<f32> = xyz
                        .split(',')
                        .map(|c| c.trim().parse::<f32>().ok().filter(|c| c.is_finite()))
                        .collect::<Option<_>>()?;
                    let to: [f32; 3] = v.try_into().ok()?;
                    (!object.is_empty()).then(|| Action::Move {
                        object: object.to_owned(),
                        to,
                    })
                });
                parsed.with_context(|| {
                    format!("{}: expected move=OBJECT:x,y,z (finite numbers)", context())
                })?
            }
            other if other.starts_with("light=") => parse_light(&other["light=".len()..])
                .with_context(|| {
                    format!(
                        "{}: expected light=LIGHT:yaw,pitch or light=LIGHT:x,y,z (finite numbers)",
                        context()
                    )
                })?,
            other if other == "drag" || other.starts_with("drag=") => {
                let spec = other.strip_prefix("drag=").unwrap_or_default();
                let (from, to) = parse_drag(spec).with_context(|| {
                    format!(
                        "{}: expected drag=X0,Y0:X1,Y1 (window pixels, finite and not negative)",
                        context()
                    )
                })?;
                Action::Drag { from, to }
            }
            other => {
                let Some(size) = other.strip_prefix("resize=") else {
                    bail!(
                        "{}: unknown action `{other}` (resize=WxH, minimize, restore, \
                         move=OBJECT:x,y,z, drag=X0,Y0:X1,Y1, light=LIGHT:.., play, pause)",
                        context()
                    );
                };
                let (w, h) = size
                    .split_once('x')
                    .and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)))
                    .with_context(|| format!("{}: expected resize=WxH", context()))?;
                if w == 0 || h == 0 {
                    bail!(
                        "{}: a size is at least 1x1 (minimize gives a 0x0 window)",
                        context()
                    );
                }
                Action::Resize(w, h)
            }
        };
        steps.push(Step { frame, action });
    }
    steps.sort_by_key(|s| s.frame);
    Ok(steps)
}

/// `LIGHT:yaw,pitch` or `LIGHT:x,y,z`.
fn parse_light(spec: &str) -> Option<Action> {
    let (light, numbers) = spec.split_once(':')?;
    let v: Vec<f32> = numbers
        .split(',')
        .map(|c| c.trim().parse::<f32>().ok().filter(|c| c.is_finite()))
        .collect::<Option<_>>()?;
    let to = match v[..] {
        [yaw, pitch] => LightTarget::Aim([yaw, pitch]),
        [x, y, z] => LightTarget::Position([x, y, z]),
        _ => return None,
    };
    (!light.is_empty()).then(|| Action::Light {
        light: light.to_owned(),
        to,
    })
}

/// `X0,Y0:X1,Y1`: two window pixels.
fn parse_drag(spec: &str) -> Option<([f32; 2], [f32; 2])> {
    let pixel = |text: &str| -> Option<[f32; 2]> {
        let (x, y) = text.split_once(',')?;
        let coordinate = |c: &str| {
            c.trim()
                .parse::<f32>()
                .ok()
                .filter(|c| c.is_finite() && *c >= 0.0)
        };
        Some([coordinate(x)?, coordinate(y)?])
    };
    let (from, to) = spec.split_once(':')?;
    Some((pixel(from)?, pixel(to)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_steps_in_frame_order() {
        let steps = parse("5:minimize, 3:resize=320x240,7:restore").unwrap();
        assert_eq!(
            steps,
            [
                Step {
                    frame: 3,
                    action: Action::Resize(320, 240)
                },
                Step {
                    frame: 5,
                    action: Action::Minimize
                },
                Step {
                    frame: 7,
                    action: Action::Restore
                },
            ]
        );
        assert_eq!(steps[0].action.to_string(), "resize=320x240");
    }

    #[test]
    fn parses_object_steps() {
        let steps = parse("4:move=bunny:300,-33.5,131, 2:play,6:pause").unwrap();
        assert_eq!(
            steps.iter().map(|s| s.action.clone()).collect::<Vec<_>>(),
            [
                Action::Play,
                Action::Move {
                    object: "bunny".into(),
                    to: [300.0, -33.5, 131.0]
                },
                Action::Pause
            ]
        );
        assert_eq!(steps[1].action.to_string(), "move=bunny:300,-33.5,131");
        for bad in [
            "4:move=bunny:1,2",
            "4:move=:1,2,3",
            "4:move=bunny:1,2,NaN",
            "4:move=bunny",
        ] {
            assert!(parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn parses_light_steps() {
        let steps = parse("3:light=sun:30,62.5, 5:light=lamp:300,450,-20").unwrap();
        assert_eq!(
            steps.iter().map(|s| s.action.clone()).collect::<Vec<_>>(),
            [
                Action::Light {
                    light: "sun".into(),
                    to: LightTarget::Aim([30.0, 62.5])
                },
                Action::Light {
                    light: "lamp".into(),
                    to: LightTarget::Position([300.0, 450.0, -20.0])
                },
            ]
        );
        assert_eq!(steps[0].action.to_string(), "light=sun:30,62.5");
        assert_eq!(steps[1].action.to_string(), "light=lamp:300,450,-20");
        for bad in [
            "3:light=sun:30",
            "3:light=:30,60",
            "3:light=sun:1,2,3,4",
            "3:light=sun:NaN,2",
            "3:light=sun",
        ] {
            let error = parse(bad).expect_err(bad);
            assert!(
                format!("{error:#}").contains("expected light=LIGHT"),
                "{bad}: {error:#}"
            );
        }
    }

    #[test]
    fn parses_drag_steps_among_others() {
        let steps = parse("6:drag=120,300:120.5,220, 2:move=bunny:1,2,3,7:play").unwrap();
        assert_eq!(
            steps.iter().map(|s| s.action.clone()).collect::<Vec<_>>(),
            [
                Action::Move {
                    object: "bunny".into(),
                    to: [1.0, 2.0, 3.0]
                },
                Action::Drag {
                    from: [120.0, 300.0],
                    to: [120.5, 220.0]
                },
                Action::Play
            ]
        );
        assert_eq!(steps[1].frame, 6);
        assert_eq!(steps[1].action.to_string(), "drag=120,300:120.5,220");
        for bad in [
            "4:drag=1,2:3",
            "4:drag=1,2",
            "4:drag=1,2:3,4,5",
            "4:drag=1,2:3,x",
            "4:drag=-1,2:3,4",
            "4:drag=1,2:3,NaN",
            "4:drag=1,2:inf,4",
            "4:drag=",
            "4:drag",
        ] {
            let error = parse(bad).expect_err(bad);
            assert!(
                format!("{error:#}").contains("expected drag=X0,Y0:X1,Y1"),
                "{bad}: {error:#}"
            );
        }
    }

    #[test]
    fn parses_the_time_passes_step() {
        let steps = parse("2:time-passes").unwrap();
        assert_eq!(steps[0].action, Action::TimePasses);
        assert_eq!(steps[0].action.to_string(), "time-passes");
        assert!(parse("2:time-passes=1").is_err());
    }

    #[test]
    fn rejects_bad_steps() {
        for bad in [
            "minimize",
            "0:minimize",
            "x:restore",
            "3:shrink",
            "3:resize=0x10",
            "3:resize=10",
        ] {
            assert!(parse(bad).is_err(), "{bad}");
        }
        assert!(parse("").unwrap().is_empty());
    }
}
