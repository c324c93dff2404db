//! `bounce render --effects auto` on a moving scene (`--time-step`): the choice follows the
//! scene, estimated again whenever a light or an object has moved far (bounce::effects::running),
//! and a frame whose choice changed starts a renderer of the new configuration (its history
//! starts again: what the old configuration accumulated is of another image).

use super::{RenderArgs, Rendered};
use anyhow::Result;
use bounce::effects::AutoChoice;
use bounce::effects::running::Running;
use bounce::output::OutputKind;
use bounce::session::{FrameRequest, Session};

/// The running choice, the seed's session it estimates on and the time step, where `args` step
/// an animated scene with `--effects auto` (a tiled render chooses once).
pub(super) fn start(
    args: &RenderArgs,
    auto: Option<&AutoChoice>,
    session: &Session,
    tiled: bool,
) -> Result<Option<(Running, Session, f32)>> {
    let step = args
        .time_step
        .filter(|s| *s != 0.0 && session.scene.is_animated() && !tiled);
    Ok(match (auto, step) {
        (Some(a), Some(step)) => Some((
            Running::new(a.clone(), &session.scene),
            super::super::effects::seed_session(session)?,
            step,
        )),
        _ => None,
    })
}

/// The frames of `args` with the choice of `running` kept up to date on `seed` (a session on
/// pipelines/rsm.ron) as the scene moves by `step` seconds a frame.
pub(super) fn render(
    args: &RenderArgs,
    session: &mut Session,
    request: &FrameRequest,
    kind: OutputKind,
    (running, seed, step): (&mut Running, &mut Session, f32),
) -> Result<Rendered> {
    let mut renderer = session.renderer(request)?;
    renderer.set_specialised(!args.unspecialised);
    let frames = match args.frames {
        Some(n) => n,
        None if renderer.has_history() => renderer.still_frames(&request.params),
        None => 1,
    };
    let aspect = f64::from(request.size.0) / f64::from(request.size.1.max(1));
    let description = session.gpu.description();
    let mut reports = Vec::with_capacity(frames as usize);
    let mut current = request.clone();
    for i in 0..frames {
        let stepped = args.steps.map_or(i, |k| i.min(k));
        if i > 0 && stepped == i {
            session.scene.place_at(args.time + stepped as f32 * step)?;
            if running.update(&session.scene, seed, aspect)? {
                let sets = super::super::effects::sets_with(&running.auto, &args.sets);
                current.params = bounce_session::sets::parse_sets(&session.graph, &sets)?;
                eprintln!(
                    "frame {i} (t = {:.3} s): the light or an object moved far; {}",
                    session.scene.time,
                    super::super::effects::explain(&running.auto, &description).join("\n")
                );
                renderer = session.renderer(&current)?;
                renderer.set_specialised(!args.unspecialised);
            } else {
                renderer.set_transforms(&session.scene.object_transforms())?;
            }
        }
        let camera = match args.orbit_step {
            Some(orbit) => session.scene.camera.orbited(i as f32 * orbit),
            None => session.scene.camera,
        };
        let inputs = session.frame_inputs_with_camera(&current, &camera)?;
        if args.full {
            renderer.invalidate();
        }
        reports.push(renderer.render(&session.gpu, &inputs)?);
    }
    super::finished(args, session, &renderer, reports, kind)
}
