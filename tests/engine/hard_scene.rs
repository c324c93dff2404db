//! Hard cases of the scene on the GPU: light directions, cameras, output sizes and the scene's
//! scale. Every frame is checked over every resource for NaN and Inf and against the bounds of
//! `hard_common` (direct <= rho/pi E_L cos, indirect within what the clamp allows); where a
//! reference exists (the CPU gather on the same textures, the analytic direct light, the same scene
//! at another scale) the frame must match it. The light directions, the camera inside geometry
//! and the scales also run through the converging pipeline, with and without the reuse of its
//! reservoirs (`hard_common::converging`): no history or reservoir turns NaN or Inf.

use crate::hard_common::*;
use bounce_scene::glam::Vec3;
use bounce_scene::{Camera, Orbit, Scene};

const SIZE: (u32, u32) = (80, 60);

/// The full sampler is deterministic and smooth, so the GPU-vs-CPU comparison is sharp.
const FULL: &[&str] = &["rsm.sampler=full", "rsm.size=64", "rsm.radius=16"];

/// A 10 x 10 ground with a unit cube in the middle.
const GROUND_AND_CUBE: &str = "\
v -5 0 -5\nv 5 0 -5\nv 5 0 5\nv -5 0 5\n\
v -0.5 0 -0.5\nv 0.5 0 -0.5\nv 0.5 0 0.5\nv -0.5 0 0.5\n\
v -0.5 1 -0.5\nv 0.5 1 -0.5\nv 0.5 1 0.5\nv -0.5 1 0.5\n\
f 1 3 2\nf 1 4 3\n\
f 5 6 10\nf 5 10 9\nf 6 7 11\nf 6 11 10\nf 7 8 12\nf 7 12 11\nf 8 5 9\nf 8 9 12\n\
f 9 10 11\nf 9 11 12\n";

/// Renders, checks the universal bounds and the CPU reference; returns the frame.
fn checked(s: &bounce::session::Session, case: &str, size: (u32, u32), sets: &[&str]) -> Frame {
    let frame = render(s, case, size, sets);
    frame.assert_finite();
    frame.assert_direct_bounded();
    frame.assert_indirect_bounded();
    frame.assert_matches_reference(&frame.gather_params());
    frame
}

fn ground_and_cube(case: &str, elevation_deg: f32) -> Scene {
    let e = elevation_deg.to_radians();
    let scene = obj_scene(case, GROUND_AND_CUBE);
    let scene = with_light(scene, Vec3::new(e.cos(), -e.sin(), 0.0), Vec3::ONE);
    with_camera(
        scene,
        Camera {
            position: Vec3::new(1.0, 7.0, -9.0),
            target: Vec3::new(1.0, 0.0, 0.0),
            up: Vec3::Y,
            fov_y_degrees: 50.0,
        },
    )
}

/// Ground pixels (normal up, on the plane y = 0) split into those no geometry can shadow and those
/// in the cube's shadow corridor well behind it; the fraction of each that the direct pass gets
/// right (fully lit: V = 1; in shadow: exactly 0).
fn ground_shadow_quality(frame: &Frame) -> (f64, f64, usize, usize) {
    let position = frame.image("gbuffer.position");
    let normal = frame.image("gbuffer.normal");
    let direct = frame.image("direct");
    let albedo = frame.image("gbuffer.albedo");
    let light = frame.light();
    let (mut open, mut open_ok, mut corridor, mut corridor_ok) = (0, 0, 0, 0);
    for i in 0..frame.pixels() {
        let (p, n) = (position.data[i], normal.data[i]);
        if !(p[3] > 0.5 && n[1] > 0.99 && p[1].abs() < 1e-4) {
            continue;
        }
        let cos = Vec3::from_slice(&n[..3])
            .normalize()
            .dot(light.direction_to_light);
        let expected = albedo.data[i][0] / std::f32::consts::PI * light.irradiance().x * cos;
        let value = direct.data[i][0];
        if p[2].abs() > 1.0 {
            open += 1;
            open_ok += usize::from((value - expected).abs() <= 1e-4 * expected);
        } else if p[0] > 2.0 && p[0] < 4.5 && p[2].abs() < 0.3 {
            corridor += 1;
            corridor_ok += usize::from(value == 0.0);
        }
    }
    (
        open_ok as f64 / open.max(1) as f64,
        corridor_ok as f64 / corridor.max(1) as f64,
        open,
        corridor,
    )
}

