//! Further bounces of the lights' maps (`rsm.bounces`, shaders/lib/bounce.wgsl): the second and
//! third bounces the GPU stores equal the CPU reference's iteration (bounce-reference's
//! `next_bounce`) on the same read-back maps, for a directional light's map and a point light's
//! cube; in a closed room of one albedo each bounce reflects at most that albedo times the
//! previous one's power, and nearly all of it (a geometric series).

use crate::common::maps::{cube_texel_solid_angle, light_space, read_maps, scene_bvh};
use crate::common::{image4, read, request, session};
use bounce::effects::maps::direct_light;
use bounce_gpu::LightInput;
use bounce_reference::{GatherParams, Image4, next_bounce, relative_rmse};
use glam::Vec3;

const SUN: &str = "assets/scenes/cornell_box.ron";
const POINT_CLOSED: &str = "assets/scenes/cornell_box_point_closed.ron";

/// The light's irradiance at a texel, as lib/bounce.wgsl computes it.
fn direct(light: &LightInput) -> impl Fn(Vec3, Vec3) -> Vec3 + Sync + '_ {
    let direct = direct_light(light);
    move |x, n| direct.at(x, n)
}

/// Relative RMSE of the GPU's stored bounce against the CPU's over the texels with a surface.
fn compare(gpu: &Image4, cpu: &Image4, position: &Image4, what: &str) -> f64 {
    let mask: Vec<bool> = position.data.iter().map(|p| p[3] > 0.5).collect();
    let peak = cpu
        .data
        .iter()
        .flat_map(|p| &p[..3])
        .fold(0.0f32, |m, v| m.max(*v));
    assert!(peak > 0.0, "{what}: the reference bounce is black");
    let rmse = relative_rmse(gpu, cpu, &mask).expect("same sizes");
    eprintln!("{what}: relative RMSE {rmse:.2e} against the CPU iteration");
    rmse
}

/// Bounces 2 and 3 of the first light on the GPU (the whole map: every texel gathers every
/// other) against the CPU's iteration on the GPU's own previous bounce.
fn bounces_match_the_cpu(scene: &str, rsm_size: u32, clamp_k: f32) {
    let s = session("pipelines/rsm.ron", scene);
    let sets = [
        "rsm.bounces=3".to_owned(),
        "rsm.sampler=whole".to_owned(),
        format!("rsm.size={rsm_size}"),
        format!("rsm.clamp_k={clamp_k}"),
    ];
    let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
    let req = request(&s, (32, 24), &sets);
    let (renderer, _) = s.render(&req).expect("frame renders");
    let inputs = s.frame_inputs(&req).expect("inputs");
    let light = inputs.lights.first().expect("a light");
    let name = s.scene.lights.first().expect("a light").name().to_owned();
    let receivers = read_maps(&s, &renderer, &name, "flux");
    for (k, vpl_flux) in [(2, "flux"), (3, "bounce2")] {
        let mut vpls = read_maps(&s, &renderer, &name, vpl_flux);
        let space = light_space(light, &mut vpls);
        let cpu = next_bounce(
            &receivers,
            &vpls,
            &space,
            &GatherParams::whole(clamp_k),
            None,
            direct(light),
        )
        .expect("reference bounce");
        let gpu = image4(read(&s, &renderer, &format!("rsm.{name}.bounce{k}")));
        let rmse = compare(
            &gpu,
            &cpu,
            &receivers.position,
            &format!("{scene} bounce {k}"),
        );
        // The stored values are 16-bit: 1e-3 of rounding, far below the 2% asked.
        assert!(rmse < 0.02, "{scene}: bounce {k} is {rmse} from the CPU's");
    }
    // The gather reads the total of the three bounces.
    let total = image4(read(&s, &renderer, &format!("rsm.{name}.total3")));
    let parts: Vec<Image4> = ["flux", "bounce2", "bounce3"]
        .iter()
        .map(|f| image4(read(&s, &renderer, &format!("rsm.{name}.{f}"))))
        .collect();
    for (i, t) in total.data.iter().enumerate() {
        for (c, value) in t.iter().take(3).enumerate() {
            let sum: f32 = parts.iter().map(|p| p.data[i][c]).sum();
            assert!(
                (value - sum).abs() <= 2e-3 * sum.abs().max(1e-3),
                "texel {i}: total {value} is not the bounces' sum {sum}"
            );
        }
    }
}

