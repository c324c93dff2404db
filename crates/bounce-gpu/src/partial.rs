//! Re-rendering only the part of a raster pass's targets that moved objects cover.
//!
//! When the only thing that changed for a pass that draws the objects is where some of them
//! stand (its uniforms and inputs are those of its last run, and its targets still hold what
//! that run wrote), the texels that can differ from the last run are those the moved objects
//! covered or cover now: their old and new bounds' footprints ([`crate::culling::footprint`]).
//! The footprints that overlap are merged into one rectangle, until the rest are apart. The
//! pass then loads its targets, and per face, inside each rectangle only (a scissor), clears
//! them to their clear values (a full-screen triangle at depth 1, the *partial clear* pipeline)
//! and draws every object whose footprint meets the rectangle, in the order a full render draws
//! them. Inside the region that is the full render's computation for
//! every texel; outside it nothing that covers a texel changed. So the targets equal a full
//! re-render's, bit for bit (tested per light kind). A face no moved object touches is not
//! rendered at all; when the region is more than [`WORTH_IT`] of the targets, the pass renders
//! whole, as before.

use crate::change::{ChangeState, StepKey, output_tag};
use crate::culling::{Rect, footprint};
use crate::objects::Objects;
use bounce_graph::{IdVec, StepId};
use bounce_scene::Transform;
use glam::Mat4;

/// Above this share of its texels, a region is re-rendered whole: the scissor saves little and
/// the objects it would cull are few.
pub const WORTH_IT: f64 = 0.5;

/// What a drawing step's last run drew with.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DrawnWith {
    /// Its tag without what it saw of the objects ([`crate::change::step_tags`]).
    pub base: u64,
    pub current: Vec<Transform>,
    pub previous: Vec<Transform>,
}

/// At most this many rectangles per face: beyond it they are united into one (each costs a
/// clear and a draw of what meets it).
pub const MAX_PARTS: usize = 16;

/// What one face of a drawing step renders this frame.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum FaceRegion {
    /// All of it, cleared by its load operation (the usual render).
    #[default]
    Whole,
    /// Only these rectangles of texels (apart from each other), each with the objects that meet
    /// it; the rest keeps the last run's.
    Parts(Vec<Part>),
    /// Nothing: no moved object touches it.
    Untouched,
}

/// One rectangle a partial render redoes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Part {
    pub rect: Rect,
    /// The objects whose footprint meets it, in object order.
    pub objects: Vec<u32>,
}

/// `rects` with every two that overlap replaced by the rectangle around both, until none
/// overlaps; more than [`MAX_PARTS`] become one.
pub(crate) fn merge(mut rects: Vec<Rect>) -> Vec<Rect> {
    loop {
        let mut merged = false;
        let mut i = 0;
        while i < rects.len() {
            let mut j = i + 1;
            while j < rects.len() {
                if rects[i].intersects(&rects[j]) {
                    let other = rects.swap_remove(j);
                    rects[i] = rects[i].union(&other);
                    merged = true;
                } else {
                    j += 1;
                }
            }
            i += 1;
        }
        if !merged {
            break;
        }
    }
    if rects.len() > MAX_PARTS {
        let all = rects.iter().skip(1).fold(rects[0], |u, r| u.union(r));
        return vec![all];
    }
    rects.sort_by_key(|r| (r.y0, r.x0));
    rects
}

/// What decides a step's partial re-render.
pub(crate) struct Candidate<'a> {
    pub step: StepId,
    pub key: &'a StepKey,
    pub base: u64,
    /// The step has a partial clear pipeline (its targets can be cleared by drawing).
    pub clearable: bool,
    /// Its targets' size.
    pub size: (u32, u32),
    /// It has a depth target (its last output) that it discards.
    pub discarded_depth: bool,
    /// Its view-projection per face (`None`: unknown, no partial render).
    pub views: Vec<Option<Mat4>>,
}

