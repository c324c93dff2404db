//! The Cornell box lit by a spot, a point and all three kinds: finite and lit frames, a spot's
//! cone, indirect light in the shadows and red bleeding onto the floor.

use super::*;

/// Every resource of the frame (cube maps with all six faces) is finite; the final image, the
/// direct and (where some light has RSM) the indirect image are not black.
fn spot_point_and_mixed_frames_are_finite_and_lit() {
    for scene in [SPOT, POINT, MIXED] {
        let s = session(PIPELINE, scene);
        let req = request(&s, SIZE, &[]);
        let (renderer, _) = s.render(&req).expect("frame renders");
        let plan = renderer.plan();
        let mut cubes = 0;
        for t in &plan.textures {
            let name = &s.graph.resources[t.resource].name;
            let image = read(&s, &renderer, name);
            if image.height == 6 * image.width && name.starts_with("rsm.") {
                cubes += 1;
            }
            assert_eq!(image.first_non_finite(), None, "{scene}: `{name}`");
        }
        if scene == POINT {
            // flux, normal, position (and depth) of the bulb, read with all six faces.
            assert!(cubes >= 3, "{scene}: only {cubes} cube maps read back");
        }
        for name in ["hdr", "direct", "indirect"] {
            let image = read(&s, &renderer, name);
            let mean = image.data.iter().map(|p| f64::from(sum(*p))).sum::<f64>()
                / image.data.len() as f64;
            eprintln!("{scene}: mean {name} (r+g+b) {mean:.5}");
            assert!(mean > 1e-3, "{scene}: `{name}` is (nearly) black: {mean}");
        }
    }
}

/// Spot: direct light is exactly 0 outside the cone; inside it no pixel exceeds the unshadowed
/// rho/pi I f cos / d^2, and most of the floor in the fully lit core reaches it (to 1e-3): the
/// falloff, the 1/d^2 and the cosine are the scene crate's.
fn spot_lights_inside_its_cone_and_nothing_outside() {
    let s = session(PIPELINE, SPOT);
    let spot = spot_of(&s);
    let axis = spot.direction.normalize();
    let (cos_outer, cos_inner) = (spot.cos_outer(), spot.cos_inner());
    let req = request(&s, SIZE, &[]);
    let (renderer, _) = s.render(&req).expect("frame renders");
    let position = read(&s, &renderer, "gbuffer.position");
    let normal = read(&s, &renderer, "gbuffer.normal");
    let albedo = read(&s, &renderer, "gbuffer.albedo");
    let direct = read(&s, &renderer, "direct");
    let (mut outside, mut core_floor, mut core_floor_full, mut lit) = (0, 0, 0, 0);
    for i in 0..position.data.len() {
        if position.data[i][3] < 0.5 {
            continue;
        }
        let x = xyz(position.data[i]);
        let n = xyz(normal.data[i]).normalize();
        let to_lamp = spot.position - x;
        let d2 = to_lamp.length_squared();
        let l = to_lamp / d2.sqrt();
        let cos_axis = (-l).dot(axis);
        let value = rgb(direct.data[i]);
        let bound = rgb(albedo.data[i]) / std::f32::consts::PI
            * spot.intensity
            * (spot_falloff(cos_axis, cos_inner, cos_outer) * n.dot(l).max(0.0) / d2);
        // Outside the cone, with a margin of rounding in the angle: no light at all.
        if cos_axis < cos_outer - 1e-4 {
            outside += 1;
            assert_eq!(
                value,
                Vec3::ZERO,
                "pixel {i} at {x} is outside the cone but lit"
            );
            continue;
        }
        assert!(
            value.cmple(bound * 1.001 + Vec3::splat(1e-7)).all(),
            "pixel {i} at {x}: direct {value} above the unshadowed {bound}"
        );
        if value.max_element() > 0.0 {
            lit += 1;
        }
        if cos_axis > cos_inner && n.y > 0.99 && x.y < 1.0 {
            core_floor += 1;
            if (value - bound).abs().max_element() <= 1e-3 * bound.max_element() {
                core_floor_full += 1;
            }
        }
    }
    eprintln!(
        "spot: {outside} pixels outside the cone, {lit} lit; floor in the core: \
         {core_floor_full} of {core_floor} at the unshadowed value"
    );
    assert!(outside > 200, "only {outside} pixels outside the cone");
    assert!(lit > 2000, "only {lit} lit pixels");
    assert!(
        core_floor > 100,
        "only {core_floor} floor pixels in the core"
    );
    // The tall block shadows much of the floor behind it; the front half is open to the lamp.
    assert!(
        core_floor_full * 4 > core_floor,
        "only {core_floor_full} of {core_floor} core floor pixels fully lit"
    );
}

