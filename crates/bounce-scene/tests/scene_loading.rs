//! `Scene::load`: dispatch on the extension, scene files, bare OBJs, errors, features.

mod common;

use std::path::Path;

use bounce_scene::{Light, Scene, SceneError};
use common::write_files;
use glam::Vec3;

const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

#[test]
fn bare_obj_is_framed_and_gets_the_default_light() {
    let dir = write_files("bare", &[("t.obj", TRIANGLE)]);
    let scene = Scene::load(&dir.join("t.obj")).unwrap();
    assert!(scene.camera.validate().is_ok());
    assert_eq!(scene.camera.target, scene.bounds.unwrap().center());
    assert_eq!(scene.lights.len(), 1);
    let Light::Directional(light) = &scene.lights[0] else {
        panic!("{:?}", scene.lights[0]);
    };
    assert!(light.direction.y < -0.9, "mostly down: {}", light.direction);
    assert!((light.direction.length() - 1.0).abs() < 1e-6);
    assert_eq!(light.irradiance, Vec3::ONE);
    assert_eq!(scene.features(), ["directional_light"]);
    assert_eq!(
        scene.lights[0].name(),
        "sun",
        "the default light is named like the shipped scenes' one"
    );
    assert_eq!(scene.source, dir.join("t.obj"));
}

#[test]
fn scene_file_resolves_the_mesh_relative_to_itself() {
    let dir = write_files("relative", &[("t.obj", TRIANGLE)]);
    std::fs::create_dir_all(dir.join("scenes")).unwrap();
    let ron = r#"Scene(
        mesh: "../t.obj",
        camera: (position: (0.0, 0.0, -3.0), target: (0.0, 0.0, 0.0), fov_y_degrees: 45.0),
        lights: [Directional(direction: (0.0, -2.0, 0.0), irradiance: (3.0, 2.0, 1.0), indirect: false)],
    )"#;
    std::fs::write(dir.join("scenes/s.ron"), ron).unwrap();
    let scene = Scene::load(&dir.join("scenes/s.ron")).unwrap();
    assert_eq!(scene.camera.position, Vec3::new(0.0, 0.0, -3.0));
    let Light::Directional(light) = &scene.lights[0] else {
        panic!("{:?}", scene.lights[0]);
    };
    assert_eq!(
        light.direction,
        -Vec3::Y,
        "directions are normalised on load"
    );
    assert!(!light.indirect);
    assert_eq!(scene.stats.triangles, 1);
}

#[test]
fn scene_file_without_camera_or_lights() {
    let dir = write_files(
        "minimal",
        &[("t.obj", TRIANGLE), ("s.ron", "Scene(mesh: \"t.obj\")")],
    );
    let scene = Scene::load(&dir.join("s.ron")).unwrap();
    assert!(scene.lights.is_empty());
    assert!(scene.features().is_empty());
    assert!(scene.camera.validate().is_ok());
}

#[test]
fn wrong_extension_is_an_error_naming_the_file() {
    let err = Scene::load(Path::new("some/where/scene.fbx")).unwrap_err();
    assert!(matches!(err, SceneError::UnsupportedExtension { .. }));
    assert!(
        err.to_string().starts_with("some/where/scene.fbx: "),
        "{err}"
    );
    assert!(Scene::load(Path::new("no_extension")).is_err());
}

#[test]
fn upper_case_extensions_are_accepted() {
    let dir = write_files("upper", &[("T.OBJ", TRIANGLE)]);
    assert!(Scene::load(&dir.join("T.OBJ")).is_ok());
}

#[test]
fn ron_errors_carry_file_line_and_column() {
    let ron = "Scene(\n    mesh: \"t.obj\",\n    lights: [Directional(direction: (0, -1), irradiance: (1, 1, 1))],\n)";
    let dir = write_files("ron-error", &[("t.obj", TRIANGLE), ("s.ron", ron)]);
    let path = dir.join("s.ron");
    let err = Scene::load(&path).unwrap_err();
    let SceneError::SceneSyntax { line, col, .. } = &err else {
        panic!("{err:?}");
    };
    assert_eq!(*line, 3);
    assert!(*col > 1);
    assert!(
        err.to_string()
            .starts_with(&format!("{}:3:", path.display())),
        "{err}"
    );
}

