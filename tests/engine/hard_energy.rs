//! Energy and the 1/d^2 singularity.
//!
//! - A white (albedo 1) closed box never reflects more indirect power than the direct power it
//!   received: checked with the CPU reference's whole-RSM gather over receivers covering the six
//!   faces, on an exact RSM of the lit floor and on the RSM the GPU renders of a white box.
//! - Where walls meet the floor, the clamp `d^2 >= k^2 A_t` bounds what one texel can give; the
//!   energy it removes is measured against the unclamped whole-RSM sum on GPU read-backs, and no
//!   corner pixel may be brighter than a stated multiple of its neighbourhood.

use crate::hard_common::*;
use bounce_reference::{GatherParams, Gatherer, Image4, LightSpace, Rsm, Sampler};
use bounce_scene::glam::{Mat4, Vec3};

/// The six faces of the unit cube `[0, 1]^3`: origin, two edges, inward normal.
const FACES: [(Vec3, Vec3, Vec3, Vec3); 6] = [
    (Vec3::ZERO, Vec3::X, Vec3::Z, Vec3::Y),
    (Vec3::Y, Vec3::X, Vec3::Z, Vec3::NEG_Y),
    (Vec3::ZERO, Vec3::Y, Vec3::Z, Vec3::X),
    (Vec3::X, Vec3::Y, Vec3::Z, Vec3::NEG_X),
    (Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z),
    (Vec3::Z, Vec3::X, Vec3::Y, Vec3::NEG_Z),
];

/// Indirect power received by the inside of the unit cube: the whole-RSM irradiance at the
/// centres of an `m x m` grid on each face, times the cell area (rgb summed).
/// `light` gives the clamp's texel area and the texel flux (the whole-RSM gather needs no
/// projection).
fn received_power(rsm: &Rsm, light: &LightSpace, clamp_k: f32, m: u32) -> f64 {
    let params = GatherParams {
        sampler: Sampler::Whole,
        vpl_count: 1,
        radius_texels: 0.0,
        strength: 1.0,
        clamp_k,
    };
    let gather = Gatherer::new(rsm, light, &params).expect("valid inputs");
    let cell = 1.0 / f64::from(m * m);
    let mut power = 0.0;
    for (origin, u, v, n) in FACES {
        for a in 0..m {
            for b in 0..m {
                let x =
                    origin + u * ((a as f32 + 0.5) / m as f32) + v * ((b as f32 + 0.5) / m as f32);
                power += gather.irradiance_at(x, n).iter().sum::<f64>() * cell;
            }
        }
    }
    power
}

/// Power the RSM's texels reflect (rgb summed), `Phi_p = stored reflectance * texel flux`: with
/// albedo 1, the direct power received.
fn reflected_power(rsm: &Rsm, light: &LightSpace) -> f64 {
    let texel_flux = light.texel_flux.to_array();
    rsm.flux
        .data
        .iter()
        .zip(&rsm.position.data)
        .filter(|(_, p)| p[3] > 0.5)
        .map(|(f, _)| (0..3).map(|c| f64::from(f[c] * texel_flux[c])).sum::<f64>())
        .sum()
}

/// The floor of the unit cube lit straight from above by E_L = 1 (the lid let the light in),
/// as an `n x n` RSM: reflectance 1 (albedo 1), normal up, and texel flux `E_L A_t`.
fn lit_floor(n: u32) -> (Rsm, LightSpace) {
    let at = 1.0 / (n * n) as f32;
    let rsm = Rsm {
        flux: Image4::filled(n, n, [1.0, 1.0, 1.0, 1.0]),
        normal: Image4::filled(n, n, [0.0, 1.0, 0.0, 0.0]),
        position: Image4::from_fn(n, n, |i, j| {
            [
                (i as f32 + 0.5) / n as f32,
                0.0,
                (j as f32 + 0.5) / n as f32,
                1.0,
            ]
        }),
    };
    let light = LightSpace {
        view_projection: Mat4::IDENTITY,
        texel_area: at,
        texel_flux: Vec3::splat(at),
    };
    (rsm, light)
}

