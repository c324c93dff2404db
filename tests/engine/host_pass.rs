//! Host passes: a kernel the runtime runs on the CPU between GPU passes (`Host(kernel: ..)`).
//! Its inputs are read back after what the frame encoded before it, its output uploaded before
//! what follows; change tracking treats it as any pass, so a still view runs it while its
//! history fills and then nothing. Open Image Denoise (the `oidn` kernel) with the feature; a
//! build without it, or a machine without the library, refuses a pipeline naming it at load.

#[cfg(feature = "oidn")]
use crate::common::image4;
use crate::common::run::assert_refused;
use crate::common::{read, request, scratch, session};
use bounce_gpu::{HOST_WAITING, ImageF32};
#[cfg(feature = "oidn")]
use bounce_reference::metrics;

const SCENE: &str = "assets/scenes/cornell_box.ron";
const SIZE: (u32, u32) = (64, 48);

/// The frames a still view's history holds in these tests.
const HISTORY: usize = 4;

/// When a still view's frames run a host pass's kernel.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Runs {
    /// In every frame of the history (its input changes in each).
    EachFrame,
    /// Once, in the frame that fills the history (`once_settled`); the frames before copy its
    /// input through.
    OnceSettled,
}

/// Renders a still view of `pipeline` (history capped at [`HISTORY`] frames, `sets` applied)
/// and checks that `host` runs its kernel as `runs` says, and that no later frame runs
/// anything. Returns the host pass's input and output after each frame of the history.
fn still_view(
    pipeline: &str,
    sets: &[&str],
    (host, input, output): (&str, &str, &str),
    runs: Runs,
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
    let waiting = format!("{host}{HOST_WAITING}");
    let mut frames = Vec::new();
    for i in 0..HISTORY {
        let report = renderer.render(&s.gpu, &inputs).expect("the frame renders");
        let count = |name: &str| report.steps.iter().filter(|n| *n == name).count();
        let kernel = runs == Runs::EachFrame || i + 1 == HISTORY;
        let expected = if kernel { (1, 0) } else { (0, 1) };
        assert_eq!(
            (count(host), count(&waiting)),
            expected,
            "frame {i}: `{host}` runs its kernel {}: {:?}",
            if kernel {
                "once"
            } else {
                "not (its input passes through)"
            },
            report.steps
        );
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
        Runs::EachFrame,
    ));
    assert!(peak(&input) > 0.01, "the indirect light is not black");
    assert_eq!(
        input.data, output.data,
        "read back, copied and uploaded, the image is unchanged"
    );
}

/// The default's jittered frames (`taa.enabled`, whose colour history adds the indirect light): the
/// host pass still runs once a frame while the history fills and then never, and every
/// frame's own image goes through it, which the colour history then averages.
fn a_host_pass_in_jittered_frames_runs_while_the_history_fills_then_nothing() {
    let frames = still_view(
        "tests/fixtures/host/sanitize.ron",
        &["taa.enabled=true"],
        SANITIZE,
        Runs::EachFrame,
    );
    assert_inputs_change(&frames, "jittered");
    for (i, (input, output)) in frames.iter().enumerate() {
        assert_eq!(input.data, output.data, "frame {i}: the copy is the input");
    }
}

/// `once_settled` (here `host.once`): the jittered frames of the history copy the input
/// through, the frame that fills it runs the kernel, and then nothing runs.
fn a_host_pass_once_settled_runs_its_kernel_once_when_the_history_is_full() {
    let frames = still_view(
        "tests/fixtures/host/sanitize.ron",
        &["taa.enabled=true", "host.once=true"],
        SANITIZE,
        Runs::OnceSettled,
    );
    assert_inputs_change(&frames, "jittered");
    for (i, (input, output)) in frames.iter().enumerate() {
        assert_eq!(
            input.data, output.data,
            "frame {i}: the output is the input"
        );
    }
}

