//! Objects in scene files: parsing, instancing, the placed (world) mesh, errors at the object's
//! line and column, and animations evaluated through the scene.

mod common;

use std::path::Path;

use bounce_scene::{Camera, Scene, SceneError, Transform, load_obj};
use common::{assets, write_files};
use glam::{Mat3, Quat, Vec3};

/// A unit quad in the x-y plane (two triangles), normals +z as written.
const QUAD: &str =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n";

/// A triangle tilted out of every axis plane, with its geometric normal written per vertex
/// (normalised (1, 1, 1), counter-clockwise seen from that side).
const TILTED: &str =
    "v 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0.57735026 0.57735026 0.57735026\nf 1//1 2//1 3//1\n";

fn scene_in(dir: &Path, ron: &str) -> Result<Scene, SceneError> {
    let path = dir.join("s.ron");
    std::fs::write(&path, ron).expect("write the scene");
    Scene::load(&path)
}

fn error_in(dir: &Path, ron: &str) -> String {
    match scene_in(dir, ron) {
        Ok(_) => panic!("loaded, but should not have: {ron}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn mesh_alone_is_exactly_the_mesh_as_before() {
    // cornell_box.ron names only `mesh:`; the world mesh must be that OBJ's, bit for bit.
    let scene = Scene::load(&assets().join("scenes/cornell_box.ron")).unwrap();
    let obj = load_obj(&assets().join("scenes/../cornell_box_open.obj")).unwrap();
    assert_eq!(scene.mesh, obj.mesh);
    // PartialEq on f32 says -0.0 == 0.0; the bits must match too.
    let bits = |m: &bounce_scene::Mesh| -> Vec<u32> {
        m.positions
            .iter()
            .chain(&m.normals)
            .flatten()
            .map(|c| c.to_bits())
            .collect()
    };
    assert_eq!(bits(&scene.mesh), bits(&obj.mesh));
    assert_eq!(scene.materials, obj.materials);
    assert_eq!(scene.stats, obj.stats);
    assert_eq!(scene.bounds, obj.bounds);
    assert_eq!(scene.meshes.len(), 1);
    assert_eq!(scene.objects.len(), 1);
    assert_eq!(scene.objects[0].name, "mesh");
    assert!(scene.objects[0].transform.is_identity());
    assert!(scene.objects[0].animation.is_none());
}

#[test]
fn a_bare_obj_and_a_scene_without_camera_frame_as_before() {
    let dir = write_files("frame", &[("q.obj", QUAD)]);
    let obj = load_obj(&dir.join("q.obj")).unwrap();
    let scene = scene_in(&dir, r#"Scene(mesh: "q.obj")"#).unwrap();
    assert_eq!(scene.camera, Camera::framing(obj.bounds.as_ref(), 39.3));
    let bare = Scene::load(&dir.join("q.obj")).unwrap();
    assert_eq!(bare.mesh, obj.mesh);
    assert_eq!(bare.camera, scene.camera);
}

#[test]
fn objects_sharing_a_mesh_load_it_once_and_draw_it_each() {
    let dir = write_files("instances", &[("q.obj", QUAD)]);
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let ron = r#"Scene(objects: [
        (name: "a", mesh: "q.obj"),
        (name: "b", mesh: "q.obj", transform: (translation: (2, 0, 0))),
        (name: "c", mesh: "sub/../q.obj", transform: (translation: (4, 0, 0))),
    ])"#;
    let scene = scene_in(&dir, ron).unwrap();
    assert_eq!(scene.meshes.len(), 1, "one file, loaded once");
    assert_eq!(scene.objects.len(), 3);
    assert!(scene.objects.iter().all(|o| o.mesh == 0));
    assert_eq!(scene.mesh.triangle_count(), 6);
    assert_eq!(scene.stats.triangles, 6);
    assert_eq!(
        scene.mesh.draws.len(),
        3,
        "one draw per object and material"
    );
    assert_eq!(scene.materials.len(), 1, "the materials of one file, once");
    let bounds = scene.bounds.unwrap();
    assert_eq!(bounds.min, Vec3::ZERO);
    assert_eq!(bounds.max, Vec3::new(5.0, 1.0, 0.0));
    // Without a camera, the framing is of the placed objects, not of the mesh file.
    assert_eq!(scene.camera, Camera::framing(Some(&bounds), 39.3));
    assert_eq!(
        scene.object("b").unwrap().transform.translation,
        Vec3::X * 2.0
    );
}

#[test]
fn mesh_and_objects_together_keep_each_meshs_materials() {
    let scene = Scene::load(&assets().join("scenes/cornell_box_bunny.ron")).unwrap();
    assert_eq!(scene.meshes.len(), 2);
    let names: Vec<&str> = scene.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["box", "bunny"]);
    let bunny_mesh = &scene.meshes[1];
    let box_materials = scene.meshes[0].material_count;
    assert_eq!(bunny_mesh.first_material, box_materials);
    // The bunny has no material library: its draws use the default material, after the box's.
    let bunny_draws = &scene.mesh.draws[scene.meshes[0].mesh.draws.len()..];
    assert!(!bunny_draws.is_empty());
    for draw in bunny_draws {
        assert!(draw.material >= box_materials, "{draw:?}");
    }
    assert_eq!(
        scene.mesh.triangle_count(),
        scene.meshes[0].mesh.triangle_count() + bunny_mesh.mesh.triangle_count()
    );
}

