//! The Cornell box from the published measurements (Cornell University Program of Computer
//! Graphics, graphics.cornell.edu/online/box/data.html), and its OBJ/MTL text.
//!
//! Shared by the generator (`main.rs`) and the asset tests (included with `#[path]`), so the
//! tests can check the shipped files are exactly what this produces.

use std::fmt::Write;

use glam::DVec3;

/// Every quad's corners as published (mm, y up); the order is fixed up by `oriented`.
type Quad = [[f64; 3]; 4];

const FLOOR: Quad = [
    [552.8, 0.0, 0.0],
    [0.0, 0.0, 0.0],
    [0.0, 0.0, 559.2],
    [549.6, 0.0, 559.2],
];
const CEILING: Quad = [
    [556.0, 548.8, 0.0],
    [556.0, 548.8, 559.2],
    [0.0, 548.8, 559.2],
    [0.0, 548.8, 0.0],
];
const BACK_WALL: Quad = [
    [549.6, 0.0, 559.2],
    [0.0, 0.0, 559.2],
    [0.0, 548.8, 559.2],
    [556.0, 548.8, 559.2],
];
const GREEN_WALL: Quad = [
    [0.0, 0.0, 559.2],
    [0.0, 0.0, 0.0],
    [0.0, 548.8, 0.0],
    [0.0, 548.8, 559.2],
];
const RED_WALL: Quad = [
    [552.8, 0.0, 0.0],
    [549.6, 0.0, 559.2],
    [556.0, 548.8, 559.2],
    [556.0, 548.8, 0.0],
];
/// Only the tops of the blocks are published; their sides go straight down to the floor.
const SHORT_BLOCK_TOP: Quad = [
    [130.0, 165.0, 65.0],
    [82.0, 165.0, 225.0],
    [240.0, 165.0, 272.0],
    [290.0, 165.0, 114.0],
];
const TALL_BLOCK_TOP: Quad = [
    [423.0, 330.0, 247.0],
    [265.0, 330.0, 296.0],
    [314.0, 330.0, 456.0],
    [472.0, 330.0, 406.0],
];

/// A point inside the room, that room surfaces must face.
pub const ROOM_INSIDE: [f64; 3] = [278.0, 274.4, 279.6];

/// Linear-RGB approximations of the published reflectance spectra (see the data notes).
pub const MATERIALS: [(&str, [f64; 3]); 3] = [
    ("white", [0.885809, 0.698859, 0.666422]),
    ("red", [0.570068, 0.0430135, 0.0443706]),
    ("green", [0.105421, 0.37798, 0.076425]),
];

/// Which way a group's faces must point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Facing {
    /// Towards this point (room surfaces: into the box).
    Towards([f64; 3]),
    /// Away from this point (blocks: away from their centre).
    AwayFrom([f64; 3]),
}

impl Facing {
    /// Whether a face at `centroid` with normal `normal` faces the required way.
    pub fn accepts(self, centroid: DVec3, normal: DVec3) -> bool {
        match self {
            Facing::Towards(p) => normal.dot(DVec3::from(p) - centroid) > 0.0,
            Facing::AwayFrom(p) => normal.dot(centroid - DVec3::from(p)) > 0.0,
        }
    }
}

/// One OBJ object: a named set of quads of one material.
#[derive(Clone, Debug)]
pub struct Group {
    pub name: &'static str,
    pub material: &'static str,
    pub facing: Facing,
    /// Corners in counter-clockwise order seen from the side the quad faces.
    pub quads: Vec<Quad>,
}

/// The groups of the closed box (with ceiling) or of the open-topped one.
pub fn groups(closed: bool) -> Vec<Group> {
    let room = |name, material, quad: Quad| Group {
        name,
        material,
        facing: Facing::Towards(ROOM_INSIDE),
        quads: vec![oriented(quad, Facing::Towards(ROOM_INSIDE))],
    };
    let mut groups = vec![room("floor", "white", FLOOR)];
    if closed {
        groups.push(room("ceiling", "white", CEILING));
    }
    groups.extend([
        room("back_wall", "white", BACK_WALL),
        room("green_wall", "green", GREEN_WALL),
        room("red_wall", "red", RED_WALL),
        block("short_block", SHORT_BLOCK_TOP),
        block("tall_block", TALL_BLOCK_TOP),
    ]);
    groups
}

/// A block: its top and one side per top edge, down to y = 0 (no bottom: it stands on the floor).
fn block(name: &'static str, top: Quad) -> Group {
    let centroid = top.iter().map(|&c| DVec3::from(c)).sum::<DVec3>() / 4.0;
    let centre = [centroid.x, centroid.y * 0.5, centroid.z];
    let facing = Facing::AwayFrom(centre);
    let mut quads = vec![oriented(top, facing)];
    for i in 0..4 {
        let (a, b) = (top[i], top[(i + 1) % 4]);
        let side = [a, b, [b[0], 0.0, b[2]], [a[0], 0.0, a[2]]];
        quads.push(oriented(side, facing));
    }
    Group {
        name,
        material: "white",
        facing,
        quads,
    }
}

