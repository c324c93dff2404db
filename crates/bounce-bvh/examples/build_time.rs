//! Times `Bvh::build` on an OBJ mesh (the Stanford bunny, say), a refit after the mesh moved
//! (what a moving object costs the visibility BVH), and a few thousand occlusion queries through
//! it:
//! `cargo run --release -p bounce-bvh --example build_time -- path/to/stanford-bunny.obj`.

use std::time::Instant;

use bounce_bvh::Bvh;
use glam::Vec3;

/// The triangles of an OBJ's `v` and `f` lines (polygons fanned; `v/vt/vn` keeps the `v`).
fn read_obj(text: &str) -> Result<Vec<[Vec3; 3]>, String> {
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let mut fields = line.split_whitespace();
        match fields.next() {
            Some("v") => {
                let xyz: Vec<f32> = fields
                    .take(3)
                    .map(str::parse)
                    .collect::<Result<_, _>>()
                    .map_err(|e| format!("line {}: {e}", number + 1))?;
                vertices.push(Vec3::from_slice(&xyz));
            }
            Some("f") => {
                let corners: Vec<Vec3> = fields
                    .map(|f| {
                        let index: usize = f
                            .split('/')
                            .next()
                            .unwrap_or("")
                            .parse()
                            .map_err(|e| format!("line {}: {e}", number + 1))?;
                        index
                            .checked_sub(1)
                            .and_then(|i| vertices.get(i).copied())
                            .ok_or(format!("line {}: bad index {index}", number + 1))
                    })
                    .collect::<Result<_, _>>()?;
                for k in 1..corners.len().saturating_sub(1) {
                    triangles.push([corners[0], corners[k], corners[k + 1]]);
                }
            }
            _ => {}
        }
    }
    Ok(triangles)
}

fn main() -> Result<(), String> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: build_time MESH.obj")?;
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?;
    let triangles = read_obj(&text)?;
    let start = Instant::now();
    let mut bvh = Bvh::build(&triangles);
    let build = start.elapsed();
    println!(
        "{path}: {} triangles ({} skipped), {} nodes, depth {}, built in {:.1} ms",
        bvh.triangle_count(),
        bvh.skipped(),
        bvh.node_count(),
        bvh.depth(),
        build.as_secs_f64() * 1e3
    );
    // The mesh moved by a tenth of its size and back: the refit's cost, and how loose it left
    // the tree (the same shape, so as tight as built).
    let moved: Vec<[Vec3; 3]> = triangles
        .iter()
        .map(|t| t.map(|v| v + Vec3::new(0.01, 0.0, 0.005)))
        .collect();
    let start = Instant::now();
    let refitted = bvh.refit(&moved);
    let refit = start.elapsed();
    let cost = bvh.box_cost();
    bvh.refit(&triangles);
    println!(
        "refit after a move: {} in {:.2} ms ({:.1}% of the build), box cost {cost:.2} (built {:.2})",
        if refitted { "refitted" } else { "refused" },
        refit.as_secs_f64() * 1e3,
        100.0 * refit.as_secs_f64() / build.as_secs_f64(),
        bvh.box_cost()
    );
    // Segments between points on a sphere around the mesh, through its middle.
    let (lo, hi) = triangles
        .iter()
        .flatten()
        .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let (centre, radius) = ((lo + hi) * 0.5, (hi - lo).length());
    let queries = 100_000;
    let point = |k: f32| {
        centre
            + radius
                * Vec3::new(
                    k.sin() * (0.7 * k).cos(),
                    k.cos() * (0.7 * k).cos(),
                    (0.7 * k).sin(),
                )
    };
    for (name, exact) in [("f32", false), ("f64", true)] {
        let start = Instant::now();
        let mut blocked = 0;
        for k in 0..queries {
            let (a, b) = (point(k as f32), point(k as f32 * 1.618 + 2.0));
            let hit = if exact {
                bvh.occluded_exact(a, b)
            } else {
                bvh.occluded(a, b)
            };
            blocked += usize::from(hit);
        }
        let per = start.elapsed().as_secs_f64() / f64::from(queries) * 1e9;
        println!("{name}: {queries} segments, {blocked} blocked, {per:.0} ns each");
    }
    Ok(())
}