#[test]
fn the_bunny_stands_on_the_floor_clear_of_the_blocks() {
    let scene = Scene::load(&assets().join("scenes/cornell_box_bunny.ron")).unwrap();
    let box_triangles = scene.meshes[0].mesh.indices.len();
    let bunny: Vec<Vec3> = scene.mesh.indices[box_triangles..]
        .iter()
        .map(|&i| Vec3::from(scene.mesh.positions[i as usize]))
        .collect();
    let min = bunny.iter().fold(Vec3::INFINITY, |a, &p| a.min(p));
    let max = bunny.iter().fold(Vec3::NEG_INFINITY, |a, &p| a.max(p));
    assert!(min.y.abs() < 1.0, "feet on the floor: {min}");
    assert!((140.0..170.0).contains(&(max.y - min.y)), "{min} {max}");
    // The box's walls are at x = 0 and about 550; the short block's bounds end at x = 290, the
    // tall block's begin at z = 247.
    assert!(min.x > 290.0 && max.x < 548.0, "{min} {max}");
    assert!(min.z > 0.0 && max.z < 247.0, "{min} {max}");
    // The scene's bounds are the box's: the bunny is inside it.
    let (world, walls) = (scene.bounds.unwrap(), scene.meshes[0].bounds.unwrap());
    assert!(
        world.min.abs_diff_eq(walls.min, 0.01) && world.max == walls.max,
        "{world:?}"
    );
}

#[test]
fn positions_follow_the_model_matrix_and_normals_stay_perpendicular() {
    let dir = write_files("normals", &[("t.obj", TILTED)]);
    for scale in ["(3.0, 0.5, 1.0)", "(-2.0, 1.0, 4.0)", "0.25"] {
        let ron = format!(
            r#"Scene(objects: [(name: "t", mesh: "t.obj", transform: (
                translation: (10, -5, 2), rotation_degrees: (30, -45, 70), scale: {scale}))])"#
        );
        let scene = scene_in(&dir, &ron).unwrap();
        let source = &scene.meshes[0].mesh;
        let model = scene.objects[0].transform.matrix();
        for (world, local) in scene.mesh.positions.iter().zip(&source.positions) {
            let expected = model.transform_point3(Vec3::from(*local));
            assert!(Vec3::from(*world).abs_diff_eq(expected, 1e-5), "{scale}");
        }
        let [a, b, c] =
            [0, 1, 2].map(|k| Vec3::from(scene.mesh.positions[scene.mesh.indices[k] as usize]));
        let geometric = (b - a).cross(c - a).normalize();
        for n in &scene.mesh.normals {
            let n = Vec3::from(*n);
            assert!((n.length() - 1.0).abs() < 1e-5, "renormalised: {n}");
            for edge in [b - a, c - b, a - c] {
                assert!(
                    n.dot(edge.normalize()).abs() < 1e-5,
                    "{scale}: {n} . {edge}"
                );
            }
            // And on the front side: a mirror reverses the winding with the normals.
            assert!(n.dot(geometric) > 0.999, "{scale}: {n} vs {geometric}");
        }
    }
}

