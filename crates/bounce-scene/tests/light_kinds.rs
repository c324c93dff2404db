//! Spot and point lights through the whole load: the shipped scenes, names, validation errors and
//! the floor's irradiance; their light views are tested in light_views.rs.

mod common;

use std::path::PathBuf;

use bounce_scene::{Light, LightInstance, LightKind, Scene, SceneError};
use common::{assets, write_files};
use glam::Vec3;

const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

fn shipped_scenes() -> Vec<PathBuf> {
    let mut scenes: Vec<_> = std::fs::read_dir(assets().join("scenes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    scenes.sort();
    scenes
}

fn load(name: &str) -> Scene {
    Scene::load(&assets().join("scenes").join(name)).unwrap()
}

#[test]
fn every_shipped_scene_loads_with_valid_unique_names() {
    let scenes = shipped_scenes();
    for expected in [
        "cornell_box.ron",
        "cornell_box_spot.ron",
        "cornell_box_point.ron",
        "cornell_box_mixed.ron",
        "no_light.ron",
    ] {
        assert!(
            scenes.iter().any(|p| p.ends_with(expected)),
            "{expected} is shipped"
        );
    }
    for path in scenes {
        let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let instances = scene.light_instances();
        assert_eq!(instances.len(), scene.lights.len());
        for (light, instance) in scene.lights.iter().zip(&instances) {
            light.validate().unwrap();
            assert_eq!(
                light.name_option(),
                Some(instance.name.as_str()),
                "assigned"
            );
            assert!(bounce_scene::is_valid_light_name(light.name()));
            assert_eq!(light.kind(), instance.kind);
            // The views the renderer will ask for exist for every shipped light.
            let bounds = scene.bounds.unwrap();
            match light {
                Light::Directional(d) => assert!(d.fit(&bounds).is_ok()),
                Light::Spot(s) => assert!(s.view(&bounds).is_ok()),
                Light::Point(p) => assert!(p.cube(&bounds).is_ok()),
            }
        }
        let mut names: Vec<_> = instances.iter().map(|i| i.name.clone()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), instances.len(), "{}: unique", path.display());
    }
}

#[test]
fn the_mixed_scene_has_one_light_of_each_kind() {
    let scene = load("cornell_box_mixed.ron");
    let instance = |name: &str, kind, indirect| LightInstance {
        name: name.into(),
        kind,
        indirect,
    };
    assert_eq!(
        scene.light_instances(),
        [
            instance("sun", LightKind::Directional, true),
            instance("lamp", LightKind::Spot, true),
            instance("bulb", LightKind::Point, false),
        ]
    );
    assert_eq!(
        scene.features(),
        ["directional_light", "spot_light", "point_light"]
    );
    // The sun is cornell_box.ron's light, name aside.
    let mut sun = scene.lights[0].clone();
    let mut default = load("cornell_box.ron").lights[0].clone();
    sun.set_name(String::new());
    default.set_name(String::new());
    assert_eq!(sun, default);
}

#[test]
fn the_empty_scene_has_no_light_and_no_light_feature() {
    let scene = load("no_light.ron");
    assert!(scene.lights.is_empty());
    assert!(scene.light_instances().is_empty());
    assert!(scene.features().is_empty(), "{:?}", scene.features());
    assert!(scene.bounds.is_some(), "but it has the box");
}

#[test]
fn unnamed_lights_get_their_kind_and_index_within_the_kind() {
    let ron = r#"Scene(mesh: "t.obj", lights: [
        Point(position: (0, 2, 0), intensity: (1, 1, 1)),
        Directional(direction: (0, -1, 0), irradiance: (1, 1, 1)),
        Spot(name: "lamp", position: (0, 2, 0), direction: (0, -1, 0), intensity: (1, 1, 1),
             outer_angle_degrees: 40, inner_angle_degrees: 30),
        Point(position: (1, 2, 0), intensity: (1, 1, 1), indirect: false),
        Spot(position: (0, 2, 0), direction: (0, -1, 0), intensity: (1, 1, 1),
             outer_angle_degrees: 40, inner_angle_degrees: 40),
    ])"#;
    let dir = write_files("names", &[("t.obj", TRIANGLE), ("s.ron", ron)]);
    let scene = Scene::load(&dir.join("s.ron")).unwrap();
    let names: Vec<_> = scene.lights.iter().map(Light::name).collect();
    assert_eq!(names, ["point0", "directional0", "lamp", "point1", "spot1"]);
    let indirect: Vec<_> = scene.lights.iter().map(Light::indirect).collect();
    assert_eq!(indirect, [true, true, true, false, true]);
    // Spot directions are normalised on load, like directional ones.
    let Light::Spot(spot) = &scene.lights[2] else {
        panic!("{:?}", scene.lights[2]);
    };
    assert_eq!(spot.direction, Vec3::NEG_Y);
}

