//! Hard meshes through the loader and the GPU: zero-area triangles, missing, zero-length,
//! non-unit and cancelling normals, duplicate vertices, single-sided quads seen from behind, an
//! empty mesh, and non-finite positions (rejected with an error naming the file and the vertex).
//!
//! A broken mesh that the loader repairs must render the very image of the clean mesh it
//! repairs to; every frame is checked for NaN/Inf and against the bounds of `hard_common`.

use crate::hard_common::*;
use bounce_scene::glam::Vec3;
use bounce_scene::{Camera, Scene};

const SIZE: (u32, u32) = (64, 48);
const SETS: &[&str] = &["rsm.sampler=full", "rsm.size=64", "rsm.radius=12"];

/// How each face of the test mesh writes its normals.
#[derive(Clone, Copy, PartialEq)]
enum Normals {
    /// `vn` of unit length.
    Unit,
    /// No `vn` at all: the loader generates them.
    Missing,
    /// Face i gets `vn` of length 0, 5, 1e-20 or 1e20 in turn (0 is repaired, the rest normalised).
    Broken,
}

/// A 4 x 4 floor and a unit cube on it, every face with its own four vertices (so generated
/// normals are the face normals), wound counter-clockwise seen from the side its normal faces.
fn floor_and_cube(normals: Normals, extra: &str) -> String {
    let faces: [([[f32; 3]; 4], [f32; 3]); 7] = [
        (
            [[-2., 0., -2.], [-2., 0., 2.], [2., 0., 2.], [2., 0., -2.]],
            [0., 1., 0.],
        ),
        (
            [
                [-0.5, 1., -0.5],
                [-0.5, 1., 0.5],
                [0.5, 1., 0.5],
                [0.5, 1., -0.5],
            ],
            [0., 1., 0.],
        ),
        (
            [
                [-0.5, 0., -0.5],
                [-0.5, 1., -0.5],
                [0.5, 1., -0.5],
                [0.5, 0., -0.5],
            ],
            [0., 0., -1.],
        ),
        (
            [
                [-0.5, 0., 0.5],
                [0.5, 0., 0.5],
                [0.5, 1., 0.5],
                [-0.5, 1., 0.5],
            ],
            [0., 0., 1.],
        ),
        (
            [
                [-0.5, 0., -0.5],
                [-0.5, 0., 0.5],
                [-0.5, 1., 0.5],
                [-0.5, 1., -0.5],
            ],
            [-1., 0., 0.],
        ),
        (
            [
                [0.5, 0., -0.5],
                [0.5, 1., -0.5],
                [0.5, 1., 0.5],
                [0.5, 0., 0.5],
            ],
            [1., 0., 0.],
        ),
        (
            [
                [-0.5, 0., -0.5],
                [0.5, 0., -0.5],
                [0.5, 0., 0.5],
                [-0.5, 0., 0.5],
            ],
            [0., -1., 0.],
        ),
    ];
    let mut obj = String::new();
    for (i, (corners, n)) in faces.iter().enumerate() {
        let c = corners.map(Vec3::from);
        let winding = (c[1] - c[0]).cross(c[2] - c[0]).normalize();
        assert!(
            winding.dot(Vec3::from(*n)) > 0.99,
            "face {i} is wound against its normal"
        );
        for v in corners {
            obj += &format!("v {} {} {}\n", v[0], v[1], v[2]);
        }
        let scale = match normals {
            Normals::Broken => [0.0, 5.0, 1e-20, 1e20][i % 4],
            _ => 1.0,
        };
        obj += &format!("vn {} {} {}\n", n[0] * scale, n[1] * scale, n[2] * scale);
        let v = 4 * i + 1;
        let vn = i + 1;
        for [a, b, c] in [[v, v + 1, v + 2], [v, v + 2, v + 3]] {
            obj += &match normals {
                Normals::Missing => format!("f {a} {b} {c}\n"),
                _ => format!("f {a}//{vn} {b}//{vn} {c}//{vn}\n"),
            };
        }
    }
    if normals == Normals::Missing {
        obj = obj
            .lines()
            .filter(|l| !l.starts_with("vn"))
            .map(|l| format!("{l}\n"))
            .collect();
    }
    obj + extra
}

