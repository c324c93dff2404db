//! The shipped Cornell box: the files are what the generator writes, every face is wound and
//! normalled the way it must face, and the scene files load the box they name.

mod common;

#[path = "../examples/make_cornell_box/geometry.rs"]
#[allow(dead_code)] // the generator's helpers that these tests do not call
mod geometry;

#[path = "../examples/make_cornell_box/gltf.rs"]
#[allow(dead_code)]
mod gltf_text;

use bounce_scene::{DirectionalLight, Light, Scene, load_obj};
use common::assets;
use geometry::Facing;
use glam::{DVec3, Vec3};

const CEILING_Y: f32 = 548.8;

#[test]
fn shipped_files_are_what_the_generator_writes() {
    for (name, text) in [
        ("cornell_box.obj", geometry::obj_text(true)),
        ("cornell_box_open.obj", geometry::obj_text(false)),
        ("cornell_box.mtl", geometry::mtl_text()),
        ("cornell_box_open.gltf", gltf_text::gltf_text()),
    ] {
        let shipped = std::fs::read_to_string(assets().join(name)).unwrap();
        assert!(
            shipped == text,
            "assets/{name} differs from the generator's output: run \
             `cargo run -p bounce-scene --example make_cornell_box`"
        );
    }
}

#[test]
fn headers_name_the_source() {
    for name in ["cornell_box.obj", "cornell_box_open.obj", "cornell_box.mtl"] {
        let text = std::fs::read_to_string(assets().join(name)).unwrap();
        assert!(
            text.contains("Cornell University Program of Computer Graphics"),
            "{name}"
        );
        assert!(
            text.contains("graphics.cornell.edu/online/box/data.html"),
            "{name}"
        );
        assert!(text.contains("make_cornell_box"), "{name}");
    }
}

/// Reads the shipped OBJ as written (groups kept, indices per attribute) with tobj, so each
/// triangle's own `vn` and its group are known.
fn check_winding(file: &str, expected_groups: &[&str]) {
    let (models, _) = tobj::load_obj(assets().join(file), &tobj::LoadOptions::default()).unwrap();
    let names: Vec<_> = models.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, expected_groups, "{file}");
    let facing_of = |name: &str| {
        geometry::groups(true)
            .into_iter()
            .find(|g| g.name == name)
            .map(|g| g.facing)
            .unwrap()
    };
    let inside = DVec3::from(geometry::ROOM_INSIDE);
    for model in &models {
        let m = &model.mesh;
        assert!(
            m.face_arities.is_empty(),
            "{file}/{}: triangles only",
            model.name
        );
        let facing = facing_of(&model.name);
        let is_room = matches!(facing, Facing::Towards(_));
        let v = |i: u32| DVec3::from([0, 1, 2].map(|k| f64::from(m.positions[3 * i as usize + k])));
        let n = |i: u32| DVec3::from([0, 1, 2].map(|k| f64::from(m.normals[3 * i as usize + k])));
        for (t, (corners, normals)) in m
            .indices
            .chunks(3)
            .zip(m.normal_indices.chunks(3))
            .enumerate()
        {
            let [a, b, c] = [v(corners[0]), v(corners[1]), v(corners[2])];
            let geometric = (b - a).cross(c - a).normalize();
            let centroid = (a + b + c) / 3.0;
            for &ni in normals {
                let vn = n(ni);
                assert!(
                    (vn.length() - 1.0).abs() < 1e-5,
                    "{file}/{} triangle {t}: |vn| = {}",
                    model.name,
                    vn.length()
                );
                assert!(
                    geometric.dot(vn) > 0.99999,
                    "{file}/{} triangle {t}: vn {vn} vs winding {geometric}",
                    model.name
                );
            }
            assert!(
                facing.accepts(centroid, geometric),
                "{file}/{} triangle {t} faces the wrong way",
                model.name
            );
            if is_room {
                assert!(geometric.dot(inside - centroid) > 0.0);
            }
        }
    }
}

#[test]
fn every_face_is_wound_and_normalled_the_way_it_faces() {
    check_winding(
        "cornell_box.obj",
        &[
            "floor",
            "ceiling",
            "back_wall",
            "green_wall",
            "red_wall",
            "short_block",
            "tall_block",
        ],
    );
    check_winding(
        "cornell_box_open.obj",
        &[
            "floor",
            "back_wall",
            "green_wall",
            "red_wall",
            "short_block",
            "tall_block",
        ],
    );
}

#[test]
fn the_room_surfaces_face_the_expected_axes() {
    // The published data's walls are axis-aligned to within a degree (the red wall leans a bit).
    let expect = [
        ("floor", Vec3::Y),
        ("ceiling", -Vec3::Y),
        ("back_wall", -Vec3::Z),
        ("green_wall", Vec3::X),
        ("red_wall", -Vec3::X),
    ];
    for group in geometry::groups(true) {
        let Some((_, axis)) = expect.iter().find(|(name, _)| *name == group.name) else {
            continue;
        };
        for t in geometry::triangles(&group.quads[0]) {
            let n = geometry::triangle_normal(&t).as_vec3();
            assert!(n.dot(*axis) > 0.9998, "{}: {n}", group.name);
        }
    }
}