fn light_straight_down_parallel_to_up() {
    let scene = with_light(cornell(), Vec3::NEG_Y, Vec3::ONE);
    let s = session(scene);
    let frame = checked(&s, "light_straight_down", SIZE, FULL);
    assert!(frame.light().view_proj.is_finite());
    let (lit, facing) = frame.assert_direct_bounded();
    // Straight down, the floor around the blocks and the block tops are lit; the walls are edge-on.
    assert!(
        lit * 4 > facing,
        "only {lit} of {facing} pixels facing the light are fully lit"
    );
    assert!(frame.mean("indirect") > 0.0, "no indirect light");
}

fn light_from_below_the_floor() {
    // The light travels up: it reaches only the underside of the floor.
    let scene = with_light(cornell(), Vec3::Y, Vec3::ONE);
    let s = session(scene.clone());
    // From the published camera everything in view is inside the box: no light may leak in.
    // Direct light is exactly 0 (the floor shadows everything). The only indirect light is that of
    // VPLs on the outside of the (slightly tilted) red wall onto receivers on its inside: coplanar
    // pairs whose numerator is the product of two f32 rounding errors (each dot product is at most
    // ~8 eps |d|, eps = 2^-24), so at most 64 eps^2 = 2e-13 of what a facing pair would give.
    // 1e-9 of rho/pi E_L leaves four orders of magnitude for summing a thousand texels.
    let inside = checked(&s, "light_from_below_inside", SIZE, FULL);
    // The converging pipeline's samples meet the same coplanar pairs: no leak either.
    for frame in converging(&scene, "light_from_below_inside", SIZE, &[]) {
        assert!(
            frame
                .image("direct")
                .data
                .iter()
                .all(|p| p[..3] == [0.0; 3]),
            "{}: light from below leaks into the box through `direct`",
            frame.case
        );
        let leak = frame
            .image("indirect.denoised")
            .data
            .iter()
            .flat_map(|p| p[..3].iter().copied())
            .fold(0.0f32, f32::max);
        eprintln!("{}: largest indirect inside the box {leak:e}", frame.case);
        assert!(
            leak <= 1e-9 / std::f32::consts::PI,
            "{}: light from below leaks into the box: {leak:e}",
            frame.case
        );
    }
    assert!(inside.geometry_count() > 0);
    let direct = inside.image("direct");
    assert!(
        direct.data.iter().all(|p| p[..3] == [0.0; 3]),
        "light from below leaks into the box through `direct`"
    );
    let leak = inside
        .image("indirect")
        .data
        .iter()
        .flat_map(|p| p[..3].iter().copied())
        .fold(0.0f32, f32::max);
    eprintln!("light from below: largest indirect inside the box {leak:e}");
    assert!(
        leak <= 1e-9 / std::f32::consts::PI,
        "light from below leaks into the box through `indirect`: {leak:e}"
    );
    // From below, the underside of the floor faces the light and nothing occludes it: every
    // pixel of it gets exactly rho/pi E_L.
    let below = with_camera(
        scene,
        Camera {
            position: Vec3::new(278.0, -900.0, 280.0),
            target: Vec3::new(278.0, 0.0, 280.0),
            up: Vec3::Z,
            fov_y_degrees: 50.0,
        },
    );
    let s = session(below);
    let frame = checked(&s, "light_from_below_underside", SIZE, FULL);
    let (lit, facing) = frame.assert_direct_bounded();
    assert!(facing > 1000, "the underside fills the view: {facing}");
    assert_eq!(lit, facing, "pixels of the lit underside are not fully lit");
}

fn grazing(case: &str, elevation_deg: f32, min_open: f64, min_corridor: f64) {
    let scene = ground_and_cube(case, elevation_deg);
    for frame in converging(&scene, case, SIZE, &[]) {
        assert!(
            frame.mean("indirect.denoised") > 0.0,
            "{}: no bounce",
            frame.case
        );
    }
    let s = session(scene);
    let frame = checked(&s, case, SIZE, &["rsm.sampler=full", "rsm.radius=16"]);
    let (open, corridor, n_open, n_corridor) = ground_shadow_quality(&frame);
    eprintln!(
        "{case}: {:.1}% of {n_open} open ground pixels fully lit, {:.1}% of {n_corridor} corridor pixels in shadow",
        100.0 * open,
        100.0 * corridor
    );
    assert!(n_open > 500 && n_corridor > 20, "{n_open} {n_corridor}");
    assert!(
        open >= min_open,
        "{case}: shadow acne: only {:.1}% of the open ground is fully lit",
        100.0 * open
    );
    assert!(
        corridor >= min_corridor,
        "{case}: the cube's shadow is lost: {:.1}% of its corridor is dark",
        100.0 * corridor
    );
}