/// Newell's normal of a (possibly slightly non-planar) quad, unnormalised, for its corner order.
fn quad_normal(q: &Quad) -> DVec3 {
    (0..4)
        .map(|i| DVec3::from(q[i]).cross(DVec3::from(q[(i + 1) % 4])))
        .sum()
}

/// The quad with its corners counter-clockwise as seen from the side `facing` requires.
fn oriented(q: Quad, facing: Facing) -> Quad {
    let centroid = q.iter().map(|&c| DVec3::from(c)).sum::<DVec3>() / 4.0;
    if facing.accepts(centroid, quad_normal(&q)) {
        q
    } else {
        [q[0], q[3], q[2], q[1]]
    }
}

/// The two triangles of a quad (a fan from its first corner, keeping the winding).
pub fn triangles(q: &Quad) -> [[[f64; 3]; 3]; 2] {
    [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]
}

pub fn triangle_normal(t: &[[f64; 3]; 3]) -> DVec3 {
    let [a, b, c] = t.map(DVec3::from);
    (b - a).cross(c - a).normalize()
}

const SOURCE: &str = "# Source: Cornell University Program of Computer Graphics, measured Cornell box data,\n\
# graphics.cornell.edu/online/box/data.html (units: mm, y up).\n";

const GENERATED: &str = "# Generated by `cargo run -p bounce-scene --example make_cornell_box`\n\
# (crates/bounce-scene/examples/make_cornell_box); edit the generator, not this file.\n";

pub fn obj_text(closed: bool) -> String {
    let mut out = String::new();
    let (title, contents) = if closed {
        (
            "closed",
            "floor, ceiling, back wall, green wall, red wall, short block, tall block",
        )
    } else {
        (
            "open-topped",
            "as cornell_box.obj without the ceiling, so a directional light can enter",
        )
    };
    out += &format!("# Cornell box, {title}: {contents}.\n");
    out += SOURCE;
    out += "# There is no front wall: the camera looks in through the open front, as in the original.\n\
# +x is the camera's left: the red wall (x = 549.6..556) is on the left of the image, the green\n\
# wall (x = 0) on the right.\n";
    if closed {
        out += "# The light's 130 x 105 rectangle (x 213..343, z 227..332) is left as part of the whole ceiling:\n\
# the scenes are lit by a directional light, not by the area light.\n";
    }
    out += "# The blocks' tops are published; their sides go straight down to y = 0 (no bottom faces).\n\
# Every quad is two triangles wound counter-clockwise seen from the side it faces (room surfaces\n\
# into the box, blocks away from their centre), with one `vn` per triangle (its geometric normal).\n";
    out += GENERATED;
    out += "mtllib cornell_box.mtl\n";

    let (mut vertices, mut normals) = (0usize, 0usize);
    for group in groups(closed) {
        let _ = write!(out, "\no {}\nusemtl {}\n", group.name, group.material);
        for quad in &group.quads {
            for c in quad {
                let _ = writeln!(out, "v {} {} {}", c[0], c[1], c[2]);
            }
            for t in triangles(quad) {
                let n = triangle_normal(&t);
                let _ = writeln!(
                    out,
                    "vn {:.6} {:.6} {:.6}",
                    clean(n.x),
                    clean(n.y),
                    clean(n.z)
                );
            }
            let v = |i: usize| vertices + i + 1;
            let _ = writeln!(
                out,
                "f {}//{n} {}//{n} {}//{n}",
                v(0),
                v(1),
                v(2),
                n = normals + 1
            );
            let _ = writeln!(
                out,
                "f {}//{n} {}//{n} {}//{n}",
                v(0),
                v(2),
                v(3),
                n = normals + 2
            );
            vertices += 4;
            normals += 2;
        }
    }
    out
}

/// Avoids writing "-0.000000" (a negative zero would read as noise in a diff).
fn clean(x: f64) -> f64 {
    if x.abs() < 5e-7 { 0.0 } else { x }
}

pub fn mtl_text() -> String {
    let mut out = String::from(
        "# Cornell box materials: Kd is the linear-RGB diffuse albedo, approximating the published\n\
# reflectance spectra (as in widely available renderers).\n",
    );
    out += SOURCE;
    out += GENERATED;
    for (name, kd) in MATERIALS {
        let _ = write!(out, "\nnewmtl {name}\nKd {} {} {}\n", kd[0], kd[1], kd[2]);
    }
    out
}
