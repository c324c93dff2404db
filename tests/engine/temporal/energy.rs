//! The edge-aware filter moves light between neighbours but neither adds nor removes any
//! (shaders/atrous.wgsl's top comment proves it): on a speckled probe image each iteration keeps
//! the grid's sum weighted by each sample's footprint on the screen (shaders/footprint.wgsl),
//! and on every shipped scene with indirect light, after 1, 2, 4 and 32 frames, the filtered
//! indirect light has the unfiltered one's mean.

use super::*;
use bounce_scene::Scene;

/// Each channel's sum over the grid samples, each weighted by its footprint (0 on the
/// background).
fn screen_sum(image: &ImageF32, footprint: &ImageF32) -> [f64; 3] {
    let mut sum = [0.0f64; 3];
    for (p, a) in image.data.iter().zip(&footprint.data) {
        for c in 0..3 {
            sum[c] += f64::from(p[c]) * f64::from(a[0]);
        }
    }
    sum
}

/// One frame of the filter probe (tests/fixtures/valid/filter_probe.ron) with `probe.mode` `mode`
/// at 128x96: its session and renderer, which grid samples have geometry, and their footprints.
fn probe(mode: u32) -> (Session, Renderer, Vec<bool>, ImageF32) {
    let s = session("tests/fixtures/valid/filter_probe.ron", SCENE);
    let mode = format!("probe.mode={mode}");
    let req = request(&s, (128, 96), &[mode.as_str(), "rsm.size=32"]);
    let (renderer, _) = s.render(&req).expect("the probe renders");
    let seen = geometry(&s, &renderer);
    let footprint = read(&s, &renderer, "denoise.footprint");
    (s, renderer, seen, footprint)
}

fn the_filter_keeps_the_light_of_a_speckled_image() {
    // probe.mode 2: one grid sample in 16 ten times brighter, history 1 (the filter's strongest).
    let (s, renderer, seen, footprint) = probe(2);
    let input = read(&s, &renderer, "temporal.lighting");
    let before = screen_sum(&input, &footprint);
    for name in ["denoise.1", "denoise.2", "denoise.3"] {
        let after = screen_sum(&read(&s, &renderer, name), &footprint);
        for c in 0..3 {
            let ratio = after[c] / before[c];
            eprintln!("{name} channel {c}: {ratio:.7} of the light");
            assert!(
                (ratio - 1.0).abs() <= 1e-5,
                "{name} channel {c} has {ratio} of the probe's light"
            );
        }
    }
    footprint_is_what_the_screen_shows(&s, &renderer, &footprint, &seen);
    // It did filter: the speckles gave most of their excess to their neighbours.
    let out = read(&s, &renderer, "denoise.3");
    let (mut bright, mut kept) = (0, 0.0f64);
    for ((a, b), g) in input.data.iter().zip(&out.data).zip(&seen) {
        if *g && a[1] > 1.0 {
            bright += 1;
            kept += f64::from(b[1] / a[1]);
        }
    }
    assert!(
        bright > 50,
        "the probe has speckles on the surfaces: {bright}"
    );
    let kept = kept / f64::from(bright);
    eprintln!("a speckle keeps {kept:.3} of its light after three iterations");
    assert!(
        kept < 0.5,
        "the filter left the speckles as they were: {kept}"
    );
}

/// The footprints are the upsampling's: the screen's sum of the lighting (the indirect light
/// over the albedo) is the grid's footprint-weighted sum, inside a surface a sample covers
/// interp.factor² pixels, and at the grid's edges some cover more or fewer. Not to the bit: an
/// edge pixel with no tap on its surface shows the nearest plane's sample of the 4x4 around,
/// which the footprint leaves out (shaders/footprint.wgsl); without that search the two agree
/// to 1e-6 (docs/tests.md).
fn footprint_is_what_the_screen_shows(
    s: &Session,
    renderer: &Renderer,
    footprint: &ImageF32,
    seen: &[bool],
) {
    let albedo = read(s, renderer, "gbuffer.albedo");
    let shown = read(s, renderer, "indirect.denoised");
    let mut screen = [0.0f64; 3];
    for (p, rho) in shown.data.iter().zip(&albedo.data) {
        for c in 0..3 {
            if rho[c] > 0.0 {
                screen[c] += f64::from(p[c] / rho[c]);
            }
        }
    }
    let grid = screen_sum(&read(s, renderer, "denoise.3"), footprint);
    for c in 0..3 {
        let ratio = screen[c] / grid[c];
        eprintln!("channel {c}: the screen shows {ratio:.6} of the footprint-weighted grid");
        assert!(
            (ratio - 1.0).abs() <= 5e-3,
            "channel {c}: the screen shows {ratio} of what the footprints say"
        );
    }
    let areas: Vec<f32> = footprint
        .data
        .iter()
        .zip(seen)
        .filter(|(_, g)| **g)
        .map(|(a, _)| a[0])
        .collect();
    let inside = areas.iter().filter(|a| **a == 4.0).count();
    let edges = areas.len() - inside;
    eprintln!("{inside} samples cover 4 pixels, {edges} more or fewer");
    assert!(
        inside > areas.len() / 2 && edges > 20,
        "inside {inside}, edges {edges}"
    );
}

const FRAMES: [u32; 4] = [1, 2, 4, 32];

