//! What exact visibility costs: the whole-map gather of a 256x256 RSM at a few receivers of a
//! Cornell-like box, with and without visibility, against the box alone (40 triangles) and the
//! box with a 50k-triangle sphere in it.
//! `cargo run --release -p bounce-reference --example visibility_cost`

use std::time::Instant;

use bounce_reference::{Bvh, GatherParams, Gatherer, Image4, LightSpace, Rsm, Sampler};
use glam::{Mat4, Vec3};

const RES: u32 = 256;

fn quad(origin: Vec3, u: Vec3, v: Vec3) -> [[Vec3; 3]; 2] {
    [
        [origin, origin + u, origin + u + v],
        [origin, origin + u + v, origin + v],
    ]
}

/// The room `[0, 1]^3` open at y = 0: five walls of two quads each, and two blocks (their four
/// sides and top): 40 triangles.
fn cornell_box() -> Vec<[Vec3; 3]> {
    let mut t = Vec::new();
    let (x, y, z) = (Vec3::X, Vec3::Y, Vec3::Z);
    for half in [0.0, 0.5] {
        t.extend(quad(Vec3::new(half, 0.0, 0.0), x * 0.5, y)); // floor
        t.extend(quad(Vec3::new(half, 0.0, 1.0), x * 0.5, y)); // ceiling
        t.extend(quad(Vec3::new(half, 1.0, 0.0), x * 0.5, z)); // back
        t.extend(quad(Vec3::new(0.0, half, 0.0), y * 0.5, z)); // left
        t.extend(quad(Vec3::new(1.0, half, 0.0), y * 0.5, z)); // right
    }
    for (min, size) in [
        (Vec3::new(0.15, 0.2, 0.0), Vec3::new(0.3, 0.3, 0.3)),
        (Vec3::new(0.55, 0.5, 0.0), Vec3::new(0.3, 0.3, 0.6)),
    ] {
        let (sx, sy, sz) = (x * size.x, y * size.y, z * size.z);
        t.extend(quad(min, sx, sz));
        t.extend(quad(min + sy, sx, sz));
        t.extend(quad(min, sy, sz));
        t.extend(quad(min + sx, sy, sz));
        t.extend(quad(min + sz, sx, sy));
    }
    t
}

/// A UV sphere of `2 n (2n)` triangles (less the poles' degenerate ones).
fn sphere(centre: Vec3, radius: f32, n: u32) -> Vec<[Vec3; 3]> {
    let at = |i: u32, j: u32| {
        let (theta, phi) = (
            std::f32::consts::PI * i as f32 / n as f32,
            std::f32::consts::TAU * j as f32 / (2 * n) as f32,
        );
        centre
            + radius
                * Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.sin() * phi.sin(),
                    theta.cos(),
                )
    };
    let mut t = Vec::new();
    for i in 0..n {
        for j in 0..2 * n {
            t.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            t.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    t
}

/// The floor lit from straight above: a VPL at every texel centre of `[0, 1]^2`, normal up.
fn floor_rsm() -> (Rsm, LightSpace) {
    let mut rsm = Rsm {
        flux: Image4::filled(RES, RES, [0.0; 4]),
        normal: Image4::filled(RES, RES, [0.0; 4]),
        position: Image4::filled(RES, RES, [0.0; 4]),
    };
    let area = 1.0 / (RES * RES) as f32;
    for j in 0..RES {
        for i in 0..RES {
            let k = (j * RES + i) as usize;
            let (x, y) = (
                (i as f32 + 0.5) / RES as f32,
                1.0 - (j as f32 + 0.5) / RES as f32,
            );
            rsm.flux.data[k] = [0.7, 0.7, 0.7, 1.0];
            rsm.normal.data[k] = [0.0, 0.0, 1.0, 0.0];
            rsm.position.data[k] = [x, y, 0.0, 1.0];
        }
    }
    let light = LightSpace {
        view_projection: Mat4::IDENTITY, // the whole-map sampler never projects
        texel_area: area,
        texel_flux: Vec3::splat(area),
    };
    (rsm, light)
}

fn main() {
    let (rsm, light) = floor_rsm();
    let params = GatherParams {
        sampler: Sampler::Whole,
        vpl_count: 0,
        radius_texels: 0.0,
        strength: 1.0,
        clamp_k: 1.0,
    };
    // Ceiling points facing down and wall points facing in.
    let receivers: Vec<(Vec3, Vec3)> = (0..4)
        .flat_map(|k| {
            let s = 0.2 + 0.2 * k as f32;
            [
                (Vec3::new(s, 0.6, 0.999), Vec3::NEG_Z),
                (Vec3::new(0.001, s, 0.5), Vec3::X),
                (Vec3::new(0.999, s, 0.3), Vec3::NEG_X),
                (Vec3::new(s, 0.999, 0.7), Vec3::NEG_Y),
            ]
        })
        .collect();
    let plain = Gatherer::new(&rsm, &light, &params).expect("valid inputs");
    let start = Instant::now();
    let mut total = 0.0;
    for &(x, n) in &receivers {
        total += plain.irradiance_at(x, n)[0];
    }
    let per = start.elapsed().as_secs_f64() / receivers.len() as f64;
    println!(
        "plain whole-map gather, {RES}x{RES} VPLs: {:.2} ms per receiver",
        per * 1e3
    );

    let room = cornell_box();
    let mut with_sphere = room.clone();
    with_sphere.extend(sphere(Vec3::new(0.5, 0.45, 0.75), 0.2, 112));
    for (name, triangles) in [("cornell box", room), ("box + sphere", with_sphere)] {
        let start = Instant::now();
        let bvh = Bvh::build(&triangles);
        let build = start.elapsed().as_secs_f64();
        let visible = plain.clone().with_visibility(&bvh);
        let start = Instant::now();
        let mut seen = 0.0;
        for &(x, n) in &receivers {
            seen += visible.irradiance_at(x, n)[0];
        }
        let per = start.elapsed().as_secs_f64() / receivers.len() as f64;
        println!(
            "{name}: {} triangles, {} nodes, depth {}, built in {:.1} ms; visible gather {:.1} ms \
             per receiver ({:.0} ns per VPL), {:.0}% of the plain irradiance left",
            bvh.triangle_count(),
            bvh.node_count(),
            bvh.depth(),
            build * 1e3,
            per * 1e3,
            per * 1e9 / f64::from(RES * RES),
            100.0 * seen / total
        );
    }
}