fn the_sun_lit_box_bounces_match_the_cpu_iteration() {
    bounces_match_the_cpu(SUN, 24, 1.0);
}

fn the_spot_lit_box_bounces_match_the_cpu_iteration() {
    // Unclamped: the spot's clamp grows with the distance from the lamp, the reference's not.
    bounces_match_the_cpu("assets/scenes/cornell_box_spot.ron", 24, 0.0);
}

fn the_point_lit_closed_box_bounces_match_the_cpu_iteration() {
    // Unclamped: the cube's clamp grows with the distance from the lamp, the reference's not.
    bounces_match_the_cpu(POINT_CLOSED, 12, 0.0);
}

/// A closed cubic room, its faces wound to face inwards, as OBJ text.
fn closed_room() -> String {
    let mut obj = String::new();
    let mut faces = String::new();
    let mut vertex = 0;
    // (axis, side): the face at coordinate `side` on `axis`, its normal pointing inwards.
    for axis in 0..3 {
        for side in [-1.0f32, 1.0] {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let corner = |a: f32, b: f32| {
                let mut p = Vec3::ZERO;
                p[axis] = side;
                p[u] = a;
                p[v] = b;
                p
            };
            let quad = [
                corner(-1.0, -1.0),
                corner(1.0, -1.0),
                corner(1.0, 1.0),
                corner(-1.0, 1.0),
            ];
            for p in quad {
                obj.push_str(&format!("v {} {} {}\n", p.x, p.y, p.z));
            }
            let inward = -side;
            let normal = (quad[1] - quad[0]).cross(quad[2] - quad[0]);
            let (a, b, c, d) = (vertex + 1, vertex + 2, vertex + 3, vertex + 4);
            if normal[axis] * inward > 0.0 {
                faces.push_str(&format!("f {a} {b} {c}\nf {a} {c} {d}\n"));
            } else {
                faces.push_str(&format!("f {a} {c} {b}\nf {a} {d} {c}\n"));
            }
            vertex += 4;
        }
    }
    obj + &faces
}