fn ceiling_triangles(scene: &Scene) -> usize {
    scene
        .mesh
        .indices
        .chunks(3)
        .filter(|t| {
            t.iter()
                .all(|&i| scene.mesh.positions[i as usize][1] == CEILING_Y)
        })
        .count()
}

#[test]
fn the_shipped_scenes_load_the_box_they_name() {
    let open = Scene::load(&assets().join("scenes/cornell_box.ron")).unwrap();
    let closed = Scene::load(&assets().join("scenes/cornell_box_closed.ron")).unwrap();
    for scene in [&open, &closed] {
        let stats = &scene.stats;
        assert_eq!(stats.degenerate_skipped, 0);
        assert!(
            !stats.normals_generated
                && stats.normals_repaired == 0
                && stats.normals_normalised == 0
        );
        assert!(!stats.missing_materials);
        let names: Vec<_> = scene.materials.iter().map(|m| m.name.as_str()).collect();
        assert_eq!(names, ["white", "red", "green"]);
        assert_eq!(scene.mesh.draws.len(), 3);
        assert_eq!(scene.camera.position, Vec3::new(278.0, 273.0, -800.0));
        assert_eq!(scene.camera.fov_y_degrees, 39.3);
        assert_eq!(scene.features(), ["directional_light"]);
        let bounds = scene.bounds.unwrap();
        assert_eq!(bounds.min, Vec3::ZERO);
        assert_eq!(bounds.max, Vec3::new(556.0, CEILING_Y, 559.2));
    }
    assert_eq!(open.stats.triangles, 28);
    assert_eq!(closed.stats.triangles, 30);
    assert_eq!(
        ceiling_triangles(&open),
        0,
        "the default scene is open-topped"
    );
    assert_eq!(
        ceiling_triangles(&closed),
        2,
        "the closed scene has its ceiling"
    );
    assert_eq!(open.lights, closed.lights, "both scenes share the light");
    let Light::Directional(light) = &open.lights[0] else {
        panic!("{:?}", open.lights[0]);
    };
    assert_eq!(light.irradiance, Vec3::ONE);
    assert!(light.indirect);
    // A bare OBJ gets the same light, so a bare cornell_box_open.obj looks like the scene.
    let default = DirectionalLight::default_light();
    assert!((default.direction - light.direction).length() < 1e-6);
}

#[test]
fn the_bare_obj_loads_like_the_scene() {
    let obj = load_obj(&assets().join("cornell_box_open.obj")).unwrap();
    let red = obj.materials.iter().find(|m| m.name == "red").unwrap();
    assert_eq!(red.albedo, [0.570068, 0.0430135, 0.0443706]);
    let scene = Scene::load(&assets().join("cornell_box_open.obj")).unwrap();
    // Framing looks along +z like the published camera, through the open front.
    assert!(scene.camera.forward().z > 0.999);
    assert!(scene.camera.position.z < 0.0);
}

/// The glTF Cornell box is the default scene: the same triangles (each with the same normal),
/// the same albedos, camera and sun (683 lux: irradiance 1).
#[test]
fn the_gltf_box_is_the_default_scene() {
    let obj = Scene::load(&assets().join("scenes/cornell_box.ron")).unwrap();
    let gltf = Scene::load(&assets().join("cornell_box_open.gltf")).unwrap();
    let triangles = |s: &Scene| {
        let mut t: Vec<String> = s
            .mesh
            .triangles()
            .map(|(t, material)| {
                let v = t.map(|i| (s.mesh.positions[i as usize], s.mesh.normals[i as usize]));
                format!("{v:?} {:?}", s.materials[material].albedo)
            })
            .collect();
        t.sort();
        t
    };
    assert_eq!(triangles(&obj), triangles(&gltf));
    assert_eq!(obj.camera.position, gltf.camera.position);
    assert!(
        obj.camera
            .forward()
            .abs_diff_eq(gltf.camera.forward(), 1e-6)
    );
    assert!((obj.camera.fov_y_degrees - gltf.camera.fov_y_degrees).abs() < 1e-4);
    let [Light::Directional(a)] = obj.lights.as_slice() else {
        panic!("{:?}", obj.lights)
    };
    let [Light::Directional(b)] = gltf.lights.as_slice() else {
        panic!("{:?}", gltf.lights)
    };
    assert!(
        a.direction.abs_diff_eq(b.direction, 1e-6),
        "{} {}",
        a.direction,
        b.direction
    );
    assert_eq!(a.irradiance, b.irradiance);
    assert_eq!(b.name.as_deref(), Some("sun"));
}