/// In a closed convex box every direction from the floor meets a wall, so the exact one-bounce
/// power is the reflected power: P_ind = rho P_dir, and P_ind <= P_dir for rho <= 1. The estimator
/// sums point-to-point 1/d^2 terms; with the clamp at k >= 1 and receivers at least as fine as the
/// texels, it stays within [1 - 1/n, 1] of P_dir (measured: 0.974 at n = 16, 0.987 at n = 32,
/// 0.994 at n = 64). Without the clamp it creates energy: 0.54/n too much (the midpoint rule
/// over-counting the pairs a texel apart at the edges: 1.034, 1.017, 1.008).
fn energy_white_closed_box_never_reflects_more_than_it_receives() {
    for n in [16, 32] {
        let (rsm, light) = lit_floor(n);
        let direct = reflected_power(&rsm, &light);
        assert!((direct - 3.0).abs() < 1e-4, "E_L * floor area * 3 channels");
        for (m, k) in [(n, 1.0), (2 * n, 1.0), (n, 2.0), (n, 4.0)] {
            let ratio = received_power(&rsm, &light, k, m) / direct;
            eprintln!("closed box n = {n}, m = {m}, k = {k}: P_ind / P_dir = {ratio:.5}");
            assert!(
                ratio <= 1.0,
                "n {n} m {m} k {k}: the box creates energy: {ratio}"
            );
            if k == 1.0 {
                let floor = 1.0 - 1.0 / n as f64;
                assert!(ratio >= floor, "n {n} m {m}: {ratio} below {floor}");
            }
        }
        let unclamped = received_power(&rsm, &light, 0.0, n) / direct;
        eprintln!("closed box n = {n}, no clamp: P_ind / P_dir = {unclamped:.5}");
        assert!(
            unclamped > 1.0 && unclamped < 1.0 + 1.0 / n as f64,
            "without the clamp: {unclamped}"
        );
    }
}

/// A unit box without its lid, white, lit through the top by the GPU's own RSM; receivers cover
/// the five faces and the missing lid (closing the box for what is reflected).
fn energy_white_box_on_the_gpu() {
    // Each face with its own vertices: shared ones would get smoothed (averaged) normals.
    let corners = [
        [0, 0, 0],
        [1, 0, 0],
        [1, 0, 1],
        [0, 0, 1],
        [0, 1, 0],
        [1, 1, 0],
        [1, 1, 1],
        [0, 1, 1],
    ];
    let quads = [
        [1, 4, 3, 2],
        [1, 2, 6, 5],
        [2, 3, 7, 6],
        [3, 4, 8, 7],
        [4, 1, 5, 8],
    ];
    let mut open_box = String::new();
    for (q, quad) in quads.iter().enumerate() {
        for &c in quad {
            let [x, y, z] = corners[c - 1];
            open_box += &format!("v {x} {y} {z}\n");
        }
        let v = 4 * q + 1;
        open_box += &format!("f {} {} {}\nf {} {} {}\n", v, v + 1, v + 2, v, v + 2, v + 3);
    }
    let mut scene = obj_scene("white_box", &open_box);
    for m in &mut scene.materials {
        m.albedo = [1.0; 3];
    }
    scene.camera = bounce_scene::Camera {
        position: Vec3::new(0.5, 2.5, -1.5),
        target: Vec3::new(0.5, 0.3, 0.5),
        up: Vec3::Y,
        fov_y_degrees: 50.0,
    };
    // Straight down every texel lands on the floor; tilted, part of the light lands on the
    // outside of a wall, reflected away from the box: the bound holds, less tightly.
    for (case, travel, tight) in [
        ("white_box_straight_down", Vec3::NEG_Y, true),
        ("white_box_tilted", Vec3::new(0.3, -1.0, 0.1), false),
    ] {
        let s = session(with_light(scene.clone(), travel, Vec3::ONE));
        let frame = render(&s, case, (64, 48), &["rsm.size=32", "rsm.sampler=full"]);
        frame.assert_finite();
        frame.assert_direct_bounded();
        frame.assert_indirect_bounded();
        let (rsm, light) = (frame.rsm(), frame.light_space());
        let direct = reflected_power(&rsm, &light);
        // The light's rectangle covers the box: E_L times at least the floor's area arrives.
        assert!(direct >= 3.0 * 0.999, "{case}: {direct}");
        let k = frame.float("rsm.clamp_k");
        let ratio = received_power(&rsm, &light, k, 32) / direct;
        eprintln!("{case}: P_ind / P_dir = {ratio:.5}");
        assert!(ratio <= 1.0, "{case}: the box creates energy: {ratio}");
        if tight {
            assert!(ratio >= 1.0 - 1.0 / 32.0, "{case}: {ratio}");
        }
    }
}

