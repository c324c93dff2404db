//! Frame-to-frame state on the GPU: pipelines/converge.ron's temporal accumulation and
//! edge-aware filter on the Cornell box, on its grid (every `interp.factor`-th pixel, 2 by
//! default; the grid's albedo is white, so the gather's output is the lighting itself). Accumulation is the mean of the frames; reprojection
//! keeps the history of surfaces seen in both frames and starts again where a surface appears;
//! the history resets on a new renderer and a parameter change, but not on a light move (the
//! temporal gradients weigh it, light_gradients.rs), a camera move or a display setting; a still view stops after its cap; the filter keeps a
//! constant image and does not cross a right angle; the grid's edge pixels are listed and
//! gathered at full resolution, and those beyond the list's room keep the grid's value; nothing
//! turns NaN or Inf over 200 frames.

pub mod edges;
pub mod energy;
pub mod filter;
pub mod history;

use crate::common::{HALF_ROUNDING, assert_finite_resources, read, request, session};
use bounce::session::{FrameRequest, Session};
use bounce_gpu::{FrameReport, ImageF32, Renderer};
use bounce_scene::{Camera, Light};
use glam::{Mat4, Vec3, Vec4};

const PIPELINE: &str = "pipelines/converge.ron";
const SCENE: &str = "assets/scenes/cornell_box.ron";
const SIZE: (u32, u32) = (64, 48);

fn converge(sets: &[&str]) -> (Session, FrameRequest) {
    let s = session(PIPELINE, SCENE);
    let mut sets = sets.to_vec();
    sets.push("rsm.size=64");
    let req = request(&s, SIZE, &sets);
    (s, req)
}

fn frame(s: &Session, renderer: &Renderer, req: &FrameRequest, camera: &Camera) -> FrameReport {
    let inputs = s
        .frame_inputs_with_camera(req, camera)
        .expect("frame inputs");
    renderer.render(&s.gpu, &inputs).expect("the frame renders")
}

fn view_proj(s: &Session, req: &FrameRequest, camera: &Camera) -> Mat4 {
    let c = s
        .frame_inputs_with_camera(req, camera)
        .expect("frame inputs")
        .camera;
    c.projection * c.view
}

/// The history length (alpha of `temporal.lighting`) of every grid sample; 0 on the background.
fn lengths(s: &Session, renderer: &Renderer) -> Vec<f32> {
    read(s, renderer, "temporal.lighting")
        .data
        .iter()
        .map(|p| p[3])
        .collect()
}

/// Which grid samples see geometry.
fn geometry(s: &Session, renderer: &Renderer) -> Vec<bool> {
    read(s, renderer, "lo.position")
        .data
        .iter()
        .map(|p| p[3] > 0.5)
        .collect()
}