/// Per face, the rectangles a step redoes this frame (empty: the face is left as it is), or
/// `None` when it renders whole.
pub(crate) fn plan(
    c: &Candidate<'_>,
    state: &ChangeState,
    objects: &Objects,
) -> Option<Vec<Vec<Rect>>> {
    if !c.clearable || !c.key.geometry.draws || c.key.geometry.bvh || c.key.outputs.is_empty() {
        return None;
    }
    let drawn = state.drawn_with.get(c.step)?.as_ref()?;
    if drawn.base != c.base || drawn.current.len() != objects.current.len() {
        return None;
    }
    // The targets hold what the last run wrote, each in a texture of its own. A depth target
    // the pass discards need not: the region's depth is cleared and drawn again, and no texel
    // outside it is tested.
    let last = state.last_tag.get(c.step).copied().flatten()?;
    let holds = c.key.outputs.iter().enumerate().all(|(k, o)| {
        let transient_depth = c.discarded_depth && k + 1 == c.key.outputs.len();
        transient_depth
            || (o.tracked
                && state.content.get(o.physical).copied().flatten() == Some(output_tag(last, k)))
    });
    if !holds {
        return None;
    }
    let moved: Vec<usize> = (0..objects.current.len())
        .filter(|&j| {
            drawn.current[j] != objects.current[j]
                || (c.key.geometry.previous && drawn.previous[j] != objects.previous[j])
        })
        .collect();
    if moved.is_empty() {
        return None;
    }
    let mut regions = Vec::with_capacity(c.views.len());
    let mut area = 0u64;
    for view in &c.views {
        let view = view.as_ref()?;
        let mut rects = Vec::new();
        for &j in &moved {
            let old = objects.bounds_at(j, &drawn.current[j]);
            for b in [old, objects.bounds[j]].iter().flatten() {
                rects.extend(footprint(view, b, c.size));
            }
        }
        let rects = merge(rects);
        area += rects.iter().map(Rect::area).sum::<u64>();
        regions.push(rects);
    }
    let whole = Rect::whole(c.size).area() * c.views.len() as u64;
    (area as f64 <= WORTH_IT * whole as f64).then_some(regions)
}

/// Plans the frame's partial re-renders: for each drawing step that runs (in a frame that is
/// not full), its faces' regions, and only the objects that meet them left in `draws` (whose
/// views [`crate::step_geometry::frame_geometry`] found). Returns per step the rectangles per
/// face (`None`: rendered whole).
pub(crate) fn plan_frame(
    plan_: &bounce_graph::Plan,
    (keys, bases): (&IdVec<StepId, StepKey>, &IdVec<StepId, u64>),
    clearable: impl Fn(StepId) -> bool,
    run: &IdVec<StepId, bool>,
    state: &ChangeState,
    objects: &Objects,
    draws: &mut IdVec<StepId, Vec<crate::step_geometry::FaceDraw>>,
) -> IdVec<StepId, Option<Vec<Vec<Rect>>>> {
    use bounce_graph::plan::PlannedStep;
    let mut out = IdVec::filled(None, keys.len());
    for ((i, key), step) in keys.enumerate().zip(&plan_.steps) {
        if !run[i] || !key.geometry.draws {
            continue;
        }
        let PlannedStep::Pass { targets, depth, .. } = step else {
            continue;
        };
        let Some(size) = depth
            .iter()
            .chain(targets.iter())
            .next()
            .and_then(|t| plan_.texture(t.resource))
            .map(|t| (t.desc.width, t.desc.height))
        else {
            continue;
        };
        let candidate = Candidate {
            step: i,
            key,
            base: bases[i],
            clearable: clearable(i),
            size,
            discarded_depth: depth.is_some_and(|d| d.discard),
            views: draws[i].iter().map(|d| d.view).collect(),
        };
        let Some(regions) = plan(&candidate, state, objects) else {
            continue;
        };
        for (face, rects) in draws[i].iter_mut().zip(&regions) {
            face.region = if rects.is_empty() {
                FaceRegion::Untouched
            } else {
                parts(face, rects, size, objects)
            };
        }
        out[i] = Some(regions);
    }
    out
}

/// The face's rectangles, each with the objects the face sees whose footprint meets it (in
/// order); every object's footprint is found once for all the rectangles.
fn parts(
    face: &crate::step_geometry::FaceDraw,
    rects: &[Rect],
    size: (u32, u32),
    objects: &Objects,
) -> FaceRegion {
    let footprints: Vec<(u32, Rect)> = face
        .objects
        .iter()
        .filter_map(|&j| {
            let bounds = objects.bounds[j as usize].as_ref()?;
            Some((j, footprint(face.view.as_ref()?, bounds, size)?))
        })
        .collect();
    FaceRegion::Parts(
        rects
            .iter()
            .map(|rect| Part {
                rect: *rect,
                objects: footprints
                    .iter()
                    .filter(|(_, r)| r.intersects(rect))
                    .map(|&(j, _)| j)
                    .collect(),
            })
            .collect(),
    )
}