/// Indirect irradiance `S` per pixel (mean of rgb of `L / (strength rho / pi)`), 0 off geometry.
fn irradiance(frame: &Frame) -> Vec<f64> {
    let indirect = frame.image("indirect");
    let albedo = frame.image("gbuffer.albedo");
    let strength = f64::from(frame.float("rsm.strength"));
    (0..frame.pixels())
        .map(|i| {
            if !frame.is_geometry(i) {
                return 0.0;
            }
            (0..3)
                .map(|c| {
                    let rho = f64::from(albedo.data[i][c]);
                    f64::from(indirect.data[i][c]) * std::f64::consts::PI / (strength * rho)
                })
                .sum::<f64>()
                / 3.0
        })
        .collect()
}

/// Pixels on the floor or a vertical face that touch, in the image and within `reach` in the
/// world, a pixel of the other kind: the receivers where walls (and blocks) meet the floor.
fn corner_pixels(frame: &Frame, reach: f32) -> Vec<usize> {
    let position = frame.image("gbuffer.position");
    let normal = frame.image("gbuffer.normal");
    let (w, h) = (position.width as i64, position.height as i64);
    let floor = |i: usize| normal.data[i][1] > 0.99 && position.data[i][1] < reach;
    let wall = |i: usize| normal.data[i][1].abs() < 0.1;
    (0..frame.pixels())
        .filter(|&i| frame.is_geometry(i) && (floor(i) || wall(i)))
        .filter(|&i| {
            let (x, y) = ((i as i64) % w, (i as i64) / w);
            let p = Vec3::from_slice(&position.data[i][..3]);
            (-1..=1).any(|dy| {
                (-1..=1).any(|dx| {
                    let (nx, ny) = (x + dx, y + dy);
                    if nx < 0 || ny < 0 || nx >= w || ny >= h {
                        return false;
                    }
                    let j = (ny * w + nx) as usize;
                    frame.is_geometry(j)
                        && ((floor(i) && wall(j)) || (wall(i) && floor(j)))
                        && (Vec3::from_slice(&position.data[j][..3]) - p).length() < reach
                })
            })
        })
        .collect()
}

/// Largest ratio of a corner pixel's irradiance to the median over the pixels of its surface
/// (normal within 8 degrees) in the 9 x 9 window around it, corner pixels excluded.
fn worst_corner_ratio(frame: &Frame, s: &[f64], corners: &[usize]) -> f64 {
    let normal = frame.image("gbuffer.normal");
    let w = normal.width as i64;
    let h = normal.height as i64;
    let is_corner: std::collections::HashSet<usize> = corners.iter().copied().collect();
    let mut worst: f64 = 0.0;
    for &i in corners {
        let n = Vec3::from_slice(&normal.data[i][..3]);
        let (x, y) = ((i as i64) % w, (i as i64) / w);
        let mut around = Vec::new();
        for dy in -4..=4 {
            for dx in -4..=4 {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx >= w || ny >= h {
                    continue;
                }
                let j = (ny * w + nx) as usize;
                if frame.is_geometry(j)
                    && !is_corner.contains(&j)
                    && Vec3::from_slice(&normal.data[j][..3]).dot(n) > 0.99
                {
                    around.push(s[j]);
                }
            }
        }
        if around.len() < 5 {
            continue;
        }
        around.sort_by(f64::total_cmp);
        let median = around[around.len() / 2];
        if median > 0.0 {
            worst = worst.max(s[i] / median);
        }
    }
    worst
}