fn camera() -> Camera {
    Camera {
        position: Vec3::new(1.6, 2.4, -2.9),
        target: Vec3::new(0.0, 0.3, 0.0),
        up: Vec3::Y,
        fov_y_degrees: 60.0,
    }
}

fn scene(case: &str, text: &str) -> Scene {
    with_camera(obj_scene(case, text), camera())
}

/// Renders and checks the universal bounds and the CPU reference.
fn checked(scene: Scene, case: &str) -> Frame {
    let s = session(scene);
    let frame = render(&s, case, SIZE, SETS);
    frame.assert_finite();
    frame.assert_direct_bounded();
    frame.assert_indirect_bounded();
    frame.assert_matches_reference(&frame.gather_params());
    frame
}

/// `a` renders the image of `b`: the same coverage, and direct, indirect and final within a
/// relative RMSE of `tolerance`.
fn assert_same_image(a: &Frame, b: &Frame, tolerance: f64) {
    let mask: Vec<bool> = (0..a.pixels()).map(|i| a.is_geometry(i)).collect();
    let coverage: Vec<bool> = (0..b.pixels()).map(|i| b.is_geometry(i)).collect();
    assert_eq!(
        mask, coverage,
        "{} and {} cover other pixels",
        a.case, b.case
    );
    for name in ["gbuffer.normal", "direct", "indirect", "hdr"] {
        let error = bounce_reference::relative_rmse(&a.image4(name), &b.image4(name), &mask)
            .expect("same sizes");
        assert!(
            error <= tolerance,
            "{} vs {}: `{name}` relative RMSE {error:e}",
            a.case,
            b.case
        );
    }
}

fn clean() -> Frame {
    let frame = checked(scene("clean", &floor_and_cube(Normals::Unit, "")), "clean");
    assert!(frame.geometry_count() > 1000 && frame.mean("indirect") > 0.0);
    let (lit, _) = frame.assert_direct_bounded();
    assert!(lit > 500, "{lit} pixels fully lit");
    frame
}

fn mesh_zero_area_triangles() {
    // Collinear corners, a repeated corner and a sliver thinner than f32 can orient, all inside
    // the bounds: the loader drops them, and the frame is the clean one bit for bit.
    let extra = "v -1 0 -1\nv 0 0 0\nv 1 0 1\nv 0.3 0.2 0.1\nv 0.3 0.2 0.10000001\nv 1.3 0.2 0.1\n\
                 f -6 -5 -4\nf -3 -3 -2\nf -3 -2 -1\n";
    let text = floor_and_cube(Normals::Unit, extra);
    let broken = scene("zero_area", &text);
    assert_eq!(broken.stats.degenerate_skipped, 3, "{:?}", broken.stats);
    let reference = clean();
    let frame = checked(broken, "mesh_zero_area_triangles");
    assert_same_image(&frame, &reference, 0.0);
}

fn mesh_missing_normals() {
    let missing = scene("missing_normals", &floor_and_cube(Normals::Missing, ""));
    assert!(missing.stats.normals_generated);
    let reference = clean();
    let frame = checked(missing, "mesh_missing_normals");
    assert_same_image(&frame, &reference, 0.0);
}

fn mesh_zero_length_and_non_unit_normals() {
    let broken = scene("broken_normals", &floor_and_cube(Normals::Broken, ""));
    // Faces 0 and 4 have zero-length normals (8 vertices), faces 1, 2, 3, 5, 6 non-unit ones.
    assert_eq!(broken.stats.normals_repaired, 8, "{:?}", broken.stats);
    assert_eq!(broken.stats.normals_normalised, 20, "{:?}", broken.stats);
    let reference = clean();
    let frame = checked(broken, "mesh_zero_length_and_non_unit_normals");
    assert_same_image(&frame, &reference, 0.0);
}

