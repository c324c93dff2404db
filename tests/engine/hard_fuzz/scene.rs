//! Fuzzing the scene RON: `SceneFile::parse`, then the whole `Scene::load` with its mesh.

use super::*;

const SCENE_TOKENS: &[&str] = &[
    "(",
    ")",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "//",
    "\n",
    "Scene",
    "mesh",
    "camera",
    "lights",
    "Directional",
    "direction",
    "irradiance",
    "indirect",
    "position",
    "target",
    "up",
    "fov_y_degrees",
    "Some(",
    "None",
    "true",
    "false",
    "(0.0, 0.0, 0.0)",
    "(NaN, 0, 0)",
    "(inf, 1, 1)",
    "(0, -1, 0)",
    "(1e38, 1e38, 1e38)",
    "(1e-45, 0, 0)",
    "1e39",
    "-1",
    "0",
    "180.0",
    "179.999",
    "1e-30",
    "\"\"",
    "\"/\"",
    "\"../cornell_box_open.obj\"",
    "\"nope.obj\"",
    "\"../scenes\"",
    "\"../cornell_box.mtl\"",
    "Directional(direction: (0, 0, 0), irradiance: (1, 1, 1))",
    "camera: (position: (0, 0, 0), target: (0, 0, 0), fov_y_degrees: 40)",
    "camera: (position: (0, 1e38, 0), target: (0, -1e38, 0), fov_y_degrees: 40)",
    "up: (0, 0, 0)",
    "up: (0, 1, 0)",
    "objects",
    "name",
    "transform",
    "translation",
    "rotation_degrees",
    "scale",
    "animation",
    "objects: [(name: \"a\", mesh: \"../cornell_box_open.obj\")]",
    "(name: \"b\", mesh: \"../cornell_box.obj\", transform: (scale: (1e-6, -1, 1e6)))",
    "transform: (translation: (1e12, 0, -1e12), rotation_degrees: (1e38, 0, 0))",
    "animation: Spin(axis: (0, 1e-45, 0), degrees_per_second: 1e38)",
    "animation: Keyframes(loop: true, keys: [(time: 0), (time: 1e-45, scale: 1e-6)])",
    "é",
    "\u{0}",
];

fn check_scene(bytes: &[u8], file: &str) -> Result<(), TestCaseError> {
    let path = scene_dir().join("scenes").join(file);
    let name = path.display().to_string();
    let text = text(bytes);
    // The files an error may name: the scene file, or the mesh it names (whose own errors name
    // it, and its material library or texture along with it).
    let mut culprits = vec![name.clone()];
    match SceneFile::parse(&text, &path) {
        // A scene without `mesh:` (only `objects:`, or neither) names no mesh of its own: its
        // errors name the scene file.
        Ok(parsed) => culprits.extend(
            parsed
                .mesh
                .map(|mesh| path.parent().unwrap().join(mesh).display().to_string()),
        ),
        Err(e) => {
            names_a_file(&e, &[&path], "scene error")?;
        }
    }
    // The whole load: validation of the camera and lights, and the mesh it names.
    std::fs::write(&path, text.as_bytes()).expect("write the scene");
    match Scene::load(&path) {
        Ok(scene) => {
            outcome("scene", "loaded");
            check_loaded_scene(&scene)?
        }
        Err(e) => {
            outcome("scene", "load error");
            let message = e.to_string();
            prop_assert!(
                culprits.iter().any(|c| message.contains(c.as_str())),
                "scene load error naming neither {:?}: {}",
                culprits,
                message
            );
        }
    }
    Ok(())
}

/// What the renderer will do with a loaded scene: matrices, and the light fit, finite or refused.
fn check_loaded_scene(scene: &Scene) -> Result<(), TestCaseError> {
    prop_assert!(scene.camera.validate().is_ok());
    let bounds = scene.bounds.as_ref();
    for aspect in [1.0, 1e-4, 1e4] {
        prop_assert!(scene.camera.view_projection(aspect, bounds).is_finite());
    }
    for light in &scene.lights {
        prop_assert!(light.validate().is_ok());
        // The fuzzed scenes write directional lights only; spot and point views have their own
        // tests in bounce-scene.
        let bounce_scene::Light::Directional(d) = light else {
            continue;
        };
        prop_assert!((d.direction.length() - 1.0).abs() < 1e-5);
        if let Some(b) = bounds
            && let Ok(view) = d.fit(b)
        {
            prop_assert!(view.view_projection.is_finite() && view.extent.is_finite());
        }
    }
    check_mesh(&scene.mesh, scene.bounds.as_ref())
}

proptest! {
    #![proptest_config(config())]

    fn fuzz_scene_arbitrary_bytes(bytes in prop::collection::vec(any::<u8>(), 0..1024)) {
        check_scene(&bytes, "arbitrary.ron")?;
    }

    fn fuzz_scene_mutated(edits in edits(SCENE_TOKENS.len())) {
        check_scene(&apply(&shipped("assets/scenes/cornell_box.ron"), &edits, SCENE_TOKENS), "mutated.ron")?;
    }
}

tests!(Cpu: [
    fuzz_scene_arbitrary_bytes,
    fuzz_scene_mutated,
]);
