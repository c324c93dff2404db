//! The shipped rooms beyond the Cornell box (skylight_interior, occluder_room, long_room_spot):
//! the files are what the generator writes, every face is wound and normalled the way it faces,
//! and each scene file loads its room with the materials it names.

mod common;

#[path = "../examples/make_rooms/mod_for_tests.rs"]
mod rooms;

use bounce_scene::Scene;
use common::assets;
use glam::DVec3;
use rooms::shapes::{self, Room};

fn all() -> [Room; 3] {
    [
        rooms::skylight::room(),
        rooms::occluders::room(),
        rooms::long_room::room(),
    ]
}

#[test]
fn shipped_files_are_what_the_generator_writes() {
    for room in all() {
        for (ext, text) in [
            ("obj", shapes::obj_text(&room)),
            ("mtl", shapes::mtl_text(&room)),
        ] {
            let name = format!("{}.{ext}", room.stem);
            let shipped = std::fs::read_to_string(assets().join(&name)).unwrap();
            assert!(
                shipped == text,
                "assets/{name} differs from the generator's output: run \
                 `cargo run -p bounce-scene --example make_rooms`"
            );
            assert!(shipped.contains("--example make_rooms"), "{name}: says how");
        }
    }
}

#[test]
fn every_box_face_winds_towards_its_outward_normal() {
    for room in all() {
        for group in &room.groups {
            for b in &group.boxes {
                assert!(
                    (b.max - b.min).min_element() > 0.0,
                    "{}/{}: an empty box {b:?}",
                    room.stem,
                    group.name
                );
                let centre = (b.min + b.max) / 2.0;
                for face in b.faces() {
                    let mid = face.corners.iter().sum::<DVec3>() / 4.0;
                    assert!(
                        face.normal.dot(mid - centre) > 0.0,
                        "{}: outward",
                        group.name
                    );
                    for [a, p, c] in face.triangles() {
                        let n = (p - a).cross(c - a).normalize();
                        assert!(n.dot(face.normal) > 0.999_999, "{}: {n}", group.name);
                    }
                }
            }
        }
    }
}

/// An opening cut through a slab leaves the slab's volume less the opening's, in boxes that do
/// not overlap.
#[test]
fn a_wall_with_an_opening_keeps_the_rest_of_the_wall() {
    let wall = shapes::cuboid([0.0, 0.0, 0.0], [40.0, 700.0, 1000.0]);
    let hole = shapes::cuboid([-10.0, 250.0, 300.0], [50.0, 550.0, 700.0]);
    let parts = wall.around(&hole, 0);
    assert_eq!(parts.len(), 4);
    let volume = |c: &shapes::Cuboid| (c.max - c.min).element_product();
    let sum: f64 = parts.iter().map(volume).sum();
    assert!((sum - (volume(&wall) - 40.0 * 300.0 * 400.0)).abs() < 1e-6);
    for (i, a) in parts.iter().enumerate() {
        for b in &parts[i + 1..] {
            let overlap = (a.max.min(b.max) - a.min.max(b.min)).max(DVec3::ZERO);
            assert_eq!(overlap.element_product(), 0.0, "{a:?} {b:?}");
        }
    }
}

#[test]
fn each_scene_loads_its_room_as_written() {
    for room in all() {
        let scene = Scene::load(&assets().join(format!("scenes/{}.ron", room.stem))).unwrap();
        let stats = &scene.stats;
        assert_eq!(stats.degenerate_skipped, 0, "{}", room.stem);
        assert!(
            !stats.normals_generated
                && stats.normals_repaired == 0
                && stats.normals_normalised == 0,
            "{}: {stats:?}",
            room.stem
        );
        assert!(!stats.missing_materials, "{}", room.stem);
        let boxes: usize = room.groups.iter().map(|g| g.boxes.len()).sum();
        assert_eq!(stats.triangles, 12 * boxes, "{}", room.stem);
        let names: Vec<_> = scene.materials.iter().map(|m| m.name.as_str()).collect();
        let expected: Vec<_> = room.materials.iter().map(|m| m.0).collect();
        assert_eq!(names, expected, "{}", room.stem);
        // The camera is inside the room: every shipped room is closed.
        let bounds = scene.bounds.unwrap();
        let eye = scene.camera.position;
        assert!(
            eye.cmpgt(bounds.min).all() && eye.cmplt(bounds.max).all(),
            "{}",
            room.stem
        );
        assert_eq!(scene.lights.len(), 1, "{}", room.stem);
    }
}