fn light_grazing_1_degree() {
    grazing("light_grazing_1_degree", 1.0, 0.99, 0.99);
}

fn light_grazing_0_1_degree() {
    grazing("light_grazing_0_1_degree", 0.1, 0.99, 0.99);
}

fn camera_at_the_minimum_orbit_distance() {
    // The viewer's closest zoom: 0.1 units from a target on the back wall.
    let mut orbit = Orbit {
        yaw_deg: 0.0,
        pitch_deg: 0.0,
        distance: 1.0,
        target: Vec3::new(278.0, 273.0, 559.2),
    };
    orbit.zoom(0.0);
    assert_eq!(orbit.distance, Orbit::MIN_DISTANCE);
    let camera = orbit.to_camera(39.3, Vec3::Y);
    let s = session(with_camera(cornell(), camera));
    let frame = checked(&s, "camera_at_minimum_distance", SIZE, FULL);
    // The wall 0.1 away fills the view: the near plane does not clip it.
    assert_eq!(
        frame.geometry_count(),
        frame.pixels(),
        "the near plane clips the wall"
    );
    assert!(
        frame.mean("indirect") > 0.0,
        "the back wall receives indirect light"
    );
}

fn camera_inside_geometry() {
    // Inside the tall block (closed on five sides, the floor below), looking towards +z; one of
    // its inner faces is 1.8 degrees from grazing the light.
    let camera = Camera {
        position: Vec3::new(368.0, 165.0, 351.0),
        target: Vec3::new(368.0, 165.0, 600.0),
        up: Vec3::Y,
        fov_y_degrees: 90.0,
    };
    let scene = with_camera(cornell(), camera);
    for frame in converging(&scene, "camera_inside_geometry", SIZE, &[]) {
        assert_eq!(frame.geometry_count(), frame.pixels(), "{}", frame.case);
    }
    let s = session(scene);
    let frame = checked(
        &s,
        "camera_inside_geometry",
        SIZE,
        &["rsm.sampler=full", "rsm.radius=16"],
    );
    assert_eq!(
        frame.geometry_count(),
        frame.pixels(),
        "inside a closed block every pixel sees its walls"
    );
    // No direct light reaches the inside of a closed block, except where the PCF footprint
    // reaches past the block's zero-thickness walls: the taps span r texels around a lookup that
    // is up to r + 1/2 + slope_bias (here r + 1) texels off along the normal, so a directly lit
    // pixel must have, within 2r + 2 texels of its own shadow-map texel, a texel through which the
    // light reaches deeper than the pixel.
    let direct = frame.image("direct");
    let position = frame.image("gbuffer.position");
    let shadow = frame.image("shadow.sun.depth");
    let light = frame.light();
    assert_eq!(frame.float("shadow.slope_bias"), 0.5);
    let reach = 2 * frame.int("shadow.pcf_radius") + 2;
    let mut lit = 0;
    for i in 0..frame.pixels() {
        if direct.data[i][..3] == [0.0; 3] {
            continue;
        }
        lit += 1;
        let ndc = light
            .view_proj
            .project_point3(Vec3::from_slice(&position.data[i][..3]));
        let st = (
            ((ndc.x * 0.5 + 0.5) * shadow.width as f32).floor() as i64,
            ((0.5 - ndc.y * 0.5) * shadow.height as f32).floor() as i64,
        );
        let near_outline = (-reach..=reach).any(|dy| {
            (-reach..=reach).any(|dx| {
                let (tx, ty) = (st.0 + dx, st.1 + dy);
                tx < 0
                    || ty < 0
                    || shadow
                        .get(tx as u32, ty as u32)
                        .is_none_or(|t| t[0] > ndc.z)
            })
        });
        assert!(
            near_outline,
            "pixel {:?} inside the block is lit, {reach}+ texels from the block's outline",
            xy(i, frame.image("direct").width)
        );
    }
    eprintln!(
        "inside the block: {lit} of {} pixels lit through the PCF footprint",
        frame.pixels()
    );
}

