//! Writes the rooms beyond the Cornell box: `skylight_interior`, `occluder_room` and
//! `long_room_spot` (each an `.obj` and its `.mtl`), which assets/scenes/ light and frame.
//!
//! Usage: `cargo run -p bounce-scene --example make_rooms [OUTPUT_DIR]`
//! (default: the workspace's `assets/`).

mod long_room;
mod occluders;
mod shapes;
mod skylight;

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let dir = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets"));
    let rooms = [skylight::room(), occluders::room(), long_room::room()];
    // The winding is right by construction; refuse to write anything should that ever break.
    for room in &rooms {
        for group in &room.groups {
            for face in group.boxes.iter().flat_map(shapes::Cuboid::faces) {
                for [a, b, c] in face.triangles() {
                    if (b - a).cross(c - a).dot(face.normal) <= 0.0 {
                        eprintln!(
                            "{}/{}: a triangle faces the wrong way",
                            room.stem, group.name
                        );
                        return ExitCode::FAILURE;
                    }
                }
            }
        }
    }
    for room in rooms {
        for (ext, text) in [
            ("obj", shapes::obj_text(&room)),
            ("mtl", shapes::mtl_text(&room)),
        ] {
            let path = dir.join(format!("{}.{ext}", room.stem));
            if let Err(e) = std::fs::write(&path, text) {
                eprintln!("{}: cannot write: {e}", path.display());
                return ExitCode::FAILURE;
            }
            println!("wrote {}", path.display());
        }
    }
    ExitCode::SUCCESS
}
