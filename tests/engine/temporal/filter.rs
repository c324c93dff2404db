//! The edge-aware filter keeps a constant image and does not cross a right angle.

use super::*;

fn filter_probe(mode: i32) -> (Session, Renderer, FrameRequest) {
    let s = session("tests/fixtures/valid/filter_probe.ron", SCENE);
    let sets = [format!("probe.mode={mode}"), "rsm.size=32".to_owned()];
    let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
    // A grid of 64x48 samples: enough of both sides of every edge.
    let req = request(&s, (128, 96), &sets);
    let (renderer, _) = s.render(&req).expect("the probe renders");
    (s, renderer, req)
}

fn the_filter_keeps_a_constant_image_and_stops_at_a_right_angle() {
    let (s, renderer, _) = filter_probe(0);
    let seen = geometry(&s, &renderer);
    for name in ["denoise.1", "denoise.2", "denoise.3"] {
        let out = read(&s, &renderer, name);
        for (p, g) in out.data.iter().zip(&seen) {
            if *g {
                for (c, want) in [0.3f32, 0.5, 0.7].iter().enumerate() {
                    assert!(
                        (p[c] - want).abs() <= 1e-5,
                        "{name}: {:?}, not the constant",
                        p
                    );
                }
            }
        }
    }
    let (s, renderer, _) = filter_probe(1);
    let normal = read(&s, &renderer, "lo.normal");
    let out = read(&s, &renderer, "denoise.3");
    let (mut up, mut other) = (0, 0);
    let seen = geometry(&s, &renderer);
    for ((p, n), g) in out.data.iter().zip(&normal.data).zip(&seen) {
        if !*g {
            continue;
        }
        // Faces up (floor, block tops) are 1, the walls and block sides 0.1: 90 degrees apart.
        let want = if n[1] > 0.5 { 1.0 } else { 0.1 };
        if n[1] > 0.5 {
            up += 1;
        } else {
            other += 1;
        }
        assert!(
            (p[0] - want).abs() <= 1e-4 * want,
            "{:?} at normal {:?}: the filter blurred across an edge (want {want})",
            p,
            n
        );
    }
    assert!(
        up > 100 && other > 100,
        "both sides of the edges are seen: {up}, {other}"
    );
}

tests!(Core: [
    the_filter_keeps_a_constant_image_and_stops_at_a_right_angle,
]);
