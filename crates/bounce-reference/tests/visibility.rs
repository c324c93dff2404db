//! Exact visibility of the VPLs (crate docs, "Visibility"): what it removes and what it must
//! leave alone.

mod support;

use bounce_reference::{Bvh, Gatherer, Image4, LightSpace, Rsm, Sampler, indexed_triangles};
use glam::Vec3;
use support::{Receiver, gbuffer_of, lit_disk, lit_plane, lit_square, params};

/// Two triangles covering the quad `origin + s u + t v`, `s, t` in `[0, 1]`, via an index list
/// as a mesh would give them.
fn quad(origin: Vec3, u: Vec3, v: Vec3) -> Vec<[Vec3; 3]> {
    let corners = [origin, origin + u, origin + u + v, origin + v];
    indexed_triangles(&corners, &[0, 1, 2, 0, 2, 3]).expect("valid indices")
}

fn irradiance(gatherer: &Gatherer, r: &Receiver) -> f64 {
    gatherer.irradiance_at(r.position, r.normal)[0]
}

/// Every sampler at `radius` texels, with 256 samples where the sampler takes a count.
fn samplers(radius: f32) -> impl Iterator<Item = bounce_reference::GatherParams> {
    Sampler::ALL
        .into_iter()
        .map(move |s| params(s, 256, radius))
}

#[test]
fn without_an_occluder_between_them_the_visible_gather_is_the_plain_one() {
    let (rsm, light) = lit_square(1.0, 32, 0.7, 2.0);
    let receivers = [
        Receiver::facing_down(0.0, 0.0, 0.4),
        Receiver::facing_down(0.3, -0.5, 0.2),
        Receiver::facing_down(-0.6, 0.6, 1.0),
    ];
    let gbuffer = gbuffer_of(&receivers, 1);
    // No triangles; a ceiling above every receiver; the lit floor itself (every VPL lies on
    // it, at t = 0 of its segments).
    let occluders = [
        Vec::new(),
        quad(Vec3::new(-2.0, -2.0, 1.5), Vec3::X * 4.0, Vec3::Y * 4.0),
        quad(Vec3::new(-1.0, -1.0, 0.0), Vec3::X * 2.0, Vec3::Y * 2.0),
    ];
    for triangles in &occluders {
        let bvh = Bvh::build(triangles);
        for p in samplers(10.0) {
            let plain = Gatherer::new(&rsm, &light, &p).expect("valid");
            let visible = plain.clone().with_visibility(&bvh);
            let image = plain.image(&gbuffer).expect("valid");
            assert!(
                image.data[..3].iter().all(|texel| texel[0] > 0.0),
                "{}",
                p.sampler
            );
            assert_eq!(
                visible.image(&gbuffer).expect("valid"),
                image,
                "{}",
                p.sampler
            );
        }
    }
}

#[test]
fn a_wall_between_the_vpls_and_the_receiver_blocks_everything() {
    let (rsm, light) = lit_square(1.0, 32, 0.7, 2.0);
    let wall = Bvh::build(&quad(
        Vec3::new(-5.0, -5.0, 0.5),
        Vec3::X * 10.0,
        Vec3::Y * 10.0,
    ));
    let receivers = [
        Receiver::facing_down(0.0, 0.0, 1.0),
        Receiver::facing_down(0.6, -0.3, 0.8),
    ];
    let gbuffer = gbuffer_of(&receivers, 1);
    for p in samplers(10.0) {
        let plain = Gatherer::new(&rsm, &light, &p).expect("valid");
        let visible = plain.clone().with_visibility(&wall);
        for r in &receivers {
            assert!(irradiance(&plain, r) > 0.0, "{}", p.sampler);
            assert_eq!(
                visible.irradiance_at(r.position, r.normal),
                [0.0; 3],
                "{}",
                p.sampler
            );
        }
        // The image path too: black geometry pixels (alpha 1), background untouched.
        let image = visible.image(&gbuffer).expect("valid");
        assert_eq!(
            &image.data,
            &[[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0], [0.0; 4]]
        );
    }
}

/// `rsm` with the texels whose VPL fails `keep` emptied: the visible set, chosen by hand.
fn masked(rsm: &Rsm, keep: impl Fn(Vec3) -> bool) -> Rsm {
    let mut out = rsm.clone();
    for texel in &mut out.position.data {
        if !keep(Vec3::new(texel[0], texel[1], texel[2])) {
            texel[3] = 0.0;
        }
    }
    out
}

