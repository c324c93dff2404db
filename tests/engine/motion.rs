//! History that follows motion (pipelines/converge.ron, docs/converging.md#motion): a block
//! slides across the floor of the open box (assets/scenes/cornell_box_moving_block.ron), moved
//! frame by frame with `Renderer::set_transforms`. The G-buffer says where each point was a frame
//! ago; its shadow and its bounce follow it; the floor it uncovers shows the floor, not a trail of
//! the block; once it stops, the image converges to a fresh renderer's at its new place within
//! the history's cap; nothing turns NaN or Inf over 200 frames of motion.

use crate::common::{assert_finite_resources, image4, read, request, session, share_of};
use bounce::session::{FrameRequest, Session};
use bounce_gpu::{FrameReport, ImageF32, Renderer};
use bounce_reference::metrics;
use bounce_scene::{Camera, Transform};
use glam::{Vec3, Vec4};

const PIPELINE: &str = "pipelines/converge.ron";
const SCENE: &str = "assets/scenes/cornell_box_moving_block.ron";
/// Large enough for the block's shadow (36 x 80 mm on the floor) to cover tens of pixels.
const SIZE: (u32, u32) = (160, 120);
/// Where the block starts (its centre's x, mm), and how far it slides per frame and in all.
const START_X: f32 = 385.0;
const STEP: f32 = 10.0;
const STEPS: u32 = 8;

struct Motion {
    s: Session,
    req: FrameRequest,
    /// The block's index among the scene's objects.
    block: usize,
}

impl Motion {
    /// Without jitter unless `sets` turns it on (common::params): the tests of the indirect
    /// history compare frames with fresh renderers' sampled at the same points.
    fn new(size: (u32, u32), sets: &[&str]) -> Motion {
        let s = session(PIPELINE, SCENE);
        let mut sets = sets.to_vec();
        sets.push("rsm.size=64");
        let req = request(&s, size, &sets);
        let block = s
            .scene
            .object_index("block")
            .expect("the scene has a block");
        Motion { s, req, block }
    }

    /// Every object's transform with the block's centre at `x` (mm), its scale `scale` times
    /// the scene's.
    fn transforms(&self, x: f32, scale: f32) -> Vec<Transform> {
        let mut t = self.s.scene.object_transforms_at(0.0);
        t[self.block].translation.x = x;
        t[self.block].scale *= scale;
        t
    }

    fn frame(&self, renderer: &Renderer, camera: &Camera) -> FrameReport {
        let inputs = self
            .s
            .frame_inputs_with_camera(&self.req, camera)
            .expect("frame inputs");
        renderer
            .render(&self.s.gpu, &inputs)
            .expect("the frame renders")
    }

    /// A renderer of its own with the block at `x`, after `frames` still frames.
    fn fresh(&self, x: f32, frames: u32, sets: &[&str]) -> Renderer {
        let mut req = self.req.clone();
        for set in sets {
            req.params
                .set_assignment(&self.s.graph.loaded.pipeline.parameters, set)
                .expect("valid");
        }
        let renderer = self.s.renderer(&req).expect("renderer");
        renderer
            .set_transforms(&self.transforms(x, 1.0))
            .expect("the block moves");
        let inputs = self
            .s
            .frame_inputs_with_camera(&req, &self.s.scene.camera)
            .expect("frame inputs");
        for _ in 0..frames {
            renderer.render(&self.s.gpu, &inputs).expect("renders");
        }
        renderer
    }

    fn read(&self, renderer: &Renderer, name: &str) -> ImageF32 {
        read(&self.s, renderer, name)
    }
}

/// The history length of every grid sample that sees geometry.
fn lengths(m: &Motion, renderer: &Renderer) -> Vec<f32> {
    let position = m.read(renderer, "lo.position");
    m.read(renderer, "temporal.lighting")
        .data
        .iter()
        .zip(&position.data)
        .filter(|(_, p)| p[3] > 0.5)
        .map(|(l, _)| l[3])
        .collect()
}

fn luminance(p: &[f32; 4]) -> f32 {
    0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]
}

/// Whether G-buffer position `p` (normal `n`) is the floor beside the block's path: the free
/// floor between the short block's shadow (x < 340) and the red wall, in front of the tall
/// block.
fn beside_the_path(p: &[f32; 4], n: &[f32; 4]) -> bool {
    p[3] > 0.5
        && p[1].abs() < 1.0
        && n[1] > 0.9
        && (350.0..549.0).contains(&p[0])
        && (40.0..200.0).contains(&p[2])
}