/// The GPU steps a host pass's inputs do not come from (the direct light) and those after it
/// that need nothing it writes (the grid's edge passes) run on the GPU while its kernel runs;
/// those that read its output (`upsample` on) wait for the upload. The frame runs the same
/// steps as one that runs them in plan order with the GPU idle during the kernel, and is the
/// same texel for texel.
fn a_host_pass_overlaps_the_gpu_steps_that_need_nothing_it_writes() {
    let s = session("tests/fixtures/host/sanitize_grid.ron", SCENE);
    let req = request(&s, SIZE, &["rsm.size=64"]);
    let inputs = s.frame_inputs(&req).expect("frame inputs");
    let overlapped = s.renderer(&req).expect("renderer");
    let serial = s.renderer(&req).expect("renderer");
    serial.set_host_overlap(false);
    let a = overlapped
        .render(&s.gpu, &inputs)
        .expect("the frame renders");
    let b = serial.render(&s.gpu, &inputs).expect("the frame renders");
    let sorted = |steps: &[String]| {
        let mut s = steps.to_vec();
        s.sort();
        s
    };
    assert_eq!(sorted(&a.steps), sorted(&b.steps), "the same steps");
    assert!(b.overlapped.is_empty(), "serial: {:?}", b.overlapped);
    let position = |steps: &[String], name: &str| steps.iter().position(|n| n == name);
    assert!(position(&b.steps, "direct.sun") < position(&b.steps, "sanitize"));
    for during in ["direct.sun", "edge_accumulate"] {
        assert!(
            a.overlapped.iter().any(|n| n == during),
            "{during} runs during the kernel: {:?}",
            a.overlapped
        );
        assert!(position(&a.steps, during) > position(&a.steps, "sanitize"));
    }
    // What the kernel reads comes before it, what reads its output after.
    for waits in ["atrous.3", "lo_gbuffer", "upsample", "antialias", "display"] {
        assert!(
            !a.overlapped.iter().any(|n| n == waits),
            "{waits}: {:?}",
            a.overlapped
        );
    }
    for name in [
        "host.output",
        "indirect.denoised",
        "taa.final",
        "edge.lighting",
    ] {
        let (x, y) = (read(&s, &overlapped, name), read(&s, &serial, name));
        assert!(
            peak(&x) > 0.0 || name == "edge.lighting",
            "{name} is not black"
        );
        assert_eq!(x.data, y.data, "{name}: overlapped = serial");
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

/// `oidn.once=false`: OIDN in every frame of the history (centre-sampled frames).
#[cfg(feature = "oidn")]
fn with_oidn_once_off_a_still_view_denoises_each_frame_of_its_history_then_nothing() {
    let frames = still_view(
        "pipelines/converge_oidn.ron",
        &["oidn.once=false"],
        OIDN,
        Runs::EachFrame,
    );
    for (i, (input, output)) in frames.iter().enumerate() {
        assert_denoised(input, output, &format!("frame {i}"));
    }
}

/// converge_oidn.ron as it ships: jittered frames (`taa.enabled`) and `oidn.once`. The frames
/// of the history show the à-trous image (OIDN's output is its input), the frame that fills
/// the history runs OIDN once, and its denoised light is the final image's indirect light
/// whole (the final is the direct light's colour history plus this frame's indirect light),
/// not one frame among the colour history's; then nothing runs.
#[cfg(feature = "oidn")]
fn a_still_jittered_view_runs_oidn_once_when_its_history_is_full_then_nothing() {
    let frames = still_view(
        "pipelines/converge_oidn.ron",
        &["taa.enabled=true"],
        OIDN,
        Runs::OnceSettled,
    );
    assert_inputs_change(&frames, "jittered");
    let (settled, waiting) = frames.split_last().expect("a history");
    for (i, (input, output)) in waiting.iter().enumerate() {
        assert_eq!(
            input.data, output.data,
            "frame {i}: the à-trous image passes through"
        );
    }
    assert_denoised(&settled.0, &settled.1, "the settled frame");
}

/// What the settled frame shows: its final image less the direct light's colour history is
/// this frame's upsampled light (from OIDN's output, which the test above checks is denoised).
#[cfg(feature = "oidn")]
fn the_settled_frame_shows_the_denoised_light_whole() {
    let s = session("pipelines/converge_oidn.ron", SCENE);
    let history = format!("temporal.max_history={HISTORY}");
    let req = request(
        &s,
        SIZE,
        &[history.as_str(), "rsm.size=64", "taa.enabled=true"],
    );
    let renderer = s.renderer(&req).expect("renderer");
    let inputs = s.frame_inputs(&req).expect("frame inputs");
    for _ in 0..HISTORY {
        renderer.render(&s.gpu, &inputs).expect("the frame renders");
    }
    let (direct, fin) = (
        read(&s, &renderer, "taa.direct"),
        read(&s, &renderer, "oidn.final"),
    );
    let last = &read(&s, &renderer, "indirect.denoised");
    for ((f, d), l) in fin.data.iter().zip(&direct.data).zip(&last.data) {
        for c in 0..3 {
            assert!(
                // A sum of 32-bit and half floats stored in a half: its rounding, no more.
                (f[c] - d[c] - l[c]).abs() <= 1e-5 + crate::common::HALF_ROUNDING * f[c].abs(),
                "final = direct's history + the denoised indirect: {f:?} {d:?} {l:?}"
            );
        }
    }
    assert!(peak(last) > 0.01, "the indirect light is not black");
}

/// `bounce render`'s last frame settles the view (`FrameInputs::last`): a render of fewer
/// frames than the history denoises its last.
#[cfg(feature = "oidn")]
fn the_callers_last_frame_runs_oidn_before_the_history_is_full() {
    let s = session("pipelines/converge_oidn.ron", SCENE);
    let req = request(&s, SIZE, &["rsm.size=64", "taa.enabled=true"]);
    let renderer = s.renderer(&req).expect("renderer");
    let mut inputs = s.frame_inputs(&req).expect("frame inputs");
    let first = renderer.render(&s.gpu, &inputs).expect("frame 0");
    assert!(
        first
            .steps
            .iter()
            .any(|n| n == &format!("oidn{HOST_WAITING}")),
        "{:?}",
        first.steps
    );
    inputs.last = true;
    let second = renderer.render(&s.gpu, &inputs).expect("frame 1");
    assert!(
        second.steps.iter().any(|n| n == "oidn"),
        "{:?}",
        second.steps
    );
}

/// The indirect light (`indirect.denoised`) of `pipeline` in the box after `frames` still
/// frames, the last the caller's (`FrameInputs::last`: OIDN runs in it where enabled), with the
/// sweep's 256² maps and `sets`; the steps of its last frame.
#[cfg(feature = "oidn")]
fn indirect_after(pipeline: &str, sets: &[&str], frames: usize) -> (ImageF32, Vec<String>) {
    let s = session(pipeline, SCENE);
    let req = request(&s, SIZE, &[&["rsm.size=256"], sets].concat());
    let renderer = s.renderer(&req).expect("renderer");
    let mut inputs = s.frame_inputs(&req).expect("frame inputs");
    let mut steps = Vec::new();
    for i in 0..frames {
        inputs.last = i + 1 == frames;
        steps = renderer.render(&s.gpu, &inputs).expect("renders").steps;
    }
    (read(&s, &renderer, "indirect.denoised"), steps)
}

/// Issue 26's target at a small size: converge_oidn_frame.ron's one frame (OIDN on every
/// pixel's own gather of the default's 8 frames of samples) is closer to the whole-map gather
/// (rsm.ron, `rsm.sampler=whole`) than the à-trous default after 8 frames, and than the same
/// frame with the à-trous passes in OIDN's place: OIDN, not the samples alone, makes it.
#[cfg(feature = "oidn")]
fn the_one_frame_variant_is_closer_to_the_whole_map_than_eight_atrous_frames() {
    let reference = {
        let s = session("pipelines/rsm.ron", SCENE);
        let req = request(&s, SIZE, &["rsm.size=256", "rsm.sampler=whole"]);
        let (renderer, _) = s.render(&req).expect("the reference renders");
        read(&s, &renderer, "indirect")
    };
    let mask: Vec<bool> = reference.data.iter().map(|p| p[3] > 0.5).collect();
    assert!(
        mask.iter().filter(|m| **m).count() * 2 > mask.len() && peak(&reference) > 0.01,
        "the reference sees the lit box"
    );
    let error = |image: ImageF32| {
        metrics::relative_rmse(&image4(image), &image4(reference.clone()), &mask)
            .expect("images of one size")
    };
    let frame = "pipelines/converge_oidn_frame.ron";
    let (oidn, steps) = indirect_after(frame, &[], 1);
    assert!(steps.iter().any(|n| n == "oidn"), "OIDN runs: {steps:?}");
    let oidn = error(oidn);
    let atrous_own =
        error(indirect_after(frame, &["oidn.enabled=false", "denoise.enabled=true"], 1).0);
    let atrous_8 =
        error(indirect_after("pipelines/converge_oidn.ron", &["oidn.enabled=false"], 8).0);
    eprintln!(
        "vs the whole map: OIDN's frame {oidn:.4}, à-trous on it {atrous_own:.4}, \
         the à-trous default after 8 frames {atrous_8:.4}"
    );
    assert!(
        oidn < atrous_8,
        "OIDN's one frame {oidn:.4} is closer than 8 à-trous frames {atrous_8:.4}"
    );
    assert!(
        oidn < atrous_own,
        "OIDN's one frame {oidn:.4} is closer than the à-trous passes on it {atrous_own:.4}"
    );
}

/// converge_oidn_frame.ron's history is one frame: a still view's first frame settles it, so
/// OIDN runs there without the caller's last frame, and the next frame runs nothing.
#[cfg(feature = "oidn")]
fn the_one_frame_variants_still_view_denoises_its_first_frame_then_nothing() {
    let s = session("pipelines/converge_oidn_frame.ron", SCENE);
    let req = request(&s, SIZE, &["rsm.size=64"]);
    let renderer = s.renderer(&req).expect("renderer");
    let inputs = s.frame_inputs(&req).expect("frame inputs");
    let first = renderer.render(&s.gpu, &inputs).expect("frame 0").steps;
    assert!(first.iter().any(|n| n == "oidn"), "{first:?}");
    let second = renderer.render(&s.gpu, &inputs).expect("frame 1").steps;
    assert!(second.is_empty(), "a settled view runs nothing: {second:?}");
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
        a_host_pass_once_settled_runs_its_kernel_once_when_the_history_is_full,
        a_host_pass_overlaps_the_gpu_steps_that_need_nothing_it_writes,
        with_oidn_once_off_a_still_view_denoises_each_frame_of_its_history_then_nothing,
        a_still_jittered_view_runs_oidn_once_when_its_history_is_full_then_nothing,
        the_settled_frame_shows_the_denoised_light_whole,
        the_callers_last_frame_runs_oidn_before_the_history_is_full,
        the_one_frame_variant_is_closer_to_the_whole_map_than_eight_atrous_frames,
        the_one_frame_variants_still_view_denoises_its_first_frame_then_nothing,
    ],
    Gpu: [a_missing_oidn_library_is_refused_at_load_saying_how_to_get_it],
);

#[cfg(not(feature = "oidn"))]
tests!(
    Core: [
        a_still_view_runs_a_host_pass_until_its_history_is_full_then_nothing,
        a_host_pass_in_jittered_frames_runs_while_the_history_fills_then_nothing,
        a_host_pass_once_settled_runs_its_kernel_once_when_the_history_is_full,
        a_host_pass_overlaps_the_gpu_steps_that_need_nothing_it_writes,
    ],
    Gpu: [a_pipeline_naming_oidn_is_refused_without_the_feature_saying_how_to_enable_it],
);