#[test]
fn a_half_plane_occluder_removes_the_vpls_behind_its_edge() {
    // A lit disk at z = 0 and a receiver at height 0.8; an opaque half-plane x < edge at z = 0.4,
    // where every segment crosses at its midpoint: the VPLs with (x_p.x + x.x) / 2 < edge are
    // hidden. (No texel centre puts a crossing within 1e-4 of the edge.)
    let (rsm, light) = lit_disk(1.0, 64, 0.7, 2.0);
    let whole = params(Sampler::Whole, 0, 0.0);
    for (receiver, edge) in [
        (Receiver::facing_down(0.1, -0.2, 0.8), 0.23f32),
        (Receiver::facing_down(0.0, 0.0, 0.8), 0.0),
    ] {
        let occluder = Bvh::build(&quad(
            Vec3::new(-10.0, -10.0, 0.4),
            Vec3::X * (10.0 + edge),
            Vec3::Y * 20.0,
        ));
        let x = receiver.position;
        let plain = irradiance(
            &Gatherer::new(&rsm, &light, &whole).expect("valid"),
            &receiver,
        );
        let gatherer = Gatherer::new(&rsm, &light, &whole).expect("valid");
        let visible = irradiance(&gatherer.with_visibility(&occluder), &receiver);
        assert!(0.0 < visible && visible < plain, "{visible} of {plain}");
        // The brute-force expectation: the plain gather over the visible texels alone. Hidden
        // texels add an exact 0 in the same order, so the sums agree to the bit.
        let visible_rsm = masked(&rsm, |p| (p.x + x.x) / 2.0 >= edge);
        let expected = irradiance(
            &Gatherer::new(&visible_rsm, &light, &whole).expect("valid"),
            &receiver,
        );
        assert_eq!(visible, expected, "edge {edge}");
        // Centred over the disk with the edge through its centre, symmetry leaves half.
        if edge == 0.0 {
            assert!((visible / plain - 0.5).abs() < 1e-12, "{}", visible / plain);
        }
    }
}

#[test]
fn the_surfaces_a_segment_starts_and_ends_on_do_not_block_it() {
    // The corner of an open box: a lit floor z = 0 over x in (0, 1], walls x = 0 and y = 1
    // meeting it at right angles, the receivers on the walls. Each segment starts on a floor
    // triangle and ends on a wall triangle (which share edges with the floor's); only
    // T_MIN / T_MAX keep them from blocking it.
    let (rsm, light): (Rsm, LightSpace) = lit_plane(1.0, 64, 0.7, 2.0, |p| p.x > 0.0);
    let mut triangles = Vec::new();
    for k in 0..4 {
        // The floor and the walls in 4 strips each, so segments also end near triangle edges.
        let s = k as f32 * 0.5 - 1.0;
        triangles.extend(quad(Vec3::new(0.0, s, 0.0), Vec3::X, Vec3::Y * 0.5));
        triangles.extend(quad(Vec3::new(0.0, s, 0.0), Vec3::Y * 0.5, Vec3::Z));
        triangles.extend(quad(
            Vec3::new(k as f32 * 0.25, 1.0, 0.0),
            Vec3::X * 0.25,
            Vec3::Z,
        ));
    }
    let bvh = Bvh::build(&triangles);
    let mut receivers = Vec::new();
    for z in [1e-3f32, 0.05, 0.3, 0.9] {
        for y in [-0.5f32, 0.0, 0.5, 0.999] {
            receivers.push(Receiver {
                position: Vec3::new(0.0, y, z),
                normal: Vec3::X,
                albedo: Vec3::ONE,
            });
        }
        for x in [1e-3f32, 0.5] {
            receivers.push(Receiver {
                position: Vec3::new(x, 1.0, z),
                normal: Vec3::NEG_Y,
                albedo: Vec3::ONE,
            });
        }
    }
    let gbuffer = gbuffer_of(&receivers, 0);
    let whole = params(Sampler::Whole, 0, 0.0);
    let plain = Gatherer::new(&rsm, &light, &whole).expect("valid");
    let image: Image4 = plain.image(&gbuffer).expect("valid");
    assert!(image.data.iter().all(|texel| texel[0] > 0.0));
    let visible = plain.clone().with_visibility(&bvh);
    assert_eq!(visible.image(&gbuffer).expect("valid"), image);
    // The same walls do block once a segment passes through one: a receiver behind the wall
    // x = 0 (outside the box, facing it) sees nothing.
    let outside = Receiver {
        position: Vec3::new(-0.2, 0.0, 0.3),
        normal: Vec3::X,
        albedo: Vec3::ONE,
    };
    assert!(irradiance(&plain, &outside) > 0.0);
    assert_eq!(irradiance(&visible, &outside), 0.0);
}