/// The world x of the centroid of the block's shadow: the floor beside the path where the direct
/// light is under half the lit floor's (the sun's light on a flat floor is uniform).
fn shadow_centroid(direct: &ImageF32, position: &ImageF32, normal: &ImageF32) -> (f32, usize) {
    let floor: Vec<usize> = (0..direct.data.len())
        .filter(|&i| beside_the_path(&position.data[i], &normal.data[i]))
        .collect();
    let lit = floor
        .iter()
        .map(|&i| luminance(&direct.data[i]))
        .fold(0.0f32, f32::max);
    assert!(lit > 0.0, "the sun lights the floor beside the path");
    let shadow: Vec<f32> = floor
        .iter()
        .filter(|&&i| luminance(&direct.data[i]) < 0.5 * lit)
        .map(|&i| position.data[i][0])
        .collect();
    assert!(!shadow.is_empty(), "the block casts a shadow on the floor");
    (
        shadow.iter().sum::<f32>() / shadow.len() as f32,
        shadow.len(),
    )
}

/// The relative RMSE of `a` against `b` over the pixels `pixels` lists (rgb).
fn relative_rmse(a: &ImageF32, b: &ImageF32, pixels: &[usize]) -> f64 {
    let mut mask = vec![false; a.data.len()];
    for &i in pixels {
        mask[i] = true;
    }
    let e = metrics::relative_rmse(&image4(a.clone()), &image4(b.clone()), &mask)
        .expect("images of one size");
    assert!(
        e.is_finite(),
        "the reference has light on the pixels compared"
    );
    e
}

/// The pixels where the block stood at `x0` and no longer stands: the floor it uncovered.
fn uncovered(before: &ImageF32, after: &ImageF32, after_normal: &ImageF32) -> Vec<usize> {
    (0..before.data.len())
        .filter(|&i| {
            let (b, a, n) = (&before.data[i], &after.data[i], &after_normal.data[i]);
            // On the block before (above the floor), on the floor now.
            b[3] > 0.5 && b[1] > 2.0 && a[3] > 0.5 && a[1].abs() < 1.0 && n[1] > 0.9
        })
        .collect()
}

