//! The light views of spot and point lights (spot frustum, point cube) for lights inside, outside
//! and on the bounds: finite, seeing the scene in their cone, independent of the units, and
//! rasterising where the cube lookup reads. (Split from light_kinds.rs.)

use bounce_scene::{Bounds, CubeLightView, PointLight, SpotLight, cube_face_uv};
use glam::{Mat4, Vec2, Vec3};

/// A tiny deterministic generator (splitmix64): the same directions on every run.
struct Rng(u64);

impl Rng {
    fn next_f32(&mut self) -> f32 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Uniform on the unit sphere.
    fn direction(&mut self) -> Vec3 {
        let z = 2.0 * self.next_f32() - 1.0;
        let phi = std::f32::consts::TAU * self.next_f32();
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(r * phi.cos(), z, r * phi.sin())
    }
}

fn spot(position: Vec3, direction: Vec3) -> SpotLight {
    SpotLight {
        name: None,
        position,
        direction,
        intensity: Vec3::ONE,
        outer_angle_degrees: 50.0,
        inner_angle_degrees: 30.0,
        indirect: true,
    }
}

fn bulb(position: Vec3) -> PointLight {
    PointLight {
        name: None,
        position,
        intensity: Vec3::ONE,
        indirect: true,
    }
}

/// Light positions relative to `bounds`: the centre, a corner, the middle of a face, just
/// outside, far outside (a thousand diagonals).
fn positions(bounds: &Bounds) -> Vec<Vec3> {
    let (c, d) = (bounds.center(), bounds.diagonal());
    vec![
        c,
        bounds.min,
        bounds.max,
        Vec3::new(c.x, bounds.max.y, c.z),
        c + Vec3::new(0.0, d, 0.0),
        c - Vec3::new(0.3, 1.0, 0.2) * d,
        c + Vec3::new(1.0, 0.5, -0.7) * 1e3 * d,
    ]
}

fn axis_directions() -> Vec<Vec3> {
    vec![
        Vec3::Y,
        Vec3::NEG_Y,
        Vec3::X,
        Vec3::NEG_X,
        Vec3::Z,
        Vec3::NEG_Z,
        Vec3::new(1e-7, -1.0, 0.0),
        Vec3::new(0.3, -1.0, 0.1),
    ]
}

fn scenes_bounds() -> Vec<Bounds> {
    vec![
        Bounds::new(Vec3::ZERO, Vec3::new(556.0, 548.8, 559.2)),
        Bounds::new(Vec3::splat(-1e-3), Vec3::splat(1e-3)),
        Bounds::new(
            Vec3::new(1e4, 0.0, 1e4),
            Vec3::new(1e4 + 10.0, 0.5, 1e4 + 3.0),
        ),
    ]
}

#[test]
fn spot_views_are_finite_and_see_the_scene_in_their_cone() {
    let mut rng = Rng(7);
    for bounds in scenes_bounds() {
        for position in positions(&bounds) {
            for direction in axis_directions() {
                let light = spot(position, direction);
                let view = light
                    .view(&bounds)
                    .unwrap_or_else(|e| panic!("{position} {direction}: {e}"));
                assert!(view.view_projection.is_finite(), "{position} {direction}");
                assert!(view.near > 0.0 && view.near < view.far, "{view:?}");
                assert!((view.direction.length() - 1.0).abs() < 1e-5);
                // Points of the scene inside the cone and beyond the near plane are inside the
                // frustum, depth 0..1.
                for _ in 0..200 {
                    let p = bounds.min
                        + Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32())
                            * bounds.extent();
                    let to = p - position;
                    let depth = to.dot(view.direction);
                    let cos = to.normalize().dot(view.direction);
                    if depth < view.near * 1.01 || cos < light.cos_outer() + 1e-3 {
                        continue;
                    }
                    let ndc = view.view_projection.project_point3(p);
                    assert!(
                        ndc.x.abs() <= 1.0 + 1e-4 && ndc.y.abs() <= 1.0 + 1e-4,
                        "{position} {direction}: {p} -> {ndc}"
                    );
                    assert!(ndc.z >= -1e-4 && ndc.z <= 1.0 + 1e-4, "{p} -> {ndc}");
                }
            }
        }
    }
}

#[test]
fn the_spot_view_does_not_depend_on_the_units() {
    let bounds = Bounds::new(Vec3::ZERO, Vec3::new(556.0, 548.8, 559.2));
    let light = spot(
        Vec3::new(278.0, 540.0, 280.0),
        Vec3::new(0.3, -1.0, 0.0).normalize(),
    );
    let scaled = SpotLight {
        position: light.position * 1e-3,
        ..light.clone()
    };
    let a = light.view(&bounds).unwrap();
    let b = scaled.view(&bounds.scaled(1e-3)).unwrap();
    for p in [Vec3::new(100.0, 0.0, 100.0), Vec3::new(550.0, 200.0, 300.0)] {
        let (pa, pb) = (
            a.view_projection.project_point3(p),
            b.view_projection.project_point3(p * 1e-3),
        );
        assert!((pa - pb).abs().max_element() < 1e-4, "{pa} {pb}");
    }
}

