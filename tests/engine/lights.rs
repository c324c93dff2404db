//! Spot and point lights on the GPU (lavapipe in CI): the Cornell box lit by a spot, a point and
//! all three kinds; point-light seams; a spot-lit plane's indirect irradiance against the CPU's
//! numerical integration (bounce_reference::spot_plane).

use crate::common::receiver::{floor_and_receiver, receiver_irradiance};
use crate::common::{read, request, session};
use bounce::session::Session;
use bounce_gpu::ImageF32;
use bounce_reference::{
    AdaptiveOptions, LambertianPatch, Receiver, SpotSource, spot_plane_irradiance,
};
use bounce_scene::glam::{DVec3, Vec3};
use bounce_scene::{Light, PointLight, Scene, SpotLight, cube_face_uv, spot_falloff};

const PIPELINE: &str = "pipelines/rsm.ron";
const SPOT: &str = "assets/scenes/cornell_box_spot.ron";
const POINT: &str = "assets/scenes/cornell_box_point.ron";
const MIXED: &str = "assets/scenes/cornell_box_mixed.ron";
const SIZE: (u32, u32) = (160, 120);
/// The converged gather of every RSM texel (`whole`), on maps small enough to be quick.
const WHOLE: [&str; 2] = ["rsm.sampler=whole", "rsm.size=32"];

fn spot_of(s: &Session) -> SpotLight {
    s.scene
        .lights
        .iter()
        .find_map(|l| match l {
            Light::Spot(spot) => Some(spot.clone()),
            _ => None,
        })
        .expect("the scene has a spot light")
}

fn point_of(s: &Session) -> PointLight {
    s.scene
        .lights
        .iter()
        .find_map(|l| match l {
            Light::Point(point) => Some(point.clone()),
            _ => None,
        })
        .expect("the scene has a point light")
}

fn rgb(p: [f32; 4]) -> Vec3 {
    Vec3::new(p[0], p[1], p[2])
}

fn xyz(p: [f32; 4]) -> Vec3 {
    Vec3::new(p[0], p[1], p[2])
}

fn sum(p: [f32; 4]) -> f32 {
    p[0] + p[1] + p[2]
}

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

/// Discontinuity residuals between neighbouring pixels of one surface, split into the pairs whose
/// directions from the lamp fall on different cube faces ("across") and those within one face.
struct Residuals {
    across: Vec<f64>,
    within: Vec<f64>,
}

/// Which surface of the box a pixel is on: its normal rounded to an axis (the blocks' faces are
/// not axis-aligned and are left out), and `None` for the background.
fn surface(position: &ImageF32, normal: &ImageF32, i: usize) -> Option<usize> {
    if position.data[i][3] < 0.5 {
        return None;
    }
    let n = xyz(normal.data[i]);
    (0..3)
        .flat_map(|axis| [(axis, 1.0f32), (axis, -1.0)])
        .position(|(axis, sign)| n[axis] * sign > 0.999)
}

