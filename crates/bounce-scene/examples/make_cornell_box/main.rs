//! Writes the Cornell box assets: `cornell_box.obj` (closed), `cornell_box_open.obj` (no
//! ceiling), `cornell_box.mtl` and `cornell_box_open.gltf` (the open box with the default
//! scene's camera and sun, as glTF).
//!
//! Usage: `cargo run -p bounce-scene --example make_cornell_box [OUTPUT_DIR]`
//! (default: the workspace's `assets/`).

mod geometry;
mod gltf;

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    // The winding is fixed up by construction; refuse to write anything should that ever break.
    for closed in [true, false] {
        for group in geometry::groups(closed) {
            for quad in &group.quads {
                for t in geometry::triangles(quad) {
                    let centroid =
                        t.iter().map(|&c| glam::DVec3::from(c)).sum::<glam::DVec3>() / 3.0;
                    if !group
                        .facing
                        .accepts(centroid, geometry::triangle_normal(&t))
                    {
                        eprintln!("{}: a triangle faces the wrong way", group.name);
                        return ExitCode::FAILURE;
                    }
                }
            }
        }
    }
    let dir = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets"));
    let files = [
        ("cornell_box.obj", geometry::obj_text(true)),
        ("cornell_box_open.obj", geometry::obj_text(false)),
        ("cornell_box.mtl", geometry::mtl_text()),
        ("cornell_box_open.gltf", gltf::gltf_text()),
    ];
    for (name, text) in files {
        let path = dir.join(name);
        if let Err(e) = std::fs::write(&path, text) {
            eprintln!("{}: cannot write: {e}", path.display());
            return ExitCode::FAILURE;
        }
        println!("wrote {}", path.display());
    }
    ExitCode::SUCCESS
}