/// The default scene, where the walls and the blocks meet the floor. The clamp (k = 1) removes
/// a few percent of the whole-RSM irradiance over the image, more as k grows; with it no corner
/// pixel is brighter than 3 times the median of its surface's neighbourhood. Physically the
/// irradiance a wall receives from the lit floor is continuous up to the edge (the form factor
/// of a half-plane from its edge is 1/2), so a corner three times brighter than pixels a few
/// texels away is the singularity, not the light.
fn singularity_where_walls_meet_the_floor() {
    // The converging pipeline's samples near the corners (its squares around the receiver's
    // texel) stay finite, with the reservoirs reused or not.
    converging(&cornell(), "singularity", (64, 48), &[]);
    let s = session(cornell());
    let sets = ["rsm.sampler=full", "rsm.size=48", "rsm.radius=48"];
    let frame = render(&s, "singularity_k1", (64, 48), &sets);
    frame.assert_finite();
    frame.assert_indirect_bounded();
    frame.assert_matches_reference(&frame.gather_params());
    let (gbuffer, rsm, light) = (frame.gbuffer(), frame.rsm(), frame.light_space());
    let mut previous = 0.0;
    for k in [0.5f32, 1.0, 2.0, 4.0] {
        let loss = bounce_reference::clamp_energy_loss(&gbuffer, &rsm, &light, k)
            .expect("valid read-backs");
        eprintln!(
            "clamp k = {k}: removes {:.3}% of the whole-RSM irradiance ({:e} of {:e})",
            100.0 * loss.fraction,
            loss.unclamped - loss.clamped,
            loss.unclamped
        );
        assert!(loss.fraction >= previous, "the loss grows with k");
        previous = loss.fraction;
        if k == 1.0 {
            assert!(
                loss.fraction > 0.0 && loss.fraction < 0.05,
                "the default clamp removes {:.3}%",
                100.0 * loss.fraction
            );
        }
    }

    let texel = frame.texel_area().sqrt();
    let corners = corner_pixels(&frame, 3.0 * texel);
    assert!(corners.len() > 20, "{} corner pixels", corners.len());
    let clamped = worst_corner_ratio(&frame, &irradiance(&frame), &corners);
    let mut unclamped_sets = sets.to_vec();
    unclamped_sets.push("rsm.clamp_k=0");
    let bare = render(&s, "singularity_k0", (64, 48), &unclamped_sets);
    bare.assert_finite();
    let unclamped = worst_corner_ratio(&bare, &irradiance(&bare), &corners);
    eprintln!(
        "{} corner pixels: brightest / neighbourhood median = {clamped:.2} with k = 1, {unclamped:.2} without the clamp",
        corners.len()
    );
    assert!(
        clamped <= 3.0,
        "a corner pixel is {clamped:.2} x its neighbourhood"
    );
    // The measure bites: without the clamp the same corners exceed the bound.
    assert!(unclamped > 3.0, "without the clamp: {unclamped:.2}");
}

