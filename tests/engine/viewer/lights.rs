//! Lights in the viewer: a scripted light step (what the Light section's sliders do) turns the
//! sun in the picture, and a step naming no light of the scene, or giving a light what its kind
//! has not, is refused before a window opens.

use super::{display, luminance, scene_rect, scripted, viewer};
use crate::common::run::assert_refused;
use crate::common::scratch;

const SCENE: &str = "assets/scenes/cornell_box_turning_sun.ron";

/// The sun set to come from yaw 120, pitch 55 at frame 2 (through the open front, onto the back
/// wall) changes much of the last frame against a run without the step; the animation is not
/// played, so only the step moved it.
fn a_scripted_light_step_turns_the_sun_in_the_picture() {
    let (display, _xvfb) = display(178);
    let dir = scratch("viewer_lights");
    let mut images = Vec::new();
    let mut rect = None;
    for script in [None, Some("2:light=sun:120,55")] {
        let shot = dir.join(format!("lights_{}.png", images.len()));
        let mut args = vec!["--scene", SCENE];
        if let Some(script) = script {
            args.extend(["--script", script]);
        }
        let log = scripted(&display, 6, &shot, &args);
        if script.is_some() {
            assert!(
                log.contains("script: frame 2: light=sun:120,55"),
                "the step ran:\n{log}"
            );
        }
        rect = Some(scene_rect(&log));
        images.push(image::open(&shot).expect("screenshot").to_rgba8());
    }
    let (x0, y0, w, h) = rect.expect("a rect");
    let mut changed = 0;
    for y in y0..(y0 + h).min(400) {
        for x in x0..(x0 + w).min(640) {
            let (a, b) = (images[0].get_pixel(x, y), images[1].get_pixel(x, y));
            changed += usize::from((luminance(a) - luminance(b)).abs() > 30.0);
        }
    }
    eprintln!("{changed} scene pixels changed by the light step");
    assert!(
        changed as u32 > w * h / 20,
        "only {changed} pixels changed: the sun did not turn"
    );

    for (step, refusal) in [
        (
            "1:light=moon:10,20",
            "the scene has no light `moon` (it has: sun)",
        ),
        ("1:light=sun:1,2,3", "a directional light takes yaw,pitch"),
    ] {
        let out = viewer(
            &display,
            &["--scene", SCENE, "--frames", "2", "--script", step],
        )
        .output()
        .expect("run bounce view");
        assert_refused(&out, step, &[refusal]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

tests!(Viewer: [a_scripted_light_step_turns_the_sun_in_the_picture]);