#[test]
fn point_cubes_are_finite_and_hold_every_corner_in_its_face() {
    for bounds in scenes_bounds() {
        for position in positions(&bounds) {
            let cube = bulb(position)
                .cube(&bounds)
                .unwrap_or_else(|e| panic!("{position}: {e}"));
            assert!(cube.faces.iter().all(Mat4::is_finite), "{position}");
            assert!(cube.near > 0.0 && cube.near < cube.far, "{cube:?}");
            for corner in bounds.corners() {
                let d = corner - position;
                if d.abs().max_element() < cube.near {
                    continue; // the corner the light sits on
                }
                let (face, _) = cube_face_uv(d);
                let ndc = cube.faces[face].project_point3(corner);
                assert!(
                    ndc.z >= -1e-4 && ndc.z <= 1.0 + 1e-4,
                    "{position}: {corner} -> {ndc}"
                );
                // The matrix loses a few ulps of the coordinates (large for a scene far from the
                // origin) over the depth along the axis; the formula from `d` does not.
                let ulps = 8.0 * f32::EPSILON * corner.abs().max_element() / d.abs().max_element();
                assert!(
                    (cube.depth(d) - ndc.z).abs() < 1e-4 + ulps,
                    "the shaders' depth: {position} {corner}: {} vs {} ({cube:?})",
                    cube.depth(d),
                    ndc.z
                );
            }
        }
    }
}

/// Texture coordinates of a point rasterised through `m` in wgpu: NDC y up, texel rows down.
/// `None` for a point behind the face.
fn rasterised(m: &Mat4, p: Vec3) -> Option<(Vec2, f32)> {
    let clip = *m * p.extend(1.0);
    if clip.w <= 0.0 {
        return None;
    }
    let ndc = clip.truncate() / clip.w;
    Some((Vec2::new(0.5 + 0.5 * ndc.x, 0.5 - 0.5 * ndc.y), ndc.z))
}

/// The cube's faces are the layers a `texture_cube` lookup reads: for many random directions the
/// spec's face selection (`cube_face_uv`) and the face matrix that rasterises the point agree on
/// the face and the texture coordinates, and the point is inside that face's frustum only.
#[test]
fn cube_faces_rasterise_where_the_cube_lookup_reads() {
    let bounds = Bounds::new(Vec3::ZERO, Vec3::new(556.0, 548.8, 559.2));
    let light = bulb(Vec3::new(278.0, 480.0, 150.0));
    let cube: CubeLightView = light.cube(&bounds).unwrap();
    let mut rng = Rng(42);
    let mut per_face = [0usize; 6];
    for _ in 0..20_000 {
        let direction = rng.direction();
        // Within the cube's depth range: between 0.1 and 0.4 diagonals from the light.
        let distance = bounds.diagonal() * (0.1 + 0.3 * rng.next_f32());
        let d = direction * distance;
        let x = light.position + d;

        let (face, st) = cube_face_uv(d);
        per_face[face] += 1;
        let (uv, depth) = rasterised(&cube.faces[face], x).expect("in front of its face");
        assert!(
            (uv - st).abs().max_element() < 1e-5,
            "{d}: face {face}, lookup {st}, rasterised {uv}"
        );
        assert!((0.0..=1.0).contains(&depth), "{d}: depth {depth}");

        for (other, m) in cube.faces.iter().enumerate() {
            let inside = rasterised(m, x).is_some_and(|(uv, depth)| {
                uv.cmpgt(Vec2::splat(1e-5)).all()
                    && uv.cmplt(Vec2::splat(1.0 - 1e-5)).all()
                    && (0.0..=1.0).contains(&depth)
            });
            // Directions within 1e-5 of an edge lie on two faces; away from edges, only on one.
            let on_edge = st.min_element() < 1e-5 || st.max_element() > 1.0 - 1e-5;
            if other == face {
                assert!(inside || on_edge, "{d}: not inside its own face {face}");
            } else {
                assert!(!inside, "{d}: inside face {other} as well as {face}");
            }
        }
    }
    // Every face was exercised, about equally (each covers a sixth of the sphere).
    for (face, n) in per_face.iter().enumerate() {
        assert!(*n > 20_000 / 6 * 8 / 10, "face {face}: {n}");
    }
}