/// A floor and a table top above it, lit straight down. Floor receivers see only VPLs in their
/// own plane (numerator exactly 0: `d` has no component along the normal) and the table's top
/// (facing away: `max(0, n_p . d) = 0`), so their indirect light is exactly 0, with the clamp and
/// without it (where `d = 0` pairs must give 0, not 0/0); the table's underside, facing the lit
/// floor, is lit indirectly.
fn coplanar_and_back_facing_vpls_give_zero_not_nan() {
    let text = "\
        v -2 0 -2\nv -2 0 2\nv 2 0 2\nv 2 0 -2\nvn 0 1 0\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n\
        v -1 0.5 -1\nv -1 0.5 1\nv 1 0.5 1\nv 1 0.5 -1\nvn 0 1 0\nf 5//2 6//2 7//2\nf 5//2 7//2 8//2\n";
    let scene = with_camera(
        with_light(obj_scene("table", text), Vec3::NEG_Y, Vec3::ONE),
        bounce_scene::Camera {
            position: Vec3::new(0.3, 0.12, -2.4),
            target: Vec3::new(0.0, 0.35, 0.0),
            up: Vec3::Y,
            fov_y_degrees: 60.0,
        },
    );
    for k in ["1", "0"] {
        let case = format!("coplanar_back_facing_k{k}");
        for frame in converging(&scene, &case, (64, 48), &[&format!("rsm.clamp_k={k}")]) {
            // The floor sees only coplanar and back-facing VPLs, and the filter's normal stop
            // is zero between it and the lit underside above it: exactly 0 there too.
            let position = frame.image("gbuffer.position");
            let indirect = frame.image("indirect.denoised");
            let floor: Vec<usize> = (0..frame.pixels())
                .filter(|&i| frame.is_geometry(i) && position.data[i][1] == 0.0)
                .collect();
            assert!(
                floor.len() > 200,
                "{}: {} floor pixels",
                frame.case,
                floor.len()
            );
            for i in floor {
                assert_eq!(
                    indirect.data[i][..3],
                    [0.0; 3],
                    "{}: floor pixel {i}",
                    frame.case
                );
            }
            // ... while the table's underside, facing the lit floor, is lit.
            let normal = frame.image("gbuffer.normal");
            let underside: Vec<usize> = (0..frame.pixels())
                .filter(|&i| frame.is_geometry(i) && normal.data[i][1] < -0.99)
                .collect();
            let lit = underside
                .iter()
                .filter(|&&i| indirect.data[i][0] > 0.0)
                .count();
            assert!(
                underside.len() > 200 && lit == underside.len(),
                "{}: {lit} of {} underside pixels lit",
                frame.case,
                underside.len()
            );
        }
    }
    let s = session(scene);
    for k in ["1", "0"] {
        let case = format!("coplanar_back_facing_k{k}");
        let frame = render(
            &s,
            &case,
            (64, 48),
            &[
                "rsm.sampler=full",
                "rsm.size=64",
                "rsm.radius=32",
                &format!("rsm.clamp_k={k}"),
            ],
        );
        frame.assert_finite();
        frame.assert_direct_bounded();
        frame.assert_indirect_bounded();
        frame.assert_matches_reference(&frame.gather_params());
        let position = frame.image("gbuffer.position");
        let normal = frame.image("gbuffer.normal");
        let indirect = frame.image("indirect");
        let (mut floor, mut underside, mut lit_underside) = (0, 0, 0);
        for i in (0..frame.pixels()).filter(|&i| frame.is_geometry(i)) {
            if position.data[i][1] == 0.0 {
                floor += 1;
                assert_eq!(indirect.data[i][..3], [0.0; 3], "{case}: floor pixel {i}");
            } else if normal.data[i][1] < -0.99 {
                underside += 1;
                lit_underside += usize::from(indirect.data[i][0] > 0.0);
            }
        }
        assert!(
            floor > 200 && underside > 200,
            "{case}: {floor} {underside}"
        );
        assert_eq!(
            lit_underside, underside,
            "{case}: the underside is lit by the floor"
        );
    }
}

tests!(Gpu: [
    energy_white_closed_box_never_reflects_more_than_it_receives,
    energy_white_box_on_the_gpu,
    singularity_where_walls_meet_the_floor,
    coplanar_and_back_facing_vpls_give_zero_not_nan,
]);
