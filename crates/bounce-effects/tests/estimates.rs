//! The estimates against bounce-reference's exact sums on small synthetic maps: a lit floor
//! under a ceiling with a blocker between them (the blocked share), and a floor and a ceiling lit
//! by a lamp between them (the bounces' powers). Each estimate lies within three of its own
//! standard errors of the exact value, and those errors are small enough to decide with.

use bounce_effects::{Bvh, DirectLight, LightMaps, blocked_share, bounce_powers, luminance};
use bounce_reference::{GBuffer, GatherParams, Gatherer, Image4, LightSpace, Rsm, next_bounce};
use glam::{DVec3, Mat4, Vec3};

const N: u32 = 8;

/// Texel `(x, y)` of an `N x N` grid over the unit square at height `z`.
fn on_plane(x: u32, y: u32, z: f32) -> [f32; 4] {
    [
        (x as f32 + 0.5) / N as f32,
        (y as f32 + 0.5) / N as f32,
        z,
        1.0,
    ]
}

/// A map of `rows` planes stacked: plane `i` at height `z[i]` with normal `normal[i]`.
fn planes(z: &[f32], normal: &[f32], albedo: f32) -> Rsm {
    let h = N * z.len() as u32;
    let plane = |y: u32| (y / N) as usize;
    Rsm {
        flux: Image4::filled(N, h, [albedo, albedo, albedo, 1.0]),
        normal: Image4::from_fn(N, h, |_, y| [0.0, 0.0, normal[plane(y)], 0.0]),
        position: Image4::from_fn(N, h, |x, y| on_plane(x, y % N, z[plane(y)])),
    }
}

fn space() -> LightSpace {
    LightSpace {
        view_projection: Mat4::IDENTITY,
        texel_area: 1.0 / (N * N) as f32,
        texel_flux: Vec3::splat(0.05),
    }
}

/// A square blocker at height 0.5 over `x` in `[0, half]`.
fn blocker(half: f32) -> Bvh {
    let (a, b, c, d) = (
        Vec3::new(-1.0, -1.0, 0.5),
        Vec3::new(half, -1.0, 0.5),
        Vec3::new(half, 2.0, 0.5),
        Vec3::new(-1.0, 2.0, 0.5),
    );
    Bvh::build(&[[a, b, c], [a, c, d]])
}

fn sun() -> DirectLight {
    DirectLight::Directional {
        irradiance: Vec3::ONE,
        to_light: Vec3::Z,
    }
}

/// The exact blocked share: the whole-map gather with and without visibility, summed.
fn exact_blocked(gbuffer: &GBuffer, maps: &LightMaps, bvh: &Bvh) -> f64 {
    let sum = |occluders: Option<&Bvh>| {
        let mut g =
            Gatherer::new(&maps.rsm, &maps.space, &GatherParams::whole(1.0)).expect("gatherer");
        if let Some(b) = occluders {
            g = g.with_visibility(b);
        }
        let image = g.image(gbuffer).expect("image");
        image
            .data
            .iter()
            .map(|p| luminance(DVec3::new(p[0].into(), p[1].into(), p[2].into())))
            .sum::<f64>()
    };
    1.0 - sum(Some(bvh)) / sum(None)
}

fn ceiling_gbuffer() -> GBuffer {
    GBuffer {
        albedo: Image4::filled(N, N, [0.5, 0.5, 0.5, 1.0]),
        normal: Image4::filled(N, N, [0.0, 0.0, -1.0, 0.0]),
        position: Image4::from_fn(N, N, |x, y| on_plane(x, y, 1.0)),
    }
}

#[test]
fn the_blocked_share_is_the_exact_one_within_its_error() {
    let maps = LightMaps {
        rsm: planes(&[0.0], &[1.0], 0.6),
        space: space(),
        direct: sun(),
    };
    let gbuffer = ceiling_gbuffer();
    for half in [0.3, 0.5, 0.8] {
        let bvh = blocker(half);
        let exact = exact_blocked(&gbuffer, &maps, &bvh);
        let e = blocked_share(&gbuffer, std::slice::from_ref(&maps), &bvh, 1.0, 400, 1)
            .expect("estimate");
        eprintln!("blocker to x={half}: exact {exact:.4}, estimate {e:?}");
        assert!(
            exact > 0.05 && exact < 0.95,
            "the case decides something: {exact}"
        );
        assert!(e.z_score(exact).abs() < 3.0, "{e:?} against {exact}");
        assert!(e.std_error < 0.03, "{e:?}");
    }
    // Nothing between them: nothing blocked, exactly.
    let none = Bvh::build(&[]);
    let e = blocked_share(&gbuffer, &[maps], &none, 1.0, 200, 1).expect("estimate");
    assert_eq!(e.value, 0.0);
}

/// The flux a map's texels reflect, in luminance.
fn power(rsm: &Rsm, space: &LightSpace) -> f64 {
    rsm.flux
        .data
        .iter()
        .zip(&rsm.position.data)
        .filter(|(_, p)| p[3] > 0.5)
        .map(|(f, _)| {
            luminance(Vec3::new(f[0], f[1], f[2]).as_dvec3() * space.texel_flux.as_dvec3())
        })
        .sum()
}

/// `P_2 / P_1` and `P_3 / P_1` by next_bounce's iteration.
fn exact_powers(maps: &LightMaps, occluders: Option<&Bvh>) -> [f64; 2] {
    let direct = |x, n| maps.direct.at(x, n);
    let p1 = power(&maps.rsm, &maps.space);
    let b2 = next_bounce(
        &maps.rsm,
        &maps.rsm,
        &maps.space,
        &GatherParams::whole(1.0),
        occluders,
        direct,
    )
    .expect("bounce 2");
    let vpls2 = Rsm {
        flux: b2,
        ..maps.rsm.clone()
    };
    let b3 = next_bounce(
        &maps.rsm,
        &vpls2,
        &maps.space,
        &GatherParams::whole(1.0),
        occluders,
        direct,
    )
    .expect("bounce 3");
    let p2 = power(&vpls2, &maps.space);
    let vpls3 = Rsm {
        flux: b3,
        ..maps.rsm.clone()
    };
    [p2 / p1, power(&vpls3, &maps.space) / p1]
}

#[test]
fn the_bounce_powers_are_the_exact_iteration_within_their_error() {
    // A floor and a ceiling, a lamp between them lighting both.
    let maps = LightMaps {
        rsm: planes(&[0.0, 1.0], &[1.0, -1.0], 0.7),
        space: space(),
        direct: DirectLight::Point {
            intensity: Vec3::ONE,
            position: Vec3::new(0.5, 0.5, 0.5),
        },
    };
    for occluders in [None, Some(blocker(0.5))] {
        let exact = exact_powers(&maps, occluders.as_ref());
        let e = bounce_powers(
            std::slice::from_ref(&maps),
            occluders.as_ref(),
            1.0,
            3,
            4000,
            3,
        )
        .expect("estimate");
        for (k, exact) in [2u32, 3].into_iter().zip(exact) {
            let est = e.relative_to_first(k).expect("estimated");
            eprintln!("bounce {k}: exact {exact:.4}, estimate {est:?}");
            assert!(exact > 0.01, "bounce {k} carries light: {exact}");
            assert!(
                est.z_score(exact).abs() < 3.0,
                "bounce {k}: {est:?} against {exact}"
            );
            assert!(est.std_error < 0.1 * exact, "bounce {k}: {est:?}");
        }
        let ratio = e.ratio(3).expect("ratio");
        assert!((ratio.value - exact[1] / exact[0]).abs() < 3.0 * ratio.std_error);
    }
}
