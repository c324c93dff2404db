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

/// The frames a still view's history holds in these tests.
const HISTORY: usize = 4;

/// Renders a still view of `pipeline` (history capped at [`HISTORY`] frames, `sets` applied)
/// and checks that `host` runs in each frame of the history, once, and in no later frame, which
/// runs nothing. Returns the host pass's input and output after each frame of the history.
fn still_view(
    pipeline: &str,
    sets: &[&str],
    (host, input, output): (&str, &str, &str),
) -> Vec<(ImageF32, ImageF32)> {
    let s = session(pipeline, SCENE);
    let history = format!("temporal.max_history={HISTORY}");
    let sets: Vec<&str> = [history.as_str(), "rsm.size=64"]
        .into_iter()
        .chain(sets.iter().copied())
        .collect();
    // Every texture kept apart, so the host pass's input can be read back after the frame.
    let req = request(&s, SIZE, &sets);
    let renderer = s.renderer(&req).expect("renderer");
    let inputs = s.frame_inputs(&req).expect("frame inputs");
    let mut frames = Vec::new();
    for i in 0..HISTORY {
        let report = renderer.render(&s.gpu, &inputs).expect("the frame renders");
        let runs = report.steps.iter().filter(|n| *n == host).count();
        assert_eq!(runs, 1, "frame {i} runs `{host}` once: {:?}", report.steps);
        if let Some(times) = &report.times {
            assert_eq!(times.ms.len(), report.steps.len(), "one time per step");
        }
        frames.push((read(&s, &renderer, input), read(&s, &renderer, output)));
    }
    for later in HISTORY..HISTORY + 3 {
        let report = renderer.render(&s.gpu, &inputs).expect("the frame renders");
        assert!(
            report.steps.is_empty(),
            "frame {later} of a full history runs nothing: {:?}",
            report.steps
        );
    }
    frames
}

/// The last frame's (input, output) of [`still_view`].
fn last(frames: Vec<(ImageF32, ImageF32)>) -> (ImageF32, ImageF32) {
    frames.into_iter().last().expect("a history of frames")
}

/// Each frame's input differs from the one before: the accumulation (and with jitter, the
/// G-buffer) changed it, which is why the host pass runs in every frame of the history.
fn assert_inputs_change(frames: &[(ImageF32, ImageF32)], what: &str) {
    for (i, pair) in frames.windows(2).enumerate() {
        assert_ne!(
            pair[0].0.data,
            pair[1].0.data,
            "{what}: frame {} gives the host pass the same input as frame {i}",
            i + 1
        );
    }
}

fn peak(image: &ImageF32) -> f32 {
    image
        .data
        .iter()
        .flat_map(|p| &p[..3])
        .fold(0.0, |m, v| m.max(*v))
}

const SANITIZE: (&str, &str, &str) = ("sanitize", "indirect.denoised", "host.output");

fn a_still_view_runs_a_host_pass_until_its_history_is_full_then_nothing() {
    let (input, output) = last(still_view(
        "tests/fixtures/host/sanitize.ron",
        &[],
        SANITIZE,
    ));
    assert!(peak(&input) > 0.01, "the indirect light is not black");
    assert_eq!(
        input.data, output.data,
        "read back, copied and uploaded, the image is unchanged"
    );
}

/// The default's jittered frames (`taa.enabled`, its colour history after `composite`): the
/// host pass still runs once a frame while the history fills and then never, and every
/// frame's own image goes through it, which the colour history then averages.
fn a_host_pass_in_jittered_frames_runs_while_the_history_fills_then_nothing() {
    let frames = still_view(
        "tests/fixtures/host/sanitize.ron",
        &["taa.enabled=true"],
        SANITIZE,
    );
    assert_inputs_change(&frames, "jittered");
    for (i, (input, output)) in frames.iter().enumerate() {
        assert_eq!(input.data, output.data, "frame {i}: the copy is the input");
    }
}

#[cfg(feature = "oidn")]
const OIDN: (&str, &str, &str) = ("oidn", "denoise.3", "oidn.output");

#[cfg(feature = "oidn")]
fn assert_denoised(input: &ImageF32, output: &ImageF32, what: &str) {
    assert_eq!(
        output.first_non_finite(),
        None,
        "{what}: the denoised light is finite"
    );
    assert!(
        peak(output) > 0.01,
        "{what}: the denoised light is not black"
    );
    assert_ne!(input.data, output.data, "{what}: OIDN changed the image");
}

#[cfg(feature = "oidn")]
fn a_still_view_denoises_with_oidn_until_its_history_is_full_then_runs_nothing() {
    let (input, output) = last(still_view("pipelines/converge_oidn.ron", &[], OIDN));
    assert_denoised(&input, &output, "centre-sampled");
}

/// converge_oidn.ron as it ships: jittered frames and the colour history (`taa.enabled`, on by
/// default). OIDN denoises the grid's accumulated lighting, which changes every frame of the
/// history, so it runs in each (the colour history averages the denoised frames) and then,
/// with everything else, never again.
#[cfg(feature = "oidn")]
fn with_jittered_frames_oidn_runs_in_each_frame_of_the_history_then_never() {
    let frames = still_view("pipelines/converge_oidn.ron", &["taa.enabled=true"], OIDN);
    assert_inputs_change(&frames, "jittered");
    for (i, (input, output)) in frames.iter().enumerate() {
        assert_denoised(input, output, &format!("frame {i}"));
    }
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
        a_host_pass_in_jittered_frames_runs_while_the_history_fills_then_nothing,
        a_still_view_denoises_with_oidn_until_its_history_is_full_then_runs_nothing,
        with_jittered_frames_oidn_runs_in_each_frame_of_the_history_then_never,
    ],
    Gpu: [a_missing_oidn_library_is_refused_at_load_saying_how_to_get_it],
);

#[cfg(not(feature = "oidn"))]
tests!(
    Core: [
        a_still_view_runs_a_host_pass_until_its_history_is_full_then_nothing,
        a_host_pass_in_jittered_frames_runs_while_the_history_fills_then_nothing,
    ],
    Gpu: [a_pipeline_naming_oidn_is_refused_without_the_feature_saying_how_to_enable_it],
);