fn a_moving_blocks_shadow_and_bounce_follow_it_and_it_leaves_no_trail() {
    let m = Motion::new(SIZE, &[]);
    let camera = m.s.scene.camera;
    let renderer = m.s.renderer(&m.req).expect("renderer");
    // Converged where it starts: the clock stands still after the cap.
    for _ in 0..32 {
        m.frame(&renderer, &camera);
    }
    let position_before = m.read(&renderer, "gbuffer.position");
    let normal = m.read(&renderer, "gbuffer.normal");
    let (mut centroid, _) =
        shadow_centroid(&m.read(&renderer, "direct"), &position_before, &normal);
    let diagonal = {
        let b = m.s.scene.bounds.expect("bounds");
        (b.max - b.min).length()
    };
    let mut x = START_X;
    for k in 0..STEPS {
        x += STEP;
        renderer
            .set_transforms(&m.transforms(x, 1.0))
            .expect("the block moves");
        let report = m.frame(&renderer, &camera);
        assert!(
            report.clock.objects_moved && !report.clock.moved,
            "frame {k}: the clock saw the block move, not the camera"
        );
        // While the block moves every history is a short moving average (temporal.motion_frames,
        // 4 by default).
        let longest = lengths(&m, &renderer).into_iter().fold(0.0f32, f32::max);
        assert_eq!(
            longest, 4.0,
            "frame {k}: histories capped at 4 while the block moves"
        );
        // The G-buffer says where each point was, as its displacement since (the current less
        // the previous position is the motion's negative): a step back along x on the block,
        // none on everything else.
        let position = m.read(&renderer, "gbuffer.position");
        let previous = m.read(&renderer, "gbuffer.previous");
        let (mut on_block, mut still) = (0, 0);
        for (p, q) in position.data.iter().zip(&previous.data) {
            if p[3] < 0.5 {
                continue;
            }
            assert!(q[3] > 0.5, "geometry has a previous position");
            let d = -Vec4::from_array(*q).truncate();
            // Nothing but the floor (at y = 0) and the block is there (the blocks of the box
            // are at x < 290 and z > 247).
            let block = p[1] > 1e-3 && (340.0..520.0).contains(&p[0]) && p[2] < 170.0;
            if block {
                assert!(
                    (d - Vec3::new(STEP, 0.0, 0.0)).length() < 1e-3 * diagonal,
                    "frame {k}: a point on the block moved by {d}, not ({STEP}, 0, 0)"
                );
                on_block += 1;
            } else if !block {
                assert!(
                    d.length() <= 1e-6 * diagonal,
                    "frame {k}: a still surface moved by {d}"
                );
                still += 1;
            }
        }
        assert!(
            on_block > 50 && still > 1000,
            "{on_block} block pixels, {still} still"
        );
        // The direct light (not accumulated) is a fresh renderer's: the shadow map followed.
        let direct = m.read(&renderer, "direct");
        let fresh_direct = m.read(&m.fresh(x, 1, &[]), "direct");
        let worst = direct
            .data
            .iter()
            .zip(&fresh_direct.data)
            .flat_map(|(a, b)| (0..3).map(move |c| (a[c] - b[c]).abs()))
            .fold(0.0f32, f32::max);
        assert!(
            worst <= 1e-4,
            "frame {k}: the direct light is {worst} from a fresh renderer's"
        );
        let (now, pixels) =
            shadow_centroid(&direct, &position, &m.read(&renderer, "gbuffer.normal"));
        let moved = now - centroid;
        assert!(
            (moved - STEP).abs() <= 0.5 * STEP,
            "frame {k}: the shadow's centroid moved {moved} mm ({pixels} pixels), the block {STEP}"
        );
        centroid = now;
    }
    // The last frame of the motion against fresh renderers converged with the block where it
    // ended and where it started.
    let hdr = m.read(&renderer, "hdr");
    let indirect = m.read(&renderer, "indirect.denoised");
    let position_after = m.read(&renderer, "gbuffer.position");
    let normal_after = m.read(&renderer, "gbuffer.normal");
    let at_end = m.fresh(x, 32, &[]);
    let at_start = m.fresh(START_X, 32, &[]);
    // The floor the block uncovered shows the floor.
    let left = uncovered(&position_before, &position_after, &normal_after);
    assert!(
        left.len() > 100,
        "the block uncovered {} pixels",
        left.len()
    );
    let trail = relative_rmse(&hdr, &m.read(&at_end, "hdr"), &left);
    let block_there = relative_rmse(&m.read(&at_start, "hdr"), &m.read(&at_end, "hdr"), &left);
    let fresh_indirect = m.read(&at_end, "indirect.denoised");
    let trail_indirect = relative_rmse(&indirect, &fresh_indirect, &left);
    // What a history of one to four frames is from 32 there: a fresh renderer's 1, 2 and 4.
    let young: Vec<f64> = [1, 2, 4]
        .iter()
        .map(|&n| {
            relative_rmse(
                &m.read(&m.fresh(x, n, &[]), "indirect.denoised"),
                &fresh_indirect,
                &left,
            )
        })
        .collect();
    eprintln!(
        "uncovered floor ({} pixels): {:.1}% from the fresh image there (indirect {:.1}%; a \
         fresh renderer's 1, 2, 4 frames {:.1}%, {:.1}%, {:.1}%), the block {:.1}%",
        left.len(),
        100.0 * trail,
        100.0 * trail_indirect,
        100.0 * young[0],
        100.0 * young[1],
        100.0 * young[2],
        100.0 * block_there
    );
    // Measured: 1.4% (the final image) and 25.9% (the indirect light, a fresh renderer's first
    // frame 28.4%); reading the history of the same pixel, as before motion vectors, left 5.3%
    // and 95.3%: the block's light trailing on the floor.
    assert!(
        trail < 0.03,
        "the uncovered floor is {:.1}% from a fresh renderer's (the block there: {:.1}%)",
        100.0 * trail,
        100.0 * block_there
    );
    assert!(
        trail_indirect <= 1.2 * young[0],
        "the uncovered floor's indirect light is {:.1}% from a fresh renderer's 32 frames, its \
         first frame {:.1}%: the block's light trails",
        100.0 * trail_indirect,
        100.0 * young[0]
    );
    // The bounce followed: around the block's path the indirect light is closer to the fresh
    // image where the block is than to the one where it was.
    let near: Vec<usize> = (0..indirect.data.len())
        .filter(|&i| beside_the_path(&position_after.data[i], &normal_after.data[i]))
        .collect();
    let to_end = relative_rmse(&indirect, &m.read(&at_end, "indirect.denoised"), &near);
    let to_start = relative_rmse(&indirect, &m.read(&at_start, "indirect.denoised"), &near);
    eprintln!(
        "indirect beside the path ({} pixels): {:.1}% from the block's new place, {:.1}% from its old",
        near.len(),
        100.0 * to_end,
        100.0 * to_start
    );
    assert!(
        to_end < 0.5 * to_start,
        "the indirect light beside the path is {:.1}% from the fresh image at the block's new \
         place and {:.1}% from its old: the bounce did not follow",
        100.0 * to_end,
        100.0 * to_start
    );
}