/// The WGSL of the partial clear of targets with these clear values (a full-screen triangle at
/// depth 1, each colour target written its clear value). `None` when a value could be written
/// otherwise than the load operation's clear writes it: the clear converts an f64, the shader an
/// f32, so only values both convert alike (f16-exact; 0 or 1 for a normalised format) qualify.
pub(crate) fn clear_source(targets: &[([f64; 4], bool)]) -> Option<String> {
    let exact = |v: f64, normalised: bool| {
        if normalised {
            v == 0.0 || v == 1.0
        } else {
            v.is_finite() && half::f16::from_f64(v).to_f64() == v
        }
    };
    if !targets
        .iter()
        .all(|(c, normalised)| c.iter().all(|&v| exact(v, *normalised)))
    {
        return None;
    }
    let mut source = String::from(
        "// Generated: the partial clear (bounce-gpu partial.rs).\n\
         @vertex\n\
         fn partial_clear_vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {\n    \
         let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));\n    \
         return vec4<f32>(uv * 2.0 - 1.0, 1.0, 1.0);\n}\n",
    );
    if !targets.is_empty() {
        source.push_str("struct Cleared {\n");
        for k in 0..targets.len() {
            source.push_str(&format!("    @location({k}) t{k}: vec4<f32>,\n"));
        }
        source.push_str("}\n@fragment\nfn partial_clear_fs() -> Cleared {\n    return Cleared(");
        let values: Vec<String> = targets
            .iter()
            .map(|(c, _)| {
                let v: Vec<String> = c.iter().map(|&x| format!("{:?}", x as f32)).collect();
                format!("vec4<f32>({})", v.join(", "))
            })
            .collect();
        source.push_str(&values.join(", "));
        source.push_str(");\n}\n");
    }
    Some(source)
}

impl ChangeState {
    /// After a frame: what each drawing step that ran drew with.
    pub(crate) fn record_drawn(
        &mut self,
        keys: &IdVec<StepId, StepKey>,
        bases: &IdVec<StepId, u64>,
        run: &IdVec<StepId, bool>,
        objects: &Objects,
    ) {
        for (i, key) in keys.enumerate() {
            if run.get(i).copied().unwrap_or(false)
                && key.geometry.draws
                && let Some(slot) = self.drawn_with.get_mut(i)
            {
                *slot = Some(DrawnWith {
                    base: bases[i],
                    current: objects.current.clone(),
                    previous: objects.previous.clone(),
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x0: u32, y0: u32, x1: u32, y1: u32) -> Rect {
        Rect { x0, y0, x1, y1 }
    }

    #[test]
    fn overlapping_rectangles_merge_and_apart_ones_stay_apart() {
        // a and b overlap; c overlaps the union of a and b only; d is apart.
        let (a, b) = (rect(0, 0, 4, 4), rect(3, 3, 6, 6));
        let (c, d) = (rect(5, 0, 8, 4), rect(20, 20, 22, 22));
        assert_eq!(merge(vec![d, a, c, b]), vec![rect(0, 0, 8, 6), d]);
        assert_eq!(merge(vec![a, d]), vec![a, d]);
        // Too many apart: one rectangle round them all.
        let many: Vec<Rect> = (0..MAX_PARTS as u32 + 1)
            .map(|i| rect(3 * i, 0, 3 * i + 1, 1))
            .collect();
        assert_eq!(merge(many), vec![rect(0, 0, 3 * MAX_PARTS as u32 + 1, 1)]);
        assert!(merge(Vec::new()).is_empty());
    }

    #[test]
    fn the_clear_shader_writes_each_targets_value_and_refuses_inexact_ones() {
        let source = clear_source(&[([0.0, 0.0, 0.0, 0.0], false), ([1.0, 0.5, 0.0, 1.0], true)]);
        assert!(
            source.is_none(),
            "0.5 in a normalised target may round otherwise"
        );
        let source = clear_source(&[([0.0; 4], false), ([0.25, 1.0, 0.0, 1.0], false)])
            .expect("exact values");
        let module = naga::front::wgsl::parse_str(&source).expect("valid WGSL");
        assert_eq!(module.entry_points.len(), 2);
        assert!(
            source.contains("vec4<f32>(0.25, 1.0, 0.0, 1.0)"),
            "{source}"
        );
        // Depth only: no fragment stage.
        let depth = clear_source(&[]).expect("depth only");
        assert_eq!(
            naga::front::wgsl::parse_str(&depth)
                .expect("valid")
                .entry_points
                .len(),
            1
        );
        assert!(clear_source(&[([1e-9, 0.0, 0.0, 0.0], false)]).is_none());
    }
}