/// A mesh built in code (no loader to repair it) with zero, NaN, infinite and huge vertex normals:
/// the G-buffer and RSM passes fall back to the triangle's geometric normal, which for these flat
/// faces is the clean normal up to the rounding of screen-space derivatives (1e-4).
fn mesh_unrepaired_zero_and_nan_normals_in_code() {
    let mut broken = scene("in_code", &floor_and_cube(Normals::Unit, ""));
    for (i, n) in broken.meshes[0].mesh.normals.iter_mut().enumerate() {
        *n = [
            [0.0; 3],
            [f32::NAN; 3],
            [f32::INFINITY, 0.0, 0.0],
            [0.0, 3e30, 0.0],
        ][i % 4];
    }
    broken.place_at(0.0).expect("places");
    assert!(
        broken.mesh.normals.iter().any(|n| n[0].is_nan()),
        "the GPU draws the broken normals"
    );
    let reference = clean();
    let frame = checked(broken, "mesh_unrepaired_normals_in_code");
    assert_same_image(&frame, &reference, 1e-4);
}

/// Opposite normals at the corners of one quad interpolate through zero along its middle.
fn mesh_normals_cancelling_across_a_face() {
    let text = "v -1 0 -1\nv -1 0 1\nv 1 0 1\nv 1 0 -1\nvn 0 1 0\nvn 0 -1 0\n\
                f 1//1 2//1 3//2\nf 1//1 3//2 4//2\n";
    let camera = Camera {
        position: Vec3::new(0.0, 3.0, 0.0),
        target: Vec3::ZERO,
        up: Vec3::Z,
        fov_y_degrees: 50.0,
    };
    let cancelling = with_camera(obj_scene("cancelling", text), camera);
    // Odd sizes put pixel centres on the quad's middle line, where the normal is exactly 0.
    let s = session(cancelling);
    for size in [(63, 47), (64, 48)] {
        let frame = render(&s, "mesh_normals_cancelling", size, SETS);
        frame.assert_finite();
        frame.assert_direct_bounded();
        frame.assert_indirect_bounded();
        frame.assert_matches_reference(&frame.gather_params());
        let normal = frame.image("gbuffer.normal");
        for i in 0..frame.pixels() {
            if frame.is_geometry(i) {
                let n = Vec3::from_slice(&normal.data[i][..3]);
                assert!(
                    (n.length() - 1.0).abs() < 2e-3,
                    "{size:?}: pixel {i} has normal {n}"
                );
            }
        }
    }
}

fn mesh_duplicate_vertices_and_faces() {
    // Every vertex of the clean mesh written twice (the faces use the second copies) and every
    // face drawn twice: coincident duplicates lose the depth test to the first and change nothing.
    let clean_text = floor_and_cube(Normals::Unit, "");
    let vertices: Vec<&str> = clean_text.lines().filter(|l| l.starts_with("v ")).collect();
    let count = vertices.len();
    let mut text: String = vertices.iter().map(|l| format!("{l}\n")).collect();
    for line in clean_text.lines() {
        if line.starts_with("f ") {
            let shifted: Vec<String> = line
                .split_whitespace()
                .skip(1)
                .map(|corner| {
                    let (v, rest) = corner.split_once("//").expect("v//vn");
                    format!("{}//{rest}", v.parse::<usize>().expect("index") + count)
                })
                .collect();
            let face = format!("f {}\n", shifted.join(" "));
            text += &face;
            text += &face;
        } else {
            text += line;
            text.push('\n');
        }
    }
    let duplicated = scene("duplicates", &text);
    assert_eq!(duplicated.mesh.triangle_count(), 28);
    let reference = clean();
    let frame = checked(duplicated, "mesh_duplicate_vertices_and_faces");
    assert_same_image(&frame, &reference, 0.0);
}