/// Straight above the box centre, looking down with up = +Y (parallel to the view).
fn camera_pitch_plus_90() {
    let camera = Camera {
        position: Vec3::new(278.0, 1500.0, 280.0),
        target: Vec3::new(278.0, 0.0, 280.0),
        up: Vec3::Y,
        fov_y_degrees: 50.0,
    };
    assert!(camera.view().is_finite());
    // The orbit stops short of the pole and still gives a valid camera.
    let orbit = Orbit::from_camera(&camera);
    assert_eq!(orbit.pitch_deg, Orbit::MAX_PITCH_DEG);
    assert!(orbit.to_camera(50.0, Vec3::Y).validate().is_ok());
    let s = session(with_camera(cornell(), camera));
    let frame = checked(&s, "camera_pitch_plus_90", SIZE, FULL);
    let (lit, _) = frame.assert_direct_bounded();
    assert!(lit > 500, "the lit floor seen from above: {lit} pixels");
    assert!(frame.mean("indirect") > 0.0);
}

/// Straight below the floor looking up with up = +Y, the light travelling up: the underside of
/// the floor, unoccluded, is lit at exactly rho/pi E_L.
fn camera_pitch_minus_90() {
    let camera = Camera {
        position: Vec3::new(278.0, -650.0, 280.0),
        target: Vec3::new(278.0, 0.0, 280.0),
        up: Vec3::Y,
        fov_y_degrees: 50.0,
    };
    let scene = with_light(with_camera(cornell(), camera), Vec3::Y, Vec3::ONE);
    let s = session(scene);
    let frame = checked(&s, "camera_pitch_minus_90", SIZE, FULL);
    let (lit, facing) = frame.assert_direct_bounded();
    assert!(facing > 1000, "the underside fills the view: {facing}");
    assert_eq!(lit, facing, "pixels of the lit underside are not fully lit");
}

fn output_1x1() {
    let s = session(cornell());
    let frame = checked(&s, "output_1x1", (1, 1), FULL);
    assert_eq!(
        frame.geometry_count(),
        1,
        "the centre of the view is the back wall"
    );
    assert!(frame.mean("hdr") > 0.0);
}

fn output_very_wide() {
    let s = session(cornell());
    let limit = s.gpu.max_texture_side();
    // As wide as the device allows, one pixel high. At the scene's 39.3 degrees vertically the
    // horizontal field of view would be 179.98 degrees and the box a pixel wide: narrow the
    // vertical one (to 0.004 degrees) so that the horizontal one is 60 degrees.
    let mut scene = cornell();
    let aspect = limit as f32;
    scene.camera.fov_y_degrees = (2.0 * (30f32.to_radians().tan() / aspect).atan()).to_degrees();
    scene.camera.validate().expect("a valid camera");
    let wide = session(scene);
    let frame = checked(&wide, "output_very_wide", (limit, 1), &[]);
    assert!(
        frame.geometry_count() * 2 > frame.pixels(),
        "the box fills most of the row: {} of {}",
        frame.geometry_count(),
        frame.pixels()
    );
    assert!(frame.mean("hdr") > 0.0);
    // The scene's own camera at that width: the box is a pixel or two in the middle.
    let frame = render(&s, "output_very_wide_default_fov", (limit, 1), &[]);
    frame.assert_finite();
    frame.assert_direct_bounded();
    frame.assert_indirect_bounded();
    // One more pixel is refused with an error that names the textures and the limit.
    let req = request(&s, (limit + 1, 1), &[]);
    let error = s.render(&req).err().expect("wider than the device limit");
    let gpu = error
        .downcast_ref::<bounce_gpu::GpuError>()
        .unwrap_or_else(|| panic!("not a GPU error: {error:#}"));
    assert!(
        matches!(gpu, bounce_gpu::GpuError::TooLarge { width, limit: l, .. } if *width == limit + 1 && *l == limit),
        "{gpu}"
    );
    let message = gpu.to_string();
    assert!(
        message.contains("gbuffer") && message.contains(&limit.to_string()),
        "{message}"
    );
}

/// Relative RMSE of `name` between two frames over the pixels that are geometry in both.
fn relative_rmse(a: &Frame, b: &Frame, name: &str) -> f64 {
    let mask: Vec<bool> = (0..a.pixels())
        .map(|i| a.is_geometry(i) && b.is_geometry(i))
        .collect();
    bounce_reference::relative_rmse(&a.image4(name), &b.image4(name), &mask).expect("same sizes")
}