/// For four consecutive pixels a, b, c, e of one surface along a row or a column (each at most
/// `gap` from the next in the world: no depth edge), the residual of the step b -> c against the
/// steps either side of it, `|(v_c - v_b) - ((v_b - v_a) + (v_e - v_c)) / 2|`, relative to the
/// surface's mean value: a smooth image gives its second difference (small), a step of height h
/// between b and c gives about h. `v` is r + g + b of `value`; `step` times the surface's mean is
/// added to the pixels whose face is `stepped_face` (a synthetic seam, to check that the measure
/// sees one).
fn residuals(
    position: &ImageF32,
    normal: &ImageF32,
    value: &ImageF32,
    lamp: Vec3,
    gap: f32,
    stepped_face: Option<usize>,
    step: f64,
) -> Vec<Residuals> {
    let (w, h) = (position.width as i64, position.height as i64);
    let face = |i: usize| cube_face_uv(xyz(position.data[i]) - lamp).0;
    // How far the direction from the lamp is from a face boundary: 1 - (second largest
    // coordinate magnitude) / (largest), 0 on the boundary.
    let off_boundary = |i: usize| {
        let mut a = (xyz(position.data[i]) - lamp).abs().to_array();
        a.sort_by(f32::total_cmp);
        1.0 - a[1] / a[2]
    };
    let raw = |i: usize| f64::from(sum(value.data[i]));
    let mut out: Vec<Residuals> = (0..6)
        .map(|_| Residuals {
            across: Vec::new(),
            within: Vec::new(),
        })
        .collect();
    let mut means = [(0.0f64, 0usize); 6];
    for i in 0..(w * h) as usize {
        if let Some(s) = surface(position, normal, i) {
            means[s].0 += raw(i);
            means[s].1 += 1;
        }
    }
    for y in 0..h {
        for x in 0..w {
            for (dx, dy) in [(1i64, 0i64), (0, 1)] {
                let at = |k: i64| {
                    let (px, py) = (x + k * dx, y + k * dy);
                    (px >= 0 && py >= 0 && px < w && py < h).then_some((py * w + px) as usize)
                };
                let Some([a, b, c, e]) = [-1, 0, 1, 2]
                    .map(at)
                    .into_iter()
                    .collect::<Option<Vec<_>>>()
                    .map(|v| [v[0], v[1], v[2], v[3]])
                else {
                    continue;
                };
                let Some(s) = surface(position, normal, b) else {
                    continue;
                };
                let same = [a, c, e]
                    .iter()
                    .all(|&k| surface(position, normal, k) == Some(s));
                let close = [(a, b), (b, c), (c, e)]
                    .iter()
                    .all(|&(p, q)| (xyz(position.data[p]) - xyz(position.data[q])).length() <= gap);
                let mean = means[s].0 / means[s].1 as f64;
                if !same || !close || mean.is_nan() || mean <= 0.0 {
                    continue;
                }
                let v = |i: usize| {
                    let seam = if Some(face(i)) == stepped_face {
                        step
                    } else {
                        0.0
                    };
                    raw(i) + seam * mean
                };
                let step = v(c) - v(b);
                let around = 0.5 * ((v(b) - v(a)) + (v(e) - v(c)));
                let residual = (step - around).abs() / mean;
                let faces = [face(a), face(b), face(c), face(e)];
                if faces[1] != faces[2] {
                    out[s].across.push(residual);
                } else if faces.iter().all(|&f| f == faces[1]) && off_boundary(b) < BAND {
                    out[s].within.push(residual);
                }
            }
        }
    }
    out
}

/// The neighbourhood of the face boundaries whose pairs within one face are the comparison:
/// directions whose two largest coordinates differ by less than this fraction (about 0.1 rad of
/// the boundary), the same walls at the same distances as the pairs across.
const BAND: f32 = 0.1;

fn quantile(values: &[f64], q: f64) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// The worst surface's ratio of the median residual across face boundaries to the 90th
/// percentile of the residuals within faces, over surfaces with at least 20 pairs across; and
/// the number of pairs across.
fn seam_ratio(all: &[Residuals]) -> (f64, usize) {
    let mut worst = 0.0f64;
    let mut pairs = 0;
    for r in all {
        if r.across.len() < 20 || r.within.len() < 100 {
            continue;
        }
        pairs += r.across.len();
        eprintln!(
            "  surface: {} across (median {:.4}, p90 {:.4}), {} within (median {:.4}, p90 {:.4})",
            r.across.len(),
            quantile(&r.across, 0.5),
            quantile(&r.across, 0.9),
            r.within.len(),
            quantile(&r.within, 0.5),
            quantile(&r.within, 0.9)
        );
        let within = quantile(&r.within, 0.9).max(1e-9);
        worst = worst.max(quantile(&r.across, 0.5) / within);
    }
    (worst, pairs)
}