#[test]
fn scale_forms_and_defaults() {
    let dir = write_files("forms", &[("q.obj", QUAD)]);
    let ron = r#"Scene(objects: [
        (name: "u", mesh: "q.obj", transform: (scale: 2)),
        (name: "p", mesh: "q.obj", transform: (scale: (1, 2, 3))),
        (name: "r", mesh: "q.obj", transform: (rotation_degrees: (0, 90, 0))),
        (name: "none", mesh: "q.obj", transform: ()),
    ])"#;
    let scene = scene_in(&dir, ron).unwrap();
    let t = |name: &str| scene.object(name).unwrap().transform;
    assert_eq!(t("u").scale, Vec3::splat(2.0));
    assert_eq!(t("p").scale, Vec3::new(1.0, 2.0, 3.0));
    assert!(
        t("r")
            .rotation
            .abs_diff_eq(Quat::from_rotation_y(90f32.to_radians()), 1e-6)
    );
    assert_eq!(t("none"), Transform::IDENTITY);
    let m = Mat3::from_quat(t("r").rotation);
    assert!((m * Vec3::Z).abs_diff_eq(Vec3::X, 1e-6));
}

/// Each bad object: the message names the file, the object's line and column, its index and
/// name, and what is wrong.
#[test]
fn bad_objects_are_errors_at_their_line_and_column() {
    let dir = write_files("errors", &[("q.obj", QUAD)]);
    let file = dir.join("s.ron").display().to_string();
    let cases: &[(&str, &str)] = &[
        (r#"transform: (scale: 0.0)"#, "scale x is zero"),
        (r#"transform: (scale: (1, -0.0, 1))"#, "scale y is zero"),
        (
            r#"transform: (scale: (1, 1, NaN))"#,
            "scale z = NaN is not finite",
        ),
        (r#"transform: (translation: (inf, 0, 0))"#, "translation"),
        (
            r#"transform: (rotation_degrees: (0, -inf, 0))"#,
            "rotation_degrees",
        ),
        (r#"transform: (translation: (1e39, 0, 0))"#, "not finite"),
        (
            r#"animation: Spin(axis: (0, 0, 0), degrees_per_second: 1)"#,
            "axis",
        ),
        (
            r#"animation: Spin(axis: (0, 1, 0), degrees_per_second: inf)"#,
            "degrees_per_second",
        ),
        (
            r#"animation: Path(points: [(0, 0, 0)], seconds_per_loop: 1)"#,
            "two points",
        ),
        (
            r#"animation: Path(points: [(0, 0, 0), (1, 0, 0)], seconds_per_loop: 0)"#,
            "seconds_per_loop",
        ),
        (r#"animation: Keyframes(keys: [])"#, "at least one key"),
        (
            r#"animation: Keyframes(keys: [(time: 1), (time: 1)])"#,
            "keys[1]: time 1 is not after",
        ),
        (
            r#"animation: Keyframes(keys: [(time: 0, scale: -1)])"#,
            "must be positive",
        ),
    ];
    for (field, expected) in cases {
        let ron = format!(
            "Scene(\n    mesh: \"q.obj\",\n    objects: [\n        (name: \"ok\", mesh: \"q.obj\"),\n        (name: \"bad\", mesh: \"q.obj\", {field}),\n    ],\n)"
        );
        let message = error_in(&dir, &ron);
        let prefix = format!("{file}:5:9: objects[1] (\"bad\"): ");
        assert!(message.starts_with(&prefix), "{field}: {message}");
        assert!(message.contains(expected), "{field}: {message}");
    }
}

#[test]
fn names_and_meshes_are_checked_at_the_object() {
    let dir = write_files("names", &[("q.obj", QUAD)]);
    let file = dir.join("s.ron").display().to_string();
    let duplicate = "Scene(objects: [\n  (name: \"a\", mesh: \"q.obj\"),\n  (name: \"a\", mesh: \"q.obj\"),\n])";
    let message = error_in(&dir, duplicate);
    assert!(
        message.starts_with(&format!("{file}:3:3: objects[1] (\"a\"): ")),
        "{message}"
    );
    assert!(
        message.contains("objects[0] at 2:3") && message.contains("unique"),
        "{message}"
    );

    // The object a `mesh:` becomes is named `mesh`.
    let taken = "Scene(mesh: \"q.obj\", objects: [(name: \"mesh\", mesh: \"q.obj\")])";
    let message = error_in(&dir, taken);
    assert!(
        message.starts_with(&format!("{file}:1:32: objects[0] (\"mesh\")")),
        "{message}"
    );
    assert!(message.contains("`mesh:`"), "{message}");

    let bad_name = "Scene(objects: [(name: \"a b\", mesh: \"q.obj\")])";
    let message = error_in(&dir, bad_name);
    assert!(
        message.starts_with(&format!("{file}:1:17: ")) && message.contains("A-Z"),
        "{message}"
    );

    let missing = "Scene(objects: [\n  (name: \"a\", mesh: \"q.obj\"),\n  /* ( */ (name: \"b\", mesh: \"nope.obj\"),\n])";
    let message = error_in(&dir, missing);
    assert!(
        message.starts_with(&format!(
            "{file}:3:11: objects[1] (\"b\"): cannot load its mesh: "
        )),
        "{message}"
    );
    assert!(message.contains("nope.obj"), "{message}");
}

#[test]
fn a_scene_needs_a_mesh_or_objects() {
    let dir = write_files("neither", &[("q.obj", QUAD)]);
    for ron in ["Scene()", "Scene(objects: [])", "Scene(lights: [])"] {
        let message = error_in(&dir, ron);
        let file = dir.join("s.ron").display().to_string();
        assert!(
            message.starts_with(&format!("{file}: the scene has no geometry")),
            "{ron}: {message}"
        );
    }
    // An unknown field in an object is RON's own error, with its position.
    let message = error_in(
        &dir,
        "Scene(objects: [(name: \"a\", mesh: \"q.obj\", scael: 2)])",
    );
    assert!(
        message.contains("scael") && message.contains(":1:"),
        "{message}"
    );
}

#[test]
fn animations_move_objects_through_the_scene() {
    let dir = write_files("animated", &[("q.obj", QUAD)]);
    let ron = r#"Scene(objects: [
        (name: "still", mesh: "q.obj"),
        (name: "spin", mesh: "q.obj", transform: (translation: (5, 0, 0)),
         animation: Spin(axis: (0, 2, 0), degrees_per_second: 90)),
        (name: "path", mesh: "q.obj",
         animation: Path(points: [(0, 0, 0), (10, 0, 0)], seconds_per_loop: 2)),
        (name: "keys", mesh: "q.obj", animation: Keyframes(loop: true, keys: [
            (time: 0, translation: (0, 0, 0)),
            (time: 1, translation: (0, 4, 0), rotation_degrees: (0, 0, 90), scale: 2),
            (time: 2),
        ])),
    ])"#;
    let scene = scene_in(&dir, ron).unwrap();
    let at = |t: f32| scene.object_transforms_at(t);
    assert_eq!(at(0.0)[0], Transform::IDENTITY);
    assert_eq!(at(123.0)[0], Transform::IDENTITY, "no animation: still");
    // Spin: a quarter turn a second about the object's own origin, which stays put.
    let spin = at(1.0)[1];
    assert_eq!(spin.translation, Vec3::new(5.0, 0.0, 0.0));
    assert!(
        spin.rotation
            .abs_diff_eq(Quat::from_rotation_y(90f32.to_radians()), 1e-6)
    );
    assert!(
        at(4.5)[1].rotation.dot(at(0.5)[1].rotation).abs() > 1.0 - 1e-6,
        "4 s period"
    );
    // Path: there and back (a closed loop, 20 long) in 2 s.
    assert!(
        at(0.5)[2]
            .translation
            .abs_diff_eq(Vec3::new(5.0, 0.0, 0.0), 1e-4)
    );
    assert!(
        at(1.0)[2]
            .translation
            .abs_diff_eq(Vec3::new(10.0, 0.0, 0.0), 1e-4)
    );
    assert!(at(2.0)[2].translation.abs_diff_eq(Vec3::ZERO, 1e-4));
    // Keyframes: endpoints, the middle, the loop.
    assert_eq!(at(1.0)[3].translation, Vec3::new(0.0, 4.0, 0.0));
    assert_eq!(at(1.0)[3].scale, Vec3::splat(2.0));
    assert!(
        at(0.5)[3]
            .translation
            .abs_diff_eq(Vec3::new(0.0, 2.0, 0.0), 1e-5)
    );
    assert!(at(2.0)[3].translation.abs_diff_eq(Vec3::ZERO, 1e-6));
    assert!(
        at(7.0)[3]
            .translation
            .abs_diff_eq(Vec3::new(0.0, 4.0, 0.0), 1e-4)
    );

    // The world mesh at a time is the objects placed there; at 0 it is the loaded one.
    assert_eq!(scene.world_geometry_at(0.0).unwrap().mesh, scene.mesh);
    let later = scene.world_geometry_at(0.5).unwrap();
    assert_ne!(later.mesh, scene.mesh);
    assert_eq!(later.mesh.triangle_count(), scene.mesh.triangle_count());
    assert_eq!(
        later.bounds.unwrap().max.x,
        6.0,
        "the path object at x = 5..6"
    );
    // Deterministic.
    assert_eq!(scene.world_geometry_at(0.5).unwrap().mesh, later.mesh);
}

#[test]
fn the_cubes_scene_places_one_mesh_24_times() {
    let scene = Scene::load(&assets().join("scenes/cornell_box_cubes.ron")).unwrap();
    assert_eq!(scene.meshes.len(), 2, "the box and one cube file");
    assert_eq!(scene.objects.len(), 25);
    let cube = &scene.meshes[1].mesh;
    assert_eq!(cube.triangle_count(), 12);
    assert_eq!(
        scene.mesh.triangle_count(),
        scene.meshes[0].mesh.triangle_count() + 24 * 12
    );
    assert!(scene.objects[1..].iter().all(|o| o.mesh == 1));
    // Every cube hangs inside the box, above the blocks (the tall one is 330 mm).
    let box_bounds = scene.meshes[0].bounds.unwrap();
    let placed = scene.world_geometry_at(0.0).unwrap();
    let cubes = &placed.mesh.positions[scene.meshes[0].mesh.vertex_count()..];
    for p in cubes {
        let p = Vec3::from(*p);
        assert!(p.y > 340.0 && p.y < box_bounds.max.y, "{p}");
        assert!(p.x > box_bounds.min.x && p.x < box_bounds.max.x, "{p}");
        assert!(p.z > box_bounds.min.z && p.z < box_bounds.max.z, "{p}");
    }
}

#[test]
fn a_scene_built_in_code_is_its_mesh_as_one_object() {
    let dir = write_files("code", &[("q.obj", QUAD)]);
    let obj = load_obj(&dir.join("q.obj")).unwrap();
    let camera = Camera::framing(obj.bounds.as_ref(), 40.0);
    let scene = Scene::from_mesh(
        dir.join("code"),
        obj.mesh.clone(),
        obj.materials.clone(),
        camera,
        Vec::new(),
    )
    .unwrap();
    assert_eq!(scene.mesh, obj.mesh);
    assert_eq!(scene.bounds, obj.bounds);
    assert_eq!(scene.camera, camera);
    assert_eq!(scene.objects.len(), 1);
    assert_eq!(scene.stats.triangles, 2);
}