fn load_error(name: &str, ron: &str) -> String {
    let dir = write_files(name, &[("t.obj", TRIANGLE), ("s.ron", ron)]);
    let err = Scene::load(&dir.join("s.ron")).unwrap_err();
    assert!(matches!(err, SceneError::InvalidScene { .. }), "{err:?}");
    let message = err.to_string();
    assert!(message.contains("s.ron"), "names the file: {message}");
    message
}

#[test]
fn duplicate_names_are_rejected_naming_both_lights() {
    let ron = r#"Scene(mesh: "t.obj", lights: [
        Point(name: "bulb", position: (0, 2, 0), intensity: (1, 1, 1)),
        Point(name: "bulb", position: (1, 2, 0), intensity: (1, 1, 1)),
    ])"#;
    let message = load_error("duplicate", ron);
    assert!(
        message.contains("\"bulb\"")
            && message.contains("lights[0]")
            && message.contains("lights[1]"),
        "{message}"
    );
    // A given name that another light gets by default is a duplicate too.
    let ron = r#"Scene(mesh: "t.obj", lights: [
        Point(position: (0, 2, 0), intensity: (1, 1, 1)),
        Spot(name: "point0", position: (0, 2, 0), direction: (0, -1, 0), intensity: (1, 1, 1),
             outer_angle_degrees: 40, inner_angle_degrees: 30),
    ])"#;
    let message = load_error("duplicate-default", ron);
    assert!(message.contains("default name"), "{message}");
}

#[test]
fn names_that_cannot_be_part_of_a_pass_name_are_rejected() {
    for bad in ["my lamp", "lamp.flux", "", "Lampe-1"] {
        let ron = format!(
            r#"Scene(mesh: "t.obj", lights: [Point(name: "{bad}", position: (0, 2, 0), intensity: (1, 1, 1))])"#
        );
        let message = load_error("bad-name", &ron);
        assert!(
            message.contains(&format!("{bad:?}")) && message.contains("lights[0]"),
            "{message}"
        );
        assert!(message.contains("A-Z, a-z, 0-9 and _"), "{message}");
    }
}

#[test]
fn invalid_spot_and_point_values_are_errors_naming_the_light() {
    let spot = |outer: &str, inner: &str, intensity: &str| {
        format!(
            r#"Scene(mesh: "t.obj", lights: [Spot(position: (0, 2, 0), direction: (0, -1, 0),
                intensity: {intensity}, outer_angle_degrees: {outer}, inner_angle_degrees: {inner})])"#
        )
    };
    for (ron, what) in [
        (spot("90", "10", "(1, 1, 1)"), "outer_angle_degrees"),
        (spot("0", "0", "(1, 1, 1)"), "outer_angle_degrees"),
        (spot("40", "41", "(1, 1, 1)"), "inner_angle_degrees"),
        (spot("40", "-1", "(1, 1, 1)"), "inner_angle_degrees"),
        (spot("40", "10", "(1, -1, 1)"), "intensity"),
        (
            r#"Scene(mesh: "t.obj", lights: [Point(position: (0, 2, 0), intensity: (1, 1, -2))])"#
                .to_owned(),
            "intensity",
        ),
        (
            r#"Scene(mesh: "t.obj", lights: [Spot(position: (0, 2, 0), direction: (0, 0, 0),
                intensity: (1, 1, 1), outer_angle_degrees: 40, inner_angle_degrees: 10)])"#
                .to_owned(),
            "direction",
        ),
    ] {
        let message = load_error("bad-value", &ron);
        assert!(
            message.contains(what) && message.contains("lights[0]"),
            "{what}: {message}"
        );
    }
}