/// The converging pipeline's indirect light at another scale against scale 1's. Without reuse
/// the image is the same to a relative RMSE of 1e-4, as the seed's. With reuse each pixel shows
/// the one sample it kept, a discrete choice that f32 rounding at another scale can flip, and
/// the flip travels to its neighbours and its next frames: the image is another, equally
/// unbiased noisy estimate (measured at 80x60 after 4 frames: 12% from scale 1's at 1e5, 3% at
/// 1e6, 0.01% at 1e4), so what must agree is its mean, within the 2% to which
/// `receiver_sampling` holds reuse's mean to the whole map's.
fn assert_same_converged_light(frame: &Frame, at_1: &Frame) {
    let reuse = frame.request.params.bool("reuse.enabled") == Some(true);
    let error = relative_rmse(frame, at_1, "indirect.denoised");
    let ratio = frame.mean("indirect.denoised") / at_1.mean("indirect.denoised");
    eprintln!(
        "{}: the indirect light's relative RMSE {error:e}, mean ratio {ratio:.5}",
        frame.case
    );
    if reuse {
        assert!(
            (ratio - 1.0).abs() < 0.02,
            "{}: the indirect light's mean is {ratio} times scale 1's",
            frame.case
        );
    } else {
        assert!(
            error < 1e-4,
            "{}: the indirect light differs from scale 1 by a relative RMSE of {error:e}",
            frame.case
        );
    }
}

/// The Cornell box at `factor` times its size (mesh, bounds, camera) renders the image it renders
/// at 1: the same pixels are geometry (99.9%: rounding may move an edge pixel) and direct,
/// indirect and final agree to a relative RMSE of 1e-4. In exact arithmetic they are identical
/// (every length in the engine is relative to the scene or a texel); in f32 the positions round
/// differently, which can move a paper sample across a texel edge (observed: 5e-6).
fn renders_the_same_at(factors: &[f32]) {
    let s = session(cornell());
    let reference = checked(&s, "scale_1", SIZE, &[]);
    let converged = converging(&cornell(), "scale_1", SIZE, &[]);
    for &factor in factors {
        let case = format!("scale_{factor:e}");
        let scaled_frames = converging(&scaled(cornell(), factor), &case, SIZE, &[]);
        for (frame, at_1) in scaled_frames.iter().zip(&converged) {
            assert_same_converged_light(frame, at_1);
        }
        let s = session(scaled(cornell(), factor));
        let frame = checked(&s, &case, SIZE, &[]);
        let same_coverage = (0..frame.pixels())
            .filter(|&i| frame.is_geometry(i) == reference.is_geometry(i))
            .count();
        assert!(
            same_coverage * 1000 >= frame.pixels() * 999,
            "{case}: only {same_coverage} of {} pixels agree on being geometry",
            frame.pixels()
        );
        for name in ["direct", "indirect", "hdr"] {
            let error = relative_rmse(&frame, &reference, name);
            eprintln!("{case}: `{name}` relative RMSE {error:e}");
            assert!(
                error < 1e-4,
                "{case}: `{name}` differs from scale 1 by a relative RMSE of {error:e}"
            );
        }
    }
}

fn scale_1e_minus_3_and_1e5_render_the_same_image() {
    renders_the_same_at(&[1e-3, 1e5]);
}

/// Far beyond: 1e-12 (a box of 0.6 picometre-units) to 1e15. Before the gather evaluated
/// `(num / m) / (pi m)` instead of `num / (pi m^2)`, `m^2` overflowed f32 from about 1e7 on and
/// the indirect light faded (84% RMSE at 1e8, black at 1e10).
fn scale_1e_minus_12_to_1e15_render_the_same_image() {
    renders_the_same_at(&[1e-12, 1e8, 1e15]);
}

tests!(Gpu: [
    light_straight_down_parallel_to_up,
    light_from_below_the_floor,
    light_grazing_1_degree,
    light_grazing_0_1_degree,
    camera_at_the_minimum_orbit_distance,
    camera_inside_geometry,
    camera_pitch_plus_90,
    camera_pitch_minus_90,
    output_1x1,
    output_very_wide,
    scale_1e_minus_3_and_1e5_render_the_same_image,
    scale_1e_minus_12_to_1e15_render_the_same_image,
]);