/// The colour history (shaders/antialias.wgsl) while the block slides: the floor it uncovered at
/// least four frames before the last holds no trace of the block (under 2% of the difference the
/// block made there).
fn the_colour_history_leaves_no_ghost_of_the_block() {
    let m = Motion::new(SIZE, &["taa.enabled=true"]);
    let camera = m.s.scene.camera;
    let renderer = m.s.renderer(&m.req).expect("renderer");
    for _ in 0..32 {
        m.frame(&renderer, &camera);
    }
    let position_before = m.read(&renderer, "gbuffer.position");
    let mut x = START_X;
    let mut uncovered_early = Vec::new();
    for k in 0..STEPS {
        x += STEP;
        renderer
            .set_transforms(&m.transforms(x, 1.0))
            .expect("the block moves");
        m.frame(&renderer, &camera);
        if k + 4 == STEPS {
            let position = m.read(&renderer, "gbuffer.position");
            let normal = m.read(&renderer, "gbuffer.normal");
            uncovered_early = uncovered(&position_before, &position, &normal);
        }
    }
    assert!(
        uncovered_early.len() > 50,
        "the block uncovered {} pixels four frames before the last",
        uncovered_early.len()
    );
    let at_end = m.fresh(x, 32, &["taa.enabled=true"]);
    let at_start = m.fresh(START_X, 32, &["taa.enabled=true"]);
    let fresh = m.read(&at_end, "taa.final");
    let moved = m.read(&renderer, "taa.final");
    let block = m.read(&at_start, "taa.final");
    let trace = share_of(&moved, &fresh, &block, &uncovered_early);
    let ghost = relative_rmse(&moved, &fresh, &uncovered_early);
    let block_there = relative_rmse(&block, &fresh, &uncovered_early);
    eprintln!(
        "uncovered floor ({} pixels): the colour history {:.2}% from a fresh still view (the block \
         there {:.1}%), the block's share in it {:.4}",
        uncovered_early.len(),
        100.0 * ghost,
        100.0 * block_there,
        trace
    );
    assert!(
        trace.abs() < 0.02,
        "the uncovered floor's colour history holds {trace:.4} of the block's colour"
    );
}

fn after_the_block_stops_the_image_converges_to_a_fresh_renderers_within_the_cap() {
    let m = Motion::new(SIZE, &[]);
    let camera = m.s.scene.camera;
    let renderer = m.s.renderer(&m.req).expect("renderer");
    for _ in 0..32 {
        m.frame(&renderer, &camera);
    }
    let mut x = START_X;
    for _ in 0..STEPS {
        x += STEP;
        renderer
            .set_transforms(&m.transforms(x, 1.0))
            .expect("the block moves");
        m.frame(&renderer, &camera);
    }
    // Stopped: frames until the clock stands still, at most the cap's 32 and the one after the
    // motion that writes the last transforms.
    let mut frames = 0;
    loop {
        let report = m.frame(&renderer, &camera);
        assert!(!report.clock.objects_moved, "the block stands still");
        if report.steps.is_empty() {
            break;
        }
        frames += 1;
        assert!(frames <= 33, "still accumulating after {frames} frames");
    }
    // Every history grew back to the cap, the floor the block uncovered in its last step too.
    for len in lengths(&m, &renderer) {
        assert_eq!(len, 32.0, "{frames} frames after the stop");
    }
    let indirect = m.read(&renderer, "indirect.denoised");
    let position = m.read(&renderer, "gbuffer.position");
    let geometry: Vec<usize> = (0..position.data.len())
        .filter(|&i| position.data[i][3] > 0.5)
        .collect();
    // The reference: 256 frames of a fresh renderer with the block there; the fresh renderer's
    // own level: its 32 frames.
    let reference = m.fresh(x, 256, &["temporal.max_history=256"]);
    let reference = m.read(&reference, "indirect.denoised");
    let fresh = m.read(&m.fresh(x, 32, &[]), "indirect.denoised");
    let moved = relative_rmse(&indirect, &reference, &geometry);
    let own = relative_rmse(&fresh, &reference, &geometry);
    eprintln!(
        "{frames} frames after the stop: {:.2}% from the reference, a fresh renderer's 32 frames \
         {:.2}%",
        100.0 * moved,
        100.0 * own
    );
    // Measured: 3.47% against the fresh renderer's 3.61% (160x120); a history that read the
    // same pixel while the block moved (no motion vectors) left 4.27%.
    assert!(
        moved <= 1.1 * own,
        "after the stop the image is {:.2}% from the converged one, a fresh renderer {:.2}%",
        100.0 * moved,
        100.0 * own
    );
}

