//! What each step of a frame sees of the objects: for a pass that draws them, the objects in
//! its view (per cube face for a point light's passes), which it draws and nothing else; for a
//! pass that binds their BVH, all of them. The hash of what a step sees, and of where those
//! objects stand, is the geometry part of its tag ([`crate::change`]): moving an object reruns
//! the passes that see it (where it was or where it is) and no other.

use crate::change::{StepKey, hash_of};
use crate::culling::may_see;
use crate::frame::FrameInputs;
use crate::objects::Objects;
use bounce_graph::graph::PassKind;
use bounce_graph::plan::PlannedStep;
use bounce_graph::{Graph, IdVec, Plan, RasterView, StepId};
use bounce_scene::Transform;
use glam::Mat4;
use std::hash::{Hash, Hasher};

/// What one face of a drawing step draws.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct FaceDraw {
    /// Objects in its view, in object order (the order every pass draws in, so that a depth
    /// tie resolves the same way whatever else is drawn).
    pub objects: Vec<u32>,
    /// The view-projection it draws through (`None`: unknown, everything drawn).
    pub view: Option<Mat4>,
    /// Whole, or the part a partial re-render redoes ([`crate::partial`]).
    pub region: crate::partial::FaceRegion,
}

/// The view-projection a raster step draws face `face` through (`None`: a light the frame does
/// not have; it then draws everything, as nothing can be ruled out).
pub(crate) fn view_proj(
    graph: &Graph,
    step: &PlannedStep,
    frame: &FrameInputs,
    face: usize,
) -> Option<Mat4> {
    let PlannedStep::Pass { pass, .. } = step else {
        return None;
    };
    let node = &graph.passes[*pass];
    match node.kind {
        PassKind::Raster {
            view: RasterView::Camera,
            ..
        } => Some(frame.camera.projection * frame.camera.view),
        PassKind::Raster {
            view: RasterView::Light(kind),
            ..
        } => {
            let light = frame.lights.get(frame.light_index(node.light))?;
            Some(if kind.faces() > 1 {
                light.faces[face.min(5)]
            } else {
                light.view_proj
            })
        }
        _ => None,
    }
}

/// The number of faces a raster step draws.
pub(crate) fn faces(graph: &Graph, step: &PlannedStep) -> usize {
    match step {
        PlannedStep::Pass { pass, .. } => match graph.passes[*pass].kind {
            PassKind::Raster {
                view: RasterView::Light(kind),
                ..
            } => kind.faces() as usize,
            _ => 1,
        },
        PlannedStep::Clear { .. } => 1,
    }
}

fn hash_transform(t: &Transform, h: &mut impl Hasher) {
    for v in [t.translation.to_array(), t.scale.to_array()] {
        v.map(f32::to_bits).hash(h);
    }
    t.rotation.to_array().map(f32::to_bits).hash(h);
}

/// Per step: what it draws per face, and the hash of what it sees.
pub(crate) struct FrameGeometry {
    pub draws: IdVec<StepId, Vec<FaceDraw>>,
    pub seen: IdVec<StepId, u64>,
}

pub(crate) fn frame_geometry(
    graph: &Graph,
    plan: &Plan,
    keys: &IdVec<StepId, StepKey>,
    frame: &FrameInputs,
    objects: &Objects,
) -> FrameGeometry {
    let all = {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        for t in &objects.current {
            hash_transform(t, &mut h);
        }
        h.finish()
    };
    let mut draws = IdVec::with_capacity(keys.len());
    let mut seen = IdVec::with_capacity(keys.len());
    for (key, step) in keys.iter().zip(&plan.steps) {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        let mut faces = Vec::new();
        if key.geometry.bvh {
            all.hash(&mut h);
        }
        if key.geometry.draws {
            for face in 0..self::faces(graph, step) {
                let view = view_proj(graph, step, frame, face);
                let visible: Vec<u32> = (0..objects.current.len() as u32)
                    .filter(|&i| match (&objects.bounds[i as usize], &view) {
                        (None, _) => false,
                        (Some(_), None) => true,
                        (Some(b), Some(v)) => may_see(v, b),
                    })
                    .collect();
                for &i in &visible {
                    i.hash(&mut h);
                    hash_transform(&objects.current[i as usize], &mut h);
                    if key.geometry.previous {
                        hash_transform(&objects.previous[i as usize], &mut h);
                    }
                }
                u32::MAX.hash(&mut h);
                faces.push(FaceDraw {
                    objects: visible,
                    view,
                    region: Default::default(),
                });
            }
        }
        draws.push(faces);
        seen.push(if key.geometry.any() {
            h.finish()
        } else {
            hash_of(0u8)
        });
    }
    FrameGeometry { draws, seen }
}