/// Shadowed pixels (direct exactly 0: behind the blocks, or outside the spot's cone) receive
/// indirect light from the converged gather, for the spot and for the point light.
fn indirect_light_reaches_the_shadows() {
    for scene in [SPOT, POINT] {
        let s = session(PIPELINE, scene);
        let req = request(&s, SIZE, &WHOLE);
        let (renderer, _) = s.render(&req).expect("frame renders");
        let position = read(&s, &renderer, "gbuffer.position");
        let direct = read(&s, &renderer, "direct");
        let indirect = read(&s, &renderer, "indirect");
        let dark: Vec<usize> = (0..position.data.len())
            .filter(|&i| position.data[i][3] > 0.5 && sum(direct.data[i]) == 0.0)
            .collect();
        let lifted = dark
            .iter()
            .filter(|&&i| sum(indirect.data[i]) > 0.0)
            .count();
        eprintln!(
            "{scene}: {lifted} of {} pixels without direct light have indirect light",
            dark.len()
        );
        assert!(dark.len() > 300, "{scene}: only {} dark pixels", dark.len());
        // Every surface of the box sees some lit surface, and `whole` sums every VPL: a dark
        // pixel left black would be a gather that misses VPLs.
        assert_eq!(
            lifted,
            dark.len(),
            "{scene}: only {lifted} of {} shadowed pixels receive indirect light",
            dark.len()
        );
    }
}

/// The mean indirect rgb over the floor pixels (normal up) whose x satisfies `near`.
fn floor_mean(
    position: &ImageF32,
    normal: &ImageF32,
    indirect: &ImageF32,
    near: impl Fn(f32) -> bool,
) -> (usize, Vec3) {
    let mut total = Vec3::ZERO;
    let mut count = 0;
    for i in 0..position.data.len() {
        let (p, n) = (position.data[i], normal.data[i]);
        if p[3] > 0.5 && n[1] > 0.99 && p[1] < 1.0 && near(p[0]) {
            total += rgb(indirect.data[i]);
            count += 1;
        }
    }
    (count, total / count.max(1) as f32)
}

/// Red bleeds onto the floor next to the red wall (x > 490 mm; the wall is at x ~ 553) in the
/// three scenes: the indirect light's red / green there is 1.5 times that of the floor next to
/// the green wall (x < 66 mm; the wall is at x = 0), the same strip on the other side of the box.
/// (Not against the floor's middle: in the point-lit box both walls are lit, and the middle's
/// indirect light is itself red-heavy, the red wall's red 0.63 outweighing the green wall's 0.46.)
/// For the point light, which lights both walls, this is also green bleeding by the green wall
/// relative to the red side (the same inequality read the other way).
fn red_bleeds_onto_the_floor_next_to_the_red_wall() {
    for scene in [SPOT, POINT, MIXED] {
        let s = session(PIPELINE, scene);
        let req = request(&s, SIZE, &WHOLE);
        let (renderer, _) = s.render(&req).expect("frame renders");
        let position = read(&s, &renderer, "gbuffer.position");
        let normal = read(&s, &renderer, "gbuffer.normal");
        let indirect = read(&s, &renderer, "indirect");
        let (n_red, red) = floor_mean(&position, &normal, &indirect, |x| x > 490.0);
        let (n_green, green) = floor_mean(&position, &normal, &indirect, |x| x < 66.0);
        let (_, mid) = floor_mean(&position, &normal, &indirect, |x| x > 200.0 && x < 350.0);
        eprintln!(
            "{scene}: floor by the red wall {red} ({n_red} px), by the green wall {green} \
             ({n_green} px), middle {mid}"
        );
        assert!(
            n_red > 30 && n_green > 30,
            "{scene}: {n_red}, {n_green} floor pixels"
        );
        assert!(red.x > 0.0 && green.y > 0.0, "{scene}: no indirect light");
        let (red_ratio, green_ratio) = (red.x / red.y, green.x / green.y);
        assert!(
            red_ratio > 1.5 * green_ratio,
            "{scene}: the floor by the red wall is not redder: r/g {red_ratio} against {green_ratio}"
        );
    }
}

tests!(Gpu: [
    spot_point_and_mixed_frames_are_finite_and_lit,
    spot_lights_inside_its_cone_and_nothing_outside,
    indirect_light_reaches_the_shadows,
    red_bleeds_onto_the_floor_next_to_the_red_wall,
]);