/// Samples of a wall: the points `corner + u a + v b` on an n x n grid.
fn grid(corner: Vec3, a: Vec3, b: Vec3, n: usize) -> Vec<Vec3> {
    (0..n * n)
        .map(|k| {
            let (i, j) = ((k % n) as f32 + 0.5, (k / n) as f32 + 0.5);
            corner + a * (i / n as f32) + b * (j / n as f32)
        })
        .collect()
}

/// The file's claims about its cone: most of the floor inside, a visible soft edge on it, the red
/// wall lit, the green wall not.
#[test]
fn the_spot_scene_lights_the_floor_and_the_red_wall_with_a_soft_edge() {
    let scene = load("cornell_box_spot.ron");
    let Light::Spot(lamp) = &scene.lights[0] else {
        panic!("{:?}", scene.lights[0]);
    };
    let falloff = |p: Vec3| lamp.falloff((p - lamp.position).normalize().dot(lamp.direction));
    let fractions = |points: Vec<Vec3>| {
        let n = points.len() as f32;
        let lit = points.iter().filter(|p| falloff(**p) > 0.0).count() as f32 / n;
        let full = points.iter().filter(|p| falloff(**p) >= 1.0).count() as f32 / n;
        (lit, full)
    };
    let floor = grid(Vec3::ZERO, Vec3::X * 552.8, Vec3::Z * 559.2, 64);
    let red = grid(
        Vec3::new(552.0, 0.0, 0.0),
        Vec3::Y * 548.8,
        Vec3::Z * 559.2,
        64,
    );
    let green = grid(Vec3::ZERO, Vec3::Y * 548.8, Vec3::Z * 559.2, 64);
    let (floor_lit, floor_full) = fractions(floor);
    assert!(floor_lit > 0.85, "most of the floor: {floor_lit}");
    assert!(
        floor_full > 0.25 && floor_full < floor_lit - 0.3,
        "a soft edge across the floor: {floor_full} fully lit of {floor_lit}"
    );
    let (red_lit, _) = fractions(red);
    assert!(red_lit > 0.5, "the red wall: {red_lit}");
    let (green_lit, _) = fractions(green);
    assert!(
        green_lit < red_lit - 0.2,
        "less of the green wall: {green_lit}"
    );
}

/// The direct irradiance of a light at `p` with normal `n`, unoccluded.
fn direct_irradiance(light: &Light, p: Vec3, n: Vec3) -> f32 {
    match light {
        Light::Directional(d) => d.irradiance.x * n.dot(-d.direction).max(0.0),
        Light::Spot(s) => {
            let to = s.position - p;
            let d2 = to.length_squared();
            let f = s.falloff((-to).normalize().dot(s.direction));
            s.intensity.x * f * n.dot(to.normalize()).max(0.0) / d2
        }
        Light::Point(q) => {
            let to = q.position - p;
            q.intensity.x * n.dot(to.normalize()).max(0.0) / to.length_squared()
        }
    }
}

/// The files state intensities chosen so that the floor gets the same order of irradiance as in
/// the directional scene; check it at the floor's centre (no block stands there).
#[test]
fn every_lit_scene_gives_the_floor_the_directional_scenes_order_of_irradiance() {
    let centre = Vec3::new(278.0, 0.0, 280.0);
    let total = |name: &str| -> f32 {
        load(name)
            .lights
            .iter()
            .map(|l| direct_irradiance(l, centre, Vec3::Y))
            .sum()
    };
    let reference = total("cornell_box.ron");
    assert!((reference - 0.956).abs() < 0.01, "{reference}");
    for (name, expected) in [
        ("cornell_box_spot.ron", 0.679),
        ("cornell_box_point.ron", 0.78),
        ("cornell_box_mixed.ron", 1.49),
    ] {
        let e = total(name);
        assert!(
            (e - expected).abs() < 0.02,
            "{name}: {e} W/m², the file says {expected}"
        );
        assert!(e > 0.5 * reference && e < 2.0 * reference, "{name}: {e}");
    }
}
