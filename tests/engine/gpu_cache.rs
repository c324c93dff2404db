//! GPU objects across plans: a plan change takes pipelines, the scene's buffers and textures
//! from the session's cache, and with contents carried it reruns only the steps whose inputs
//! changed, with the image a fresh renderer makes. (Moved here from bounce-session's own tests so
//! that without an adapter the harness reports them ignored, with the reason, instead of passed.)

use crate::common::{request, session};
use bounce::session::{FrameRequest, Session};
use bounce_gpu::{ImageF32, Renderer};

/// A frame of `view` at 96x64 with `sets` applied, as the viewer asks it (textures pooled).
fn view_request(s: &Session, view: &str, sets: &[&str]) -> FrameRequest {
    FrameRequest {
        view: Some(view.to_owned()),
        keep_all: false,
        ..request(s, (96, 64), sets)
    }
}

/// The session of every test here: the seed's pipeline on the Cornell box.
fn cornell() -> Session {
    session("pipelines/rsm.ron", "assets/scenes/cornell_box.ron")
}

/// The output of `request` from a renderer with objects of its own.
fn fresh_output(s: &Session, request: &FrameRequest) -> ImageF32 {
    let plan = s.compile(request).expect("compiles");
    let r = Renderer::new(
        &s.gpu,
        s.graph.clone(),
        &s.shaders,
        plan,
        &bounce_gpu::SceneGeometry::of_scene(&s.scene),
    )
    .expect("builds");
    r.render(&s.gpu, &s.frame_inputs(request).expect("inputs"))
        .expect("renders");
    read_output(s, &r)
}

fn read_output(s: &Session, r: &Renderer) -> ImageF32 {
    let name = &r.graph().resources[r.plan().output].name;
    r.read(&s.gpu, name).expect("the output reads back")
}

/// Renders `request` through the session's cache; returns the steps run and the output.
fn cached(s: &Session, request: &FrameRequest) -> (Vec<String>, ImageF32) {
    let (r, report) = s.render(request).expect("renders");
    (report.steps, read_output(s, &r))
}

fn a_plan_change_reruns_only_what_it_changed_with_a_fresh_renderers_image() {
    let s = cornell();
    s.cache.set_carry_contents(true);
    let final_view = view_request(&s, "final", &[]);
    let (first, _) = cached(&s, &final_view);
    assert!(first.iter().any(|n| n == "gbuffer"), "{first:?}");
    let after_first = s.cache.stats();
    assert_eq!(after_first.scenes_uploaded, 1);

    // A view switch: the G-buffer the old plan wrote is still there.
    let albedo = view_request(&s, "albedo", &[]);
    let (steps, image) = cached(&s, &albedo);
    assert_eq!(steps, ["display"], "the albedo view after the final one");
    assert_eq!(image, fresh_output(&s, &albedo));

    // And back: every texture of the final plan is still in the pool with its contents.
    let (steps, image) = cached(&s, &final_view);
    assert_eq!(steps, ["display"], "the final view after the albedo one");
    assert_eq!(image, fresh_output(&s, &final_view));

    // RSM off: the G-buffer stays. The shadow map and the direct light rerun once: the Light
    // block's map fields (texel_scale, texel_area, resolution) are the RSM's while an RSM is
    // planned and the shadow map's once none is (`realise::light_resolutions`), and every shader
    // declares the whole block (shaders/lib/light.wgsl), so their uniform bytes change.
    let off = view_request(&s, "final", &["rsm.enabled=false"]);
    let (steps, image) = cached(&s, &off);
    assert!(
        !steps.iter().any(|n| n == "gbuffer"),
        "gbuffer reran: {steps:?}"
    );
    assert!(
        !steps.iter().any(|n| n == "rsm.sun"),
        "rsm.sun ran: {steps:?}"
    );
    assert!(steps.iter().any(|n| n == "composite"), "{steps:?}");
    assert_eq!(image, fresh_output(&s, &off));

    // A new RSM size: the light's maps and what reads them rerun, not the G-buffer.
    let bigger = view_request(&s, "final", &["rsm.size=128"]);
    let (steps, image) = cached(&s, &bigger);
    assert!(!steps.iter().any(|n| n == "gbuffer"), "{steps:?}");
    assert!(steps.iter().any(|n| n == "rsm.sun"), "{steps:?}");
    assert_eq!(image, fresh_output(&s, &bigger));

    let stats = s.cache.stats();
    assert_eq!(stats.scenes_uploaded, 1, "the scene is uploaded once");
    assert!(
        stats.pipelines_reused > 0 && stats.textures_reused > 0,
        "{stats:?}"
    );
}

fn without_carried_contents_a_new_renderer_runs_every_step() {
    let s = cornell();
    let final_view = view_request(&s, "final", &[]);
    let (first, _) = cached(&s, &final_view);
    let (again, image) = cached(&s, &final_view);
    assert_eq!(again, first, "objects are reused, contents are not trusted");
    assert_eq!(image, fresh_output(&s, &final_view));
    assert!(s.cache.stats().textures_reused > 0);
}

fn two_live_renderers_never_share_a_texture() {
    let s = cornell();
    s.cache.set_carry_contents(true);
    let a = view_request(&s, "final", &[]);
    let b = view_request(&s, "final", &["display.exposure=3"]);
    let (ra, _) = s.render(&a).expect("renders");
    let (rb, _) = s.render(&b).expect("renders");
    // Both alive: `b` got textures of its own, so `a`'s output is still `a`'s.
    assert_eq!(read_output(&s, &ra), fresh_output(&s, &a));
    assert_ne!(read_output(&s, &ra), read_output(&s, &rb));
}

tests!(Gpu: [
    a_plan_change_reruns_only_what_it_changed_with_a_fresh_renderers_image,
    without_carried_contents_a_new_renderer_runs_every_step,
    two_live_renderers_never_share_a_texture,
]);