/// Point light: neither the direct nor the indirect image of the point-lit box has a
/// discontinuity where the direction from the lamp passes from one cube face to the next. In this
/// scene the face boundaries cross both side walls (y = 202 mm and z = 428 mm; the back wall's at
/// y = 71 mm is mostly hidden by the blocks and has too few pairs to count). The measure is the
/// second difference across a pair of neighbours (`residuals`): on each wall, the median over the
/// pairs whose pixels lie on two faces must not exceed the 90th percentile over the pairs within
/// one face near a boundary (bound: ratio <= 1). A seam makes every pair across it jump, so it
/// moves the median; shadow edges that happen to cross a boundary are a few pairs and do not.
/// The measure is checked to bite: a step of 3% of the wall's mean added to the pixels of one
/// face gives a ratio above 1 (10% for the per-pixel rotated pattern, whose noise between
/// neighbours is about 4% of the mean: a smaller step is hidden in it, and is no visible seam).
///
/// The indirect images use a 40-texel cone (17 degrees): at the default 25 texels (11 degrees)
/// the line where the cone around a green-wall receiver's direction stops reaching the back wall,
/// beyond which its indirect light is exactly 0, happens to lie on the face boundary z = 428 mm in
/// this scene (measured along rows of the wall: 0.0025, 0.0007, 0.0001, 0 across it: smooth, but
/// a kink into 0, which a second difference flags wherever it is). At 15 and 40 texels it is
/// elsewhere and the ratio is below 1.
fn point_light_has_no_seams_at_the_cube_faces() {
    let s = session(PIPELINE, POINT);
    let lamp = point_of(&s).position;
    let size = (320, 240);
    // One pattern for all pixels (paper: smooth, so a seam would stand out), with 32 and 1024
    // directions, and the per-pixel rotated Hammersley set.
    for (sets, images, step) in [
        (vec![], vec!["direct"], 0.03),
        (vec!["rsm.radius=40"], vec!["indirect"], 0.03),
        (
            vec!["rsm.radius=40", "rsm.vpl_count=1024"],
            vec!["indirect"],
            0.03,
        ),
        (
            vec![
                "rsm.radius=40",
                "rsm.sampler=hammersley",
                "rsm.vpl_count=256",
            ],
            vec!["indirect"],
            0.1,
        ),
    ] {
        let req = request(&s, size, &sets);
        let (renderer, _) = s.render(&req).expect("frame renders");
        let position = read(&s, &renderer, "gbuffer.position");
        let normal = read(&s, &renderer, "gbuffer.normal");
        // Neighbouring pixels of one wall are about 3-6 mm apart at 320x240; 20 mm means no edge.
        let gap = 20.0;
        for name in images {
            let value = read(&s, &renderer, name);
            let (ratio, pairs) =
                seam_ratio(&residuals(&position, &normal, &value, lamp, gap, None, 0.0));
            eprintln!("{name} {sets:?}: seam ratio {ratio:.3} over {pairs} pairs across faces");
            assert!(
                pairs > 100,
                "{name}: only {pairs} pairs across face boundaries"
            );
            assert!(
                ratio <= 1.0,
                "{name} {sets:?}: a seam at the cube faces: ratio {ratio}"
            );
            // +X is the red wall's upper part: the step there must be caught.
            let (stepped, _) = seam_ratio(&residuals(
                &position,
                &normal,
                &value,
                lamp,
                gap,
                Some(0),
                step,
            ));
            eprintln!("{name} {sets:?}: with a synthetic {step} step on +X: ratio {stepped:.3}");
            assert!(
                stepped > 1.0,
                "{name}: a seam of {step} is not detected ({stepped})"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// A spot-lit square and a small receiver above it: the GPU's whole-RSM gather against the CPU's
// adaptive quadrature of the same one-bounce integral (bounce_reference::spot_plane).

const HALF_SIDE: f32 = 1.0;
const FLOOR_ALBEDO: f32 = 0.5;
/// Half the side of the receiver. It hides a patch of the floor from the lamp (the ray from the
/// lamp through the receiver meets the floor 0.3 to 0.5 away from below it, the patch's half-side
/// about 0.015): about 0.1% of the receiver's indirect irradiance is lost, which the 2% bound
/// absorbs. Small enough for that, large enough for the camera's 100+ pixels.
const RECEIVER: f32 = 0.01;
const LAMP: Vec3 = Vec3::new(0.6, 1.5, 0.3);
/// Towards (-0.2, 0, -0.1) on the floor: 31 degrees from straight down, so the square is seen
/// off the map's axis (Omega_t / Omega_0 well below 1) and the soft edge between the 25 degree
/// core and the 50 degree cone runs across it.
const AIM: Vec3 = Vec3::new(-0.2, 0.0, -0.1);

fn spot_plane_scene(height: f32) -> Scene {
    let light = Light::Spot(SpotLight {
        name: None,
        position: LAMP,
        direction: (AIM - LAMP).normalize(),
        intensity: Vec3::ONE,
        outer_angle_degrees: 50.0,
        inner_angle_degrees: 25.0,
        indirect: true,
    });
    floor_and_receiver(
        HALF_SIDE,
        FLOOR_ALBEDO,
        RECEIVER,
        height,
        -1.5,
        light,
        "tests/lights.rs",
    )
}

/// E_ind at a receiver facing down at heights 0.5 and 1 above the spot-lit square: the GPU's
/// indirect radiance times pi / (strength rho_receiver), rho_receiver = 1, against the CPU
/// integral of the same configuration (no occlusion, no clamp): within 2%.
fn spot_lit_plane_matches_the_cpu_integral() {
    for height in [0.5f32, 1.0] {
        let measured = receiver_irradiance(
            spot_plane_scene(height),
            &["rsm.sampler=whole", "rsm.size=128"],
        );

        let spot = SpotSource {
            position: LAMP.as_dvec3(),
            direction: (AIM - LAMP).as_dvec3(),
            intensity: 1.0,
            inner_angle_degrees: 25.0,
            outer_angle_degrees: 50.0,
        };
        let patch = LambertianPatch {
            centre: DVec3::ZERO,
            normal: DVec3::Y,
            half_u: DVec3::X * f64::from(HALF_SIDE),
            half_v: DVec3::Z * f64::from(HALF_SIDE),
            albedo: f64::from(FLOOR_ALBEDO),
        };
        let at = Receiver {
            position: DVec3::new(0.0, f64::from(height), 0.0),
            normal: DVec3::NEG_Y,
        };
        let expected = spot_plane_irradiance(&spot, &patch, &at, &AdaptiveOptions::default())
            .expect("the reference integrates");
        assert!(expected.value > 0.0, "the reference is 0");
        let error = (measured - expected.value).abs() / expected.value;
        eprintln!(
            "spot plane, h = {height}: GPU E = {measured:.6}, CPU integral {:.6} \
             (estimate ±{:.1e}), error {:.3}%",
            expected.value,
            expected.error_estimate,
            error * 100.0
        );
        assert!(
            error < 0.02,
            "h = {height}: E = {measured} against the CPU integral {}",
            expected.value
        );
    }
}

/// The point light's cube RSM is where the shaders look it up: the surface stored in texel
/// (face, s, t) lies in a direction from the lamp that `cube_face_uv` (the face selection the
/// shaders mirror) maps back to that face and texel, to half a texel.
fn cube_rsm_texels_are_where_the_lookup_finds_them() {
    let s = session(PIPELINE, POINT);
    let lamp = point_of(&s).position;
    let res = 64u32;
    let req = request(&s, SIZE, &["rsm.size=64"]);
    let (renderer, _) = s.render(&req).expect("frame renders");
    let position = read(&s, &renderer, "rsm.bulb.position");
    assert_eq!((position.width, position.height), (res, 6 * res));
    let (mut checked, mut worst, mut elsewhere) = (0, 0.0f32, 0);
    for face in 0..6 {
        for t in 0..res {
            for u in 0..res {
                let p = position.data[((face * res + t) * res + u) as usize];
                if p[3] < 0.5 {
                    continue;
                }
                let (found, st) = cube_face_uv(xyz(p) - lamp);
                let expected = bounce_scene::glam::Vec2::new(u as f32 + 0.5, t as f32 + 0.5);
                let off = (st * res as f32 - expected).abs().max_element();
                // On an edge both faces hold the same direction: compare the texel only when the
                // lookup picks the face that rendered it.
                if found as u32 == face {
                    worst = worst.max(off);
                    checked += 1;
                } else {
                    elsewhere += 1;
                }
            }
        }
    }
    eprintln!(
        "cube RSM: {checked} texels, worst offset {worst:.3} texels; {elsewhere} looked up on \
         another face"
    );
    // The floor fills the -Y face, the walls most of +X, -X and +Z (the top and front are open).
    assert!(
        checked > 2 * 64 * 64,
        "only {checked} texels hold a surface"
    );
    // Only texels on a face's edge may be found on the next face (rounding of equal coordinates).
    assert!(
        elsewhere <= 4 * 6 * 64,
        "{elsewhere} texels are found on another face"
    );
    assert!(
        worst <= 0.55,
        "a texel is {worst} texels from where the lookup finds it"
    );
}

/// The light-map views show a 2D map: the first light's that has one. A cube is not shown (the
/// display pass samples a 2D texture: binding it was a GPU validation error), so a scene lit only
/// by a point light has no `rsm-flux` view, and the mixed scene shows the sun's.
fn light_map_views_skip_cube_maps() {
    for (scene, expected) in [
        (POINT, None),
        (MIXED, Some("rsm.sun.flux")),
        (SPOT, Some("rsm.lamp.flux")),
    ] {
        let s = session(PIPELINE, scene);
        let views = &s.graph.loaded.pipeline.views;
        let shown = views.get("rsm-flux").map(|v| v.resource.as_str());
        assert_eq!(shown, expected, "{scene}");
        if expected.is_some() {
            let mut req = request(&s, (32, 24), &[]);
            req.view = Some("rsm-flux".to_owned());
            s.render(&req).expect("the view renders");
        }
    }
}

tests!(Gpu: [
    spot_point_and_mixed_frames_are_finite_and_lit,
    spot_lights_inside_its_cone_and_nothing_outside,
    indirect_light_reaches_the_shadows,
    red_bleeds_onto_the_floor_next_to_the_red_wall,
    point_light_has_no_seams_at_the_cube_faces,
    spot_lit_plane_matches_the_cpu_integral,
    cube_rsm_texels_are_where_the_lookup_finds_them,
    light_map_views_skip_cube_maps,
]);