#[test]
fn invalid_camera_or_light_in_a_scene_file_names_the_file() {
    let bad_camera = "Scene(mesh: \"t.obj\", camera: (position: (1, 1, 1), target: (1, 1, 1), fov_y_degrees: 40))";
    let bad_light = "Scene(mesh: \"t.obj\", lights: [Directional(direction: (0, 0, 0), irradiance: (1, 1, 1))])";
    for (name, ron) in [("camera", bad_camera), ("light", bad_light)] {
        let dir = write_files(name, &[("t.obj", TRIANGLE), ("s.ron", ron)]);
        let err = Scene::load(&dir.join("s.ron")).unwrap_err();
        assert!(matches!(err, SceneError::InvalidScene { .. }), "{err:?}");
        assert!(err.to_string().contains("s.ron"), "{err}");
    }
}

#[test]
fn a_missing_mesh_names_the_mesh() {
    let dir = write_files("missing-mesh", &[("s.ron", "Scene(mesh: \"gone.obj\")")]);
    let err = Scene::load(&dir.join("s.ron")).unwrap_err();
    assert!(err.to_string().contains("gone.obj"), "{err}");
}

#[test]
fn textured_materials_are_a_feature() {
    let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl t\nf 1/1 2/2 3/3\n";
    let dir = write_files(
        "textured",
        &[("m.obj", obj), ("m.mtl", "newmtl t\nmap_Kd t.png\n")],
    );
    image::RgbaImage::from_raw(1, 1, vec![255; 4])
        .unwrap()
        .save(dir.join("t.png"))
        .unwrap();
    let scene = Scene::load(&dir.join("m.obj")).unwrap();
    assert_eq!(
        scene.features(),
        ["directional_light", "textured_materials"]
    );
    assert!(scene.has_feature("textured_materials") && !scene.has_feature("spot_light"));
}

/// A light in a scene file may take an object's animation: the shipped turning sun is at rest
/// at time 0, turned about +y at its rate later, and back at rest a full turn on; a spot on a
/// path moves without turning; a bad animation is refused naming the light.
#[test]
fn lights_take_the_animations_objects_take() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut scene = Scene::load(&root.join("assets/scenes/cornell_box_turning_sun.ron")).unwrap();
    assert!(scene.is_animated() && !scene.objects_are_animated());
    let sun = |scene: &Scene| match &scene.lights[0] {
        Light::Directional(d) => d.direction,
        other => panic!("{other:?}"),
    };
    let rest = sun(&scene);
    scene.place_at(1.0).unwrap();
    let turned = glam::Quat::from_rotation_y(30f32.to_radians()) * rest;
    assert!(
        sun(&scene).abs_diff_eq(turned, 1e-5),
        "{} != {turned}",
        sun(&scene)
    );
    scene.place_at(12.0).unwrap();
    assert!(sun(&scene).abs_diff_eq(rest, 1e-5), "a full turn in 12 s");

    let mut hall = Scene::load(&root.join("assets/scenes/long_room_moving_spot.ron")).unwrap();
    let spot = |scene: &Scene| match &scene.lights[0] {
        Light::Spot(s) => (s.position, s.direction),
        other => panic!("{other:?}"),
    };
    let (at_rest, aim) = spot(&hall);
    hall.place_at(2.0).unwrap();
    let (quarter, quarter_aim) = spot(&hall);
    assert!(
        quarter.abs_diff_eq(at_rest + Vec3::new(0.0, 0.0, 750.0), 1e-3),
        "{quarter}"
    );
    assert_eq!(
        quarter_aim, aim,
        "a path carries the spot without turning it"
    );

    let dir = write_files(
        "bad_light_animation",
        &[
            ("t.obj", TRIANGLE),
            (
                "s.ron",
                "Scene(mesh: \"t.obj\", lights: [Directional(direction: (0, -1, 0), \
                 irradiance: (1, 1, 1), animation: Spin(axis: (0, 0, 0), degrees_per_second: 5))])",
            ),
        ],
    );
    let err = Scene::load(&dir.join("s.ron")).unwrap_err().to_string();
    assert!(err.contains("s.ron") && err.contains("lights[0]"), "{err}");
    assert!(err.contains("animation"), "{err}");
}
