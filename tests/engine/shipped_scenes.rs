//! Every shipped scene (assets/scenes/*.ron, read from the folder, so a new scene is covered
//! without a line here) through the default pipeline on the GPU, a few accumulated frames at a
//! small size: no texture holds a NaN or Inf, a scene whose light reaches a surface has
//! indirect light and one whose light reaches nothing is black (no leak); and in the rooms whose
//! files say the bounce lights them (skylight_interior, occluder_room) the sun reaches under a
//! fifth of what the camera sees.

use crate::common::{request, ron_files, session};
use crate::hard_common::read_all;
use bounce_gpu::ImageF32;

const PIPELINE: &str = "pipelines/converge.ron";
const SIZE: (u32, u32) = (64, 36);
const FRAMES: u32 = 4;
/// The scenes whose comments say the bounce alone lights most of what the camera sees.
const LIT_BY_THE_BOUNCE: [&str; 2] = ["skylight_interior.ron", "occluder_room.ron"];

/// Pixels that see geometry, with some direct light, with some indirect light.
#[derive(Debug)]
struct Lit {
    geometry: usize,
    direct: usize,
    indirect: usize,
}

fn lit(position: &ImageF32, direct: &ImageF32, indirect: &ImageF32) -> Lit {
    for image in [direct, indirect] {
        assert_eq!(
            (image.width, image.height),
            (position.width, position.height)
        );
    }
    let positive = |p: &[f32; 4]| p[..3].iter().any(|&c| c > 0.0);
    let mut lit = Lit {
        geometry: 0,
        direct: 0,
        indirect: 0,
    };
    for ((p, d), i) in position.data.iter().zip(&direct.data).zip(&indirect.data) {
        if p[3] <= 0.5 {
            continue;
        }
        let (d, i) = (positive(d), positive(i));
        lit.geometry += 1;
        lit.direct += usize::from(d);
        lit.indirect += usize::from(i);
    }
    lit
}

fn every_shipped_scene_renders_finite_and_lit_as_its_light_reaches() {
    let scenes = ron_files("assets/scenes");
    assert!(scenes.len() >= 13, "the shipped scenes: {scenes:?}");
    for path in scenes {
        let name = path.trim_start_matches("assets/scenes/").to_owned();
        let s = session(PIPELINE, &path);
        let req = request(&s, SIZE, &[]);
        let renderer = s.renderer(&req).unwrap_or_else(|e| panic!("{name}: {e:#}"));
        for _ in 0..FRAMES {
            let inputs = s.frame_inputs(&req).expect("frame inputs");
            renderer
                .render(&s.gpu, &inputs)
                .unwrap_or_else(|e| panic!("{name}: the frame renders: {e:#}"));
        }
        let images = read_all(&s, &renderer, &name);
        for (resource, image) in &images {
            assert_eq!(
                image.first_non_finite(),
                None,
                "{name}: `{resource}` holds a NaN or Inf"
            );
        }
        let lit = lit(
            &images["gbuffer.position"],
            &images["direct"],
            &images["indirect.denoised"],
        );
        assert!(lit.geometry > 0, "{name}: the camera sees the scene");
        assert_eq!(
            lit.direct > 0,
            lit.indirect > 0,
            "{name}: light that reaches a surface bounces, and none that reaches nothing: {lit:?}"
        );
        // Where the sun reaches is the geometry's (the direct light is not sampled), so this
        // holds whatever the gather's noise.
        if LIT_BY_THE_BOUNCE.contains(&name.as_str()) {
            assert!(
                5 * lit.direct < lit.geometry,
                "{name}: the sun reaches under a fifth of the picture, the bounce the rest: {lit:?}"
            );
        }
    }
}

tests!(Gpu: [every_shipped_scene_renders_finite_and_lit_as_its_light_reaches]);