/// A single-sided quad (winding and normal towards +z) seen from -z, lit from the camera's side:
/// two-sided shading lights the side in view at exactly rho/pi E_L; lit from +z, the side in
/// view is dark and the RSM holds the lit side's normal.
fn mesh_single_sided_quad_seen_from_behind() {
    let text =
        "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n";
    let camera = Camera {
        position: Vec3::new(0.0, 0.0, -4.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_degrees: 40.0,
    };
    let quad = with_camera(obj_scene("single_sided", text), camera);
    for (travel, lit_in_view) in [(Vec3::Z, true), (Vec3::NEG_Z, false)] {
        let case = format!("mesh_single_sided_quad_light_{travel}");
        let frame = checked(with_light(quad.clone(), travel, Vec3::ONE), &case);
        let normal = frame.image("gbuffer.normal");
        let direct = frame.image("direct");
        let (lit, facing) = frame.assert_direct_bounded();
        assert!(frame.geometry_count() > 400, "{case}");
        for i in (0..frame.pixels()).filter(|&i| frame.is_geometry(i)) {
            assert!(
                normal.data[i][2] < -0.999,
                "{case}: the normal faces the viewer"
            );
            assert_eq!(
                direct.data[i][..3] != [0.0; 3],
                lit_in_view,
                "{case}: pixel {i}"
            );
        }
        if lit_in_view {
            assert_eq!(lit, facing, "{case}: the quad is fully lit");
        }
        let rsm = frame.image("rsm.sun.normal");
        let position = frame.image("rsm.sun.position");
        for (n, p) in rsm.data.iter().zip(&position.data) {
            if p[3] > 0.5 {
                assert!(
                    Vec3::from_slice(&n[..3]).dot(-travel) > 0.999,
                    "{case}: an RSM normal faces away from the light"
                );
            }
        }
    }
}

/// No triangles (only vertices, or only degenerate triangles): no bounds, no light view, and a
/// frame of background.
fn mesh_empty_renders_background() {
    for (case, text) in [
        ("mesh_empty", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"),
        (
            "mesh_only_degenerate",
            "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n",
        ),
    ] {
        let empty = obj_scene(case, text);
        assert_eq!(empty.mesh.triangle_count(), 0);
        assert!(empty.bounds.is_none());
        let s = session(empty);
        let frame = render(&s, case, SIZE, SETS);
        frame.assert_finite();
        assert!(frame.inputs.lights.is_empty());
        assert_eq!(frame.geometry_count(), 0);
        for name in ["direct", "indirect", "hdr"] {
            assert!(
                frame.image(name).data.iter().all(|p| *p == [0.0; 4]),
                "{case}: `{name}` is not background"
            );
        }
        let output = frame.image("output");
        assert!(
            output.data.iter().all(|p| *p == [0.0, 0.0, 0.0, 1.0]),
            "{case}: the output is not the background colour"
        );
    }
}

fn mesh_nan_or_inf_position_rejected() {
    for (case, bad) in [
        ("nan", "v 0 nan 0"),
        ("inf", "v inf 0 0"),
        ("neg_inf", "v 0 0 -inf"),
        ("overflow", "v 1e39 0 0"),
    ] {
        let dir = scratch(&format!("bad_position_{case}"));
        let obj = dir.join(format!("{case}.obj"));
        std::fs::write(
            &obj,
            format!("v 0 0 0\nv 1 0 0\n{bad}\nv 0 1 0\nf 1 2 4\nf 1 3 4\n"),
        )
        .expect("write");
        let message = Scene::load(&obj)
            .expect_err("a non-finite position is rejected")
            .to_string();
        assert!(
            message.contains(&format!("{case}.obj")) && message.contains("vertex 3"),
            "{case}: {message}"
        );
        assert!(message.contains("non-finite"), "{case}: {message}");
        // Through a scene file, the error names the OBJ.
        let ron = dir.join("scene.ron");
        std::fs::write(&ron, format!("Scene(mesh: \"{case}.obj\")")).expect("write");
        let message = Scene::load(&ron).expect_err("rejected").to_string();
        assert!(
            message.contains(&format!("{case}.obj")),
            "{case}: {message}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

tests!(Gpu: [
    mesh_zero_area_triangles,
    mesh_missing_normals,
    mesh_zero_length_and_non_unit_normals,
    mesh_unrepaired_zero_and_nan_normals_in_code,
    mesh_normals_cancelling_across_a_face,
    mesh_duplicate_vertices_and_faces,
    mesh_single_sided_quad_seen_from_behind,
    mesh_empty_renders_background,
    mesh_nan_or_inf_position_rejected,
]);
