//! A glTF's first animation as bounce's object animations: LINEAR channels exactly at any time,
//! STEP holding until just before the next key, CUBICSPLINE and a child moved by its animated
//! parent sampled (within a small error between samples), the whole looping.

mod common;

use bounce_scene::{STEP_SECONDS, Scene};
use common::gltf::{GltfFixture, TRIANGLE};
use common::temp_dir;
use glam::{Mat4, Quat, Vec3};
use serde_json::json;

/// A parent translated LINEARly from 0 to (10, 0, 0) over 2 s and turned by STEP keys, with a
/// child one unit up whose scale follows a CUBICSPLINE.
fn animated() -> Scene {
    let dir = temp_dir("gltf-animation");
    let mut g = GltfFixture::new();
    g.mesh(&TRIANGLE, None, None);
    let child = g.node(
        json!({"mesh": 0, "name": "child", "translation": [0.0, 1.0, 0.0]}),
        false,
    );
    g.node(
        json!({"mesh": 0, "name": "parent", "children": [child]}),
        true,
    );
    let times = g.floats(&[0.0, 2.0], "SCALAR");
    let moves = g.floats(&[0.0, 0.0, 0.0, 10.0, 0.0, 0.0], "VEC3");
    let quarter = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
    let turns = g.floats(
        &[Quat::IDENTITY.to_array(), quarter.to_array()].concat(),
        "VEC4",
    );
    // In-tangent, value, out-tangent per key: from scale 1 to 3 with zero tangents.
    let scales = g.floats(
        &[[0.0; 3], [1.0; 3], [0.0; 3], [0.0; 3], [3.0; 3], [0.0; 3]].concat(),
        "VEC3",
    );
    g.json["animations"] = json!([{
        "channels": [
            {"sampler": 0, "target": {"node": 1, "path": "translation"}},
            {"sampler": 1, "target": {"node": 1, "path": "rotation"}},
            {"sampler": 2, "target": {"node": 0, "path": "scale"}},
        ],
        "samplers": [
            {"input": times, "output": moves, "interpolation": "LINEAR"},
            {"input": times, "output": turns, "interpolation": "STEP"},
            {"input": times, "output": scales, "interpolation": "CUBICSPLINE"},
        ],
    }]);
    Scene::load(&g.write(&dir, "animated.glb")).expect("the animated file loads")
}

/// What the file says the parent's and the child's world matrices are at `t` (in 0..2).
fn expected(t: f32) -> (Mat4, Mat4) {
    let s = t / 2.0;
    let parent = Mat4::from_rotation_translation(
        if t < 2.0 {
            Quat::IDENTITY
        } else {
            Quat::from_rotation_y(std::f32::consts::FRAC_PI_2)
        },
        Vec3::new(10.0 * s, 0.0, 0.0),
    );
    let scale = 1.0 + 2.0 * (3.0 * s * s - 2.0 * s * s * s);
    let child = parent * Mat4::from_translation(Vec3::Y) * Mat4::from_scale(Vec3::splat(scale));
    (parent, child)
}

#[test]
fn node_animations_follow_their_keyframes() {
    let scene = animated();
    assert!(scene.is_animated());
    let names: Vec<&str> = scene.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["parent", "child"]);
    // The LINEAR translation and the STEP rotation of the parent: exact at any time.
    for t in [0.0f32, 0.3, 1.0, 1.7, 1.99] {
        let (parent, child) = expected(t);
        let got = scene.object_transforms_at(t);
        assert!(
            got[0].matrix().abs_diff_eq(parent, 1e-5),
            "parent at {t}: {:?}",
            got[0]
        );
        // The child between samples: within the linear interpolation's error of a cubic
        // sampled 30 times a second.
        assert!(
            got[1].matrix().abs_diff_eq(child, 2e-2),
            "child at {t}: {:?}",
            got[1]
        );
    }
    // STEP: the quarter turn is made in the STEP_SECONDS before the key.
    let before = scene.object_transforms_at(2.0 - 2.0 * STEP_SECONDS)[0].rotation;
    let during = scene.object_transforms_at(2.0 - 0.5 * STEP_SECONDS)[0].rotation;
    assert!(before.abs_diff_eq(Quat::IDENTITY, 1e-4), "{before}");
    let eighth = Quat::from_rotation_y(std::f32::consts::FRAC_PI_4);
    assert!(during.angle_between(eighth) < 0.02, "{during}");
    // The animation loops over its 2 s.
    let a = scene.object_transforms_at(0.5)[0].translation;
    let b = scene.object_transforms_at(4.5)[0].translation;
    assert!(a.abs_diff_eq(b, 1e-4), "{a} {b}");
}