/// A point light in the middle of a closed room of one albedo: the cube sees every wall, all
/// the light each bounce reflects lands on a wall, so bounce k+1's power is the albedo times
/// bounce k's, less what the clamp of the 1/d^2 singularity removes along the room's edges.
fn each_bounce_reflects_at_most_the_albedo_of_the_last() {
    let dir = std::env::temp_dir().join(format!("bounce_room_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch folder");
    std::fs::write(dir.join("room.obj"), closed_room()).expect("write the room");
    let ron = "Scene(mesh: \"room.obj\", \
        camera: (position: (0.0, 0.0, -0.9), target: (0.0, 0.0, 1.0), up: (0.0, 1.0, 0.0), \
        fov_y_degrees: 90.0), \
        lights: [Point(name: \"bulb\", position: (0.1, 0.2, 0.05), intensity: (1.0, 1.0, 1.0))])";
    std::fs::write(dir.join("room.ron"), ron).expect("write the scene");
    let scene = bounce_scene::Scene::load(&dir.join("room.ron")).expect("the room loads");
    let _ = std::fs::remove_dir_all(&dir);
    let s = crate::common::session_of("pipelines/rsm.ron", scene);
    let req = request(
        &s,
        (32, 24),
        &["rsm.bounces=3", "rsm.sampler=whole", "rsm.size=16"],
    );
    let (renderer, _) = s.render(&req).expect("frame renders");
    let power = |flux: &str| -> f64 {
        let image = image4(read(&s, &renderer, &format!("rsm.bulb.{flux}")));
        image
            .data
            .iter()
            .enumerate()
            .map(|(i, t)| f64::from(t[0] + t[1] + t[2]) * f64::from(cube_texel_solid_angle(i, 16)))
            .sum()
    };
    let first = image4(read(&s, &renderer, "rsm.bulb.flux"));
    let albedo = first.data.iter().map(|t| t[0]).fold(0.0f32, f32::max);
    assert!(albedo > 0.0, "the room reflects nothing");
    let seen = first.data.iter().filter(|t| t[0] > 0.0).count();
    assert_eq!(seen, first.data.len(), "the cube does not see every wall");
    let (p1, p2, p3) = (power("flux"), power("bounce2"), power("bounce3"));
    eprintln!(
        "albedo {albedo}: bounce powers {p1:.4e}, {p2:.4e}, {p3:.4e}; ratios {:.4}, {:.4}",
        p2 / p1,
        p3 / p2
    );
    for (ratio, k) in [(p2 / p1, 2), (p3 / p2, 3)] {
        assert!(
            ratio <= f64::from(albedo) * 1.001,
            "bounce {k} reflects {ratio} of the one before, more than the albedo {albedo}"
        );
        assert!(
            ratio >= 0.9 * f64::from(albedo),
            "bounce {k} reflects only {ratio} of the one before (albedo {albedo})"
        );
    }
}

/// With rsm.occlusion the second bounce tests one VPL per texel and frame (lib/bounce.wgsl):
/// averaged over the frames of pipelines/converge.ron it reaches the CPU's iteration with exact
/// visibility, which the bounce without visibility does not.
fn the_second_bounce_with_visibility_converges_to_the_exact_iteration() {
    let s = session("pipelines/converge.ron", POINT_CLOSED);
    let bvh = scene_bvh(&s);
    let frames = 256;
    let history = format!("temporal.max_history={frames}");
    let sets = [
        "rsm.bounces=2",
        "rsm.occlusion=true",
        "rsm.size=12",
        "rsm.clamp_k=0",
        history.as_str(),
    ];
    let req = request(&s, (32, 24), &sets);
    let renderer = s.renderer(&req).expect("renderer");
    let inputs = s.frame_inputs(&req).expect("inputs");
    let mut mean: Option<Image4> = None;
    for _ in 0..frames {
        renderer.render(&s.gpu, &inputs).expect("frame renders");
        let b = image4(read(&s, &renderer, "rsm.bulb.bounce2"));
        match &mut mean {
            None => mean = Some(b),
            Some(m) => m.add_rgb(&b),
        }
    }
    let mut mean = mean.expect("frames ran");
    for t in &mut mean.data {
        for c in &mut t[..3] {
            *c /= frames as f32;
        }
    }
    let light = inputs.lights.first().expect("a light");
    let receivers = read_maps(&s, &renderer, "bulb", "flux");
    let mut vpls = read_maps(&s, &renderer, "bulb", "flux");
    let space = light_space(light, &mut vpls);
    let exact = |occluders| {
        next_bounce(
            &receivers,
            &vpls,
            &space,
            &GatherParams::whole(0.0),
            occluders,
            direct(light),
        )
        .expect("reference bounce")
    };
    let visible = compare(
        &mean,
        &exact(Some(&bvh)),
        &receivers.position,
        "bounce 2, visibility on",
    );
    let unoccluded = compare(
        &exact(None),
        &exact(Some(&bvh)),
        &receivers.position,
        "bounce 2 without visibility",
    );
    assert!(
        visible < 0.05,
        "bounce 2 with visibility: {visible} from the exact iteration"
    );
    assert!(
        unoccluded > 2.0 * visible,
        "without visibility {unoccluded}, with {visible}"
    );
}

// Core: they run on OpenGL too, where a cube is written one face per dispatch.
tests!(Core: [
    the_second_bounce_with_visibility_converges_to_the_exact_iteration,
    the_sun_lit_box_bounces_match_the_cpu_iteration,
    the_spot_lit_box_bounces_match_the_cpu_iteration,
    the_point_lit_closed_box_bounces_match_the_cpu_iteration,
    each_bounce_reflects_at_most_the_albedo_of_the_last,
]);
