//! Host passes: a kernel the runtime runs on the CPU between GPU passes (`Host(kernel: ..)`).
//! Its inputs are read back after what the frame encoded before it, its output uploaded before
//! what follows; change tracking treats it as any pass, so a still view runs it while its
//! history fills and then nothing. Open Image Denoise (the `oidn` kernel) with the feature; a
//! build without it, or a machine without the library, refuses a pipeline naming it at load.

use crate::common::run::assert_refused;
use crate::common::{read, request, scratch, session};
use bounce_gpu::ImageF32;

const SCENE: &str = "assets/scenes/cornell_box.ron";
const SIZE: (u32, u32) = (64, 48);

/// Renders a still view of `pipeline` (history capped at 4 frames) and checks that `host` runs
/// in each of the 4 frames, once, and in no later frame, which runs nothing. Returns the host
/// pass's input and output as the last frame left them.
fn still_view(pipeline: &str, host: &str, input: &str, output: &str) -> (ImageF32, ImageF32) {
    let s = session(pipeline, SCENE);
    // Every texture kept apart, so the host pass's input can be read back after the frame.
    let req = request(&s, SIZE, &["temporal.max_history=4", "rsm.size=64"]);
    let renderer = s.renderer(&req).expect("renderer");
    let inputs = s.frame_inputs(&req).expect("frame inputs");
    for i in 0..4 {
        let report = renderer.render(&s.gpu, &inputs).expect("the frame renders");
        let runs = report.steps.iter().filter(|n| *n == host).count();
        assert_eq!(runs, 1, "frame {i} runs `{host}` once: {:?}", report.steps);
        if let Some(times) = &report.times {
            assert_eq!(times.ms.len(), report.steps.len(), "one time per step");
        }
    }
    let (i, o) = (read(&s, &renderer, input), read(&s, &renderer, output));
    for later in 4..7 {
        let report = renderer.render(&s.gpu, &inputs).expect("the frame renders");
        assert!(
            report.steps.is_empty(),
            "frame {later} of a full history runs nothing: {:?}",
            report.steps
        );
    }
    (i, o)
}

fn peak(image: &ImageF32) -> f32 {
    image
        .data
        .iter()
        .flat_map(|p| &p[..3])
        .fold(0.0, |m, v| m.max(*v))
}

fn a_still_view_runs_a_host_pass_until_its_history_is_full_then_nothing() {
    let (input, output) = still_view(
        "tests/fixtures/host/sanitize.ron",
        "sanitize",
        "indirect.denoised",
        "host.output",
    );
    assert!(peak(&input) > 0.01, "the indirect light is not black");
    assert_eq!(
        input.data, output.data,
        "read back, copied and uploaded, the image is unchanged"
    );
}

#[cfg(feature = "oidn")]
fn a_still_view_denoises_with_oidn_until_its_history_is_full_then_runs_nothing() {
    let (input, output) = still_view(
        "pipelines/converge_oidn.ron",
        "oidn",
        "denoise.3",
        "oidn.output",
    );
    assert_eq!(
        output.first_non_finite(),
        None,
        "the denoised light is finite"
    );
    assert!(peak(&output) > 0.01, "the denoised light is not black");
    assert_ne!(input.data, output.data, "OIDN changed the image");
}

#[cfg(feature = "oidn")]
fn a_missing_oidn_library_is_refused_at_load_saying_how_to_get_it() {
    let out = scratch("host_missing_library").join("x.png");
    let o = crate::common::run::command(&[
        "render",
        "--pipeline",
        "pipelines/rsm_oidn.ron",
        "--size",
        "32x24",
    ])
    .arg("--out")
    .arg(&out)
    .env("OIDN_DIR", "/nonexistent/oidn")
    .output()
    .expect("bounce runs");
    assert_refused(
        &o,
        "OIDN_DIR without the library",
        &[
            "oidn",
            "cannot load Open Image Denoise",
            "/nonexistent/oidn/lib/",
            "fetch_oidn.sh",
        ],
    );
    assert!(!out.exists(), "nothing is written");
}

#[cfg(not(feature = "oidn"))]
fn a_pipeline_naming_oidn_is_refused_without_the_feature_saying_how_to_enable_it() {
    let out = scratch("host_without_feature").join("x.png");
    let o = crate::common::run::render(&out, &["--pipeline", "pipelines/rsm_oidn.ron"]);
    assert_refused(
        &o,
        "OIDN in a build without the feature",
        &[
            "pass `oidn`",
            "host kernel `oidn` is not available",
            "--features oidn",
            "fetch_oidn.sh",
        ],
    );
    assert!(!out.exists(), "nothing is written");
    // Switched off, the pass is culled and its kernel never asked for.
    let o = crate::common::run::render(
        &out,
        &[
            "--pipeline",
            "pipelines/rsm_oidn.ron",
            "--set",
            "oidn.enabled=false",
        ],
    );
    crate::common::run::assert_ran(&o, "OIDN switched off");
}

#[cfg(feature = "oidn")]
tests!(
    Core: [
        a_still_view_runs_a_host_pass_until_its_history_is_full_then_nothing,
        a_still_view_denoises_with_oidn_until_its_history_is_full_then_runs_nothing,
    ],
    Gpu: [a_missing_oidn_library_is_refused_at_load_saying_how_to_get_it],
);

#[cfg(not(feature = "oidn"))]
tests!(
    Core: [a_still_view_runs_a_host_pass_until_its_history_is_full_then_nothing],
    Gpu: [a_pipeline_naming_oidn_is_refused_without_the_feature_saying_how_to_enable_it],
);