/// Towards the camera, 12 mm a frame (more than temporal.max_distance, 1% of the box's 960 mm
/// diagonal): where the block's front face is now, the previous frame saw the face 12 mm further
/// back, so only reprojecting where each point was (gbuffer.previous) finds its history.
fn a_block_moving_towards_the_camera_keeps_its_own_history() {
    let m = Motion::new(SIZE, &["temporal.motion_frames=8"]);
    let camera = m.s.scene.camera;
    let renderer = m.s.renderer(&m.req).expect("renderer");
    for _ in 0..8 {
        m.frame(&renderer, &camera);
    }
    let mut transforms = m.transforms(START_X, 1.0);
    for k in 0..6 {
        transforms[m.block].translation.z -= 12.0;
        renderer
            .set_transforms(&transforms)
            .expect("the block moves");
        m.frame(&renderer, &camera);
        // The front face (z = 80 at the start, facing the camera) on the grid.
        let front_z = 80.0 - 12.0 * (k + 1) as f32;
        let position = m.read(&renderer, "lo.position");
        let normal = m.read(&renderer, "lo.normal");
        let lighting = m.read(&renderer, "temporal.lighting");
        let front: Vec<f32> = (0..position.data.len())
            .filter(|&i| {
                let (p, n) = (&position.data[i], &normal.data[i]);
                p[3] > 0.5 && (p[2] - front_z).abs() < 0.5 && n[2] < -0.9
            })
            .map(|i| lighting.data[i][3])
            .collect();
        let kept = front.iter().filter(|&&len| len > 1.0).count();
        assert!(
            front.len() > 20 && kept * 10 >= front.len() * 8,
            "frame {k}: {kept} of the front face's {} grid samples kept their history",
            front.len()
        );
    }
}

fn no_history_turns_nan_or_inf_over_200_frames_of_motion() {
    finite_over_200_frames_of_motion(&[], &[]);
}

/// The same with the grid's reservoirs reused across pixels and frames: a moving block's
/// reservoirs (last frame's VPLs, reprojected) stay finite too.
fn no_reservoir_turns_nan_or_inf_over_200_frames_of_motion_with_reuse() {
    let reservoirs = [
        "reused.indirect",
        "reused.reservoir",
        "reused.emitted",
        "reused.vpl",
    ];
    finite_over_200_frames_of_motion(&["reuse.enabled=true"], &reservoirs);
}

fn finite_over_200_frames_of_motion(sets: &[&str], more: &[&str]) {
    let mut all = vec![
        "rsm.vpl_count=8",
        "edge.enabled=true",
        "temporal.motion_frames=2",
        "taa.enabled=true",
    ];
    all.extend_from_slice(sets);
    let m = Motion::new((32, 24), &all);
    let renderer = m.s.renderer(&m.req).expect("renderer");
    let base = m.s.scene.camera;
    for i in 0..200u32 {
        // Sliding, jumping out through the walls, shrinking to a sliver, growing past the tall block,
        // standing still; the camera orbiting for a while.
        let (x, scale) = match i / 20 % 5 {
            0 => (START_X + (i % 20) as f32 * 7.0, 1.0),
            1 => (if i % 2 == 0 { -400.0 } else { 900.0 }, 1.0),
            2 => (START_X, 1e-3 + (i % 20) as f32 * 0.2),
            3 => (START_X, 1.0),
            _ => (278.0 + (i % 20) as f32 * 40.0, 3.0),
        };
        renderer
            .set_transforms(&m.transforms(x, scale))
            .expect("the block moves");
        let camera = if i / 50 % 2 == 1 {
            base.orbited(i as f32 * 0.9)
        } else {
            base
        };
        m.frame(&renderer, &camera);
        if i % 10 == 9 {
            let mut histories = vec![
                "temporal.lighting",
                "temporal.moments",
                "edge.lighting",
                "indirect.denoised",
                "gbuffer.previous",
                "taa.final",
            ];
            histories.extend_from_slice(more);
            assert_finite_resources(&m.s, &renderer, &histories, i);
        }
    }
}

tests!(Gpu: [
    a_moving_blocks_shadow_and_bounce_follow_it_and_it_leaves_no_trail,
    a_block_moving_towards_the_camera_keeps_its_own_history,
    the_colour_history_leaves_no_ghost_of_the_block,
    after_the_block_stops_the_image_converges_to_a_fresh_renderers_within_the_cap,
    no_history_turns_nan_or_inf_over_200_frames_of_motion,
    no_reservoir_turns_nan_or_inf_over_200_frames_of_motion_with_reuse,
]);