/// The mean indirect light (`indirect.denoised`, r + g + b over the pixels that see geometry)
/// after each of [`FRAMES`] frames of a still view, and the grid's lighting after the first.
fn indirect_means(scene: &Scene, denoise: bool) -> (Vec<f64>, ImageF32) {
    let s = &crate::common::session_of(PIPELINE, scene.clone());
    let set = format!("denoise.enabled={denoise}");
    let req = request(s, (160, 90), &[&set]);
    let renderer = s.renderer(&req).expect("renderer");
    let inputs = s.frame_inputs(&req).expect("inputs");
    let (mut means, mut first) = (Vec::new(), None);
    for frame in 1..=FRAMES[FRAMES.len() - 1] {
        renderer.render(&s.gpu, &inputs).expect("the frame renders");
        if !FRAMES.contains(&frame) {
            continue;
        }
        let seen = geometry(s, &renderer);
        let history = lengths(s, &renderer);
        assert!(
            seen.iter()
                .zip(&history)
                .all(|(g, n)| !g || *n == frame as f32),
            "after {frame} still frames every history is {frame} long"
        );
        let lighting = read(s, &renderer, "temporal.lighting");
        first.get_or_insert(lighting);
        let indirect = read(s, &renderer, "indirect.denoised");
        let position = read(s, &renderer, "gbuffer.position");
        let (mean, pixels) = crate::common::mean_over_geometry(&indirect, &position);
        assert!(pixels > 1000, "the view sees the scene: {pixels} pixels");
        means.push(mean);
    }
    (means, first.expect("a first frame"))
}

/// The shipped scenes (`assets/scenes/*.ron`, so a scene added later is covered), by name.
fn shipped_scenes() -> Vec<(String, Scene)> {
    crate::common::ron_files("assets/scenes")
        .into_iter()
        .map(crate::common::repo)
        .map(|p| {
            let name = p.file_name().expect("name").to_string_lossy().into_owned();
            let scene = Scene::load(&p).unwrap_or_else(|e| panic!("{name} loads: {e}"));
            (name, scene)
        })
        .collect()
}

/// The largest irradiance the scene's lights with indirect light give (a spot's or a point
/// light's intensity at the scene's diagonal): the scale of the light a bounce can carry.
fn bounce_scale(scene: &Scene) -> Option<f32> {
    let diagonal = scene.mesh.bounds().map_or(1.0, |b| b.diagonal().max(1e-30));
    scene
        .lights
        .iter()
        .filter(|l| l.indirect())
        .map(|l| match l {
            Light::Directional(d) => d.irradiance.max_element(),
            Light::Spot(s) => s.intensity.max_element() / (diagonal * diagonal),
            Light::Point(p) => p.intensity.max_element() / (diagonal * diagonal),
        })
        .reduce(f32::max)
}

fn filtering_keeps_the_mean_of_every_scene_at_every_history_length() {
    let (mut tested, mut failures) = (0, Vec::new());
    for (name, scene) in shipped_scenes() {
        let Some(scale) = bounce_scale(&scene) else {
            eprintln!("{name}: no light with indirect light, nothing to filter");
            continue;
        };
        let (off, lighting_off) = indirect_means(&scene, false);
        // A bounce the camera does not see has no mean to keep: the closed box's light reaches
        // only its roof, which faces away from everything in view (what is left is f32
        // rounding, 1e-9 of the light's scale).
        if off[0] < 1e-6 * f64::from(scale) / std::f64::consts::PI {
            eprintln!(
                "{name}: its indirect light reaches nothing in view ({:e})",
                off[0]
            );
            continue;
        }
        let (on, lighting_on) = indirect_means(&scene, true);
        // The same samples were accumulated: what differs is the filter alone.
        assert!(
            lighting_on.data == lighting_off.data,
            "{name}: the filter changed the accumulated samples"
        );
        for ((frames, on), off) in FRAMES.iter().zip(&on).zip(&off) {
            let ratio = on / off;
            eprintln!("{name}, {frames} frames: filtered mean {ratio:.4} of the unfiltered");
            if !(0.98..=1.02).contains(&ratio) {
                failures.push(format!("{name} after {frames} frames: {ratio:.4}"));
            }
        }
        tested += 1;
    }
    assert!(
        tested >= 8,
        "the shipped scenes with indirect light in view: {tested}"
    );
    assert!(
        failures.is_empty(),
        "the filter changed the mean indirect light by more than 2%: {}",
        failures.join(", ")
    );
}

/// The widest step (atrous.3) filters only pixels whose history is shorter than
/// `denoise.wide_frames`, and only pairs of them: on speckles whose left half has a 32-frame
/// history it leaves that half exactly as the step before left it, filters the right half, and
/// keeps the light where the two meet.
fn the_widest_step_leaves_long_histories_and_keeps_the_light() {
    let (s, renderer, seen, footprint) = probe(3);
    let (before, after) = (
        read(&s, &renderer, "denoise.2"),
        read(&s, &renderer, "denoise.3"),
    );
    let width = before.width as usize;
    let (mut long, mut filtered) = (0, 0);
    for (i, (b, a)) in before.data.iter().zip(&after.data).enumerate() {
        if !seen[i] {
            continue;
        }
        if i % width < width / 2 {
            assert_eq!(
                b, a,
                "texel {i}: a 32-frame history is past the widest step"
            );
            long += 1;
        } else if b != a {
            filtered += 1;
        }
    }
    assert!(long > 500, "the long half has geometry: {long}");
    assert!(
        filtered > 500,
        "the short half was filtered: {filtered} texels changed"
    );
    let (sum_before, sum_after) = (
        screen_sum(&before, &footprint),
        screen_sum(&after, &footprint),
    );
    for c in 0..3 {
        let ratio = sum_after[c] / sum_before[c];
        assert!(
            (ratio - 1.0).abs() <= 1e-5,
            "channel {c}: the widest step left {ratio} of the light"
        );
    }
}

tests!(Core: [
    the_filter_keeps_the_light_of_a_speckled_image,
    the_widest_step_leaves_long_histories_and_keeps_the_light,
    filtering_keeps_the_mean_of_every_scene_at_every_history_length,
]);
