//! Axis-aligned boxes, the walls they make with openings cut through them, and the OBJ/MTL text
//! of named groups of them: the building blocks of the rooms (`main.rs` writes them).
//!
//! Shared by the generator and the asset tests (included with `#[path]`), so the tests can check
//! the shipped files are exactly what this produces.

use std::fmt::Write;

use glam::DVec3;

/// An axis-aligned box, `min < max` on every axis (mm, y up).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cuboid {
    pub min: DVec3,
    pub max: DVec3,
}

/// The box from `min` to `max`.
pub fn cuboid(min: [f64; 3], max: [f64; 3]) -> Cuboid {
    Cuboid {
        min: DVec3::from(min),
        max: DVec3::from(max),
    }
}

impl Cuboid {
    /// The six faces, each counter-clockwise seen from outside, with its outward axis.
    pub fn faces(&self) -> [Face; 6] {
        let mut faces = [Face::default(); 6];
        for axis in 0..3 {
            for (i, positive) in [false, true].into_iter().enumerate() {
                faces[2 * axis + i] = self.face(axis, positive);
            }
        }
        faces
    }

    /// The face on the `positive` (or negative) side of `axis`: with u and v the next two axes
    /// in cyclic order, `e_u x e_v = e_axis`, so (u0,v0) (u1,v0) (u1,v1) (u0,v1) winds
    /// counter-clockwise seen from the positive side; the negative side takes it backwards.
    fn face(&self, axis: usize, positive: bool) -> Face {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        let at = if positive { self.max } else { self.min };
        let corner = |cu: f64, cv: f64| {
            let mut p = at;
            p[u] = cu;
            p[v] = cv;
            p
        };
        let (lo, hi) = (self.min, self.max);
        let mut corners = [
            corner(lo[u], lo[v]),
            corner(hi[u], lo[v]),
            corner(hi[u], hi[v]),
            corner(lo[u], hi[v]),
        ];
        if !positive {
            corners.reverse();
        }
        let mut normal = DVec3::ZERO;
        normal[axis] = if positive { 1.0 } else { -1.0 };
        Face { corners, normal }
    }

    /// The parts of this box outside `hole`, a box that passes through it along `through` (an
    /// opening in a wall): up to four boxes, those below and above the hole along the first
    /// other axis spanning the whole box, the two beside it only the hole's extent.
    pub fn around(&self, hole: &Cuboid, through: usize) -> Vec<Cuboid> {
        let (u, v) = ((through + 1) % 3, (through + 2) % 3);
        let part = |u_range: (f64, f64), v_range: (f64, f64)| {
            let (mut min, mut max) = (self.min, self.max);
            (min[u], max[u]) = u_range;
            (min[v], max[v]) = v_range;
            Cuboid { min, max }
        };
        let (lo, hi) = (self.min, self.max);
        let (h0, h1) = (hole.min.max(lo), hole.max.min(hi));
        [
            part((lo[u], h0[u]), (lo[v], hi[v])),
            part((h1[u], hi[u]), (lo[v], hi[v])),
            part((h0[u], h1[u]), (lo[v], h0[v])),
            part((h0[u], h1[u]), (h1[v], hi[v])),
        ]
        .into_iter()
        .filter(|c| (c.max - c.min).min_element() > 0.0)
        .collect()
    }
}

/// A quad: four corners counter-clockwise seen from the side it faces, and that side's axis.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Face {
    pub corners: [DVec3; 4],
    pub normal: DVec3,
}

impl Face {
    /// The two triangles (a fan from the first corner, keeping the winding).
    pub fn triangles(&self) -> [[DVec3; 3]; 2] {
        let c = self.corners;
        [[c[0], c[1], c[2]], [c[0], c[2], c[3]]]
    }
}

/// One OBJ object: boxes of one material.
#[derive(Clone, Debug)]
pub struct Group {
    pub name: &'static str,
    pub material: &'static str,
    pub boxes: Vec<Cuboid>,
}

/// The group `name` of `boxes` in `material` (one of the colours below).
pub fn group(name: &'static str, material: (&'static str, [f64; 3]), boxes: Vec<Cuboid>) -> Group {
    Group {
        name,
        material: material.0,
        boxes,
    }
}

/// A generated room: its file name (without extension), what the header says, its groups and
/// the materials they use.
pub struct Room {
    pub stem: &'static str,
    /// The generator's module that builds it (named in the header).
    pub module: &'static str,
    /// The header's lines after the title: what is where, and why.
    pub description: &'static str,
    pub groups: Vec<Group>,
    pub materials: &'static [(&'static str, [f64; 3])],
}

/// Linear-RGB diffuse albedos the rooms share (a white like the Cornell box's, saturated
/// colours for the walls that should bleed).
pub const WHITE: (&str, [f64; 3]) = ("white", [0.75, 0.75, 0.75]);
pub const RED: (&str, [f64; 3]) = ("red", [0.63, 0.065, 0.05]);
pub const GREEN: (&str, [f64; 3]) = ("green", [0.14, 0.45, 0.091]);
pub const BLUE: (&str, [f64; 3]) = ("blue", [0.1, 0.2, 0.6]);
pub const OCHRE: (&str, [f64; 3]) = ("ochre", [0.7, 0.45, 0.15]);

/// A closed room's six slabs round its inside `inner`, `t` thick, meeting without overlapping:
/// the floor and the roof span everything, the x walls the whole depth between them, the z
/// walls the width between the x walls.
pub struct Shell {
    pub floor: Cuboid,
    pub roof: Cuboid,
    pub wall_neg_x: Cuboid,
    pub wall_pos_x: Cuboid,
    pub wall_neg_z: Cuboid,
    pub wall_pos_z: Cuboid,
}

pub fn shell(inner: Cuboid, t: f64) -> Shell {
    let (lo, hi) = (inner.min, inner.max);
    let (olo, ohi) = (lo - DVec3::splat(t), hi + DVec3::splat(t));
    Shell {
        floor: cuboid([olo.x, olo.y, olo.z], [ohi.x, lo.y, ohi.z]),
        roof: cuboid([olo.x, hi.y, olo.z], [ohi.x, ohi.y, ohi.z]),
        wall_neg_x: cuboid([olo.x, lo.y, olo.z], [lo.x, hi.y, ohi.z]),
        wall_pos_x: cuboid([hi.x, lo.y, olo.z], [ohi.x, hi.y, ohi.z]),
        wall_neg_z: cuboid([lo.x, lo.y, olo.z], [hi.x, hi.y, lo.z]),
        wall_pos_z: cuboid([lo.x, lo.y, hi.z], [hi.x, hi.y, ohi.z]),
    }
}

/// The six axis normals, written once at the top of every OBJ in this order.
const NORMALS: [[i8; 3]; 6] = [
    [-1, 0, 0],
    [1, 0, 0],
    [0, -1, 0],
    [0, 1, 0],
    [0, 0, -1],
    [0, 0, 1],
];

fn normal_index(n: DVec3) -> usize {
    let axis = (0..3).find(|&a| n[a] != 0.0).unwrap_or(0);
    2 * axis + usize::from(n[axis] > 0.0) + 1
}

fn generated(room: &Room) -> String {
    format!(
        "# Generated by `cargo run -p bounce-scene --example make_rooms`\n\
         # (crates/bounce-scene/examples/make_rooms/{}.rs); edit the generator, not this file.\n",
        room.module
    )
}

pub fn obj_text(room: &Room) -> String {
    let mut out = format!("# {}: {}", room.stem, room.description);
    out += "# Units: mm, y up. Every part is an axis-aligned box with all six faces, each two\n\
            # triangles wound counter-clockwise seen from outside the box, normals the face's axis.\n";
    out += &generated(room);
    let _ = writeln!(out, "mtllib {}.mtl\n", room.stem);
    for n in NORMALS {
        let _ = writeln!(out, "vn {} {} {}", n[0], n[1], n[2]);
    }
    let mut vertices = 0usize;
    for group in &room.groups {
        let _ = write!(out, "\no {}\nusemtl {}\n", group.name, group.material);
        for face in group.boxes.iter().flat_map(Cuboid::faces) {
            for c in face.corners {
                let _ = writeln!(out, "v {} {} {}", c.x, c.y, c.z);
            }
            let n = normal_index(face.normal);
            let v = |i: usize| vertices + i + 1;
            for [a, b, c] in [[0, 1, 2], [0, 2, 3]] {
                let _ = writeln!(out, "f {}//{n} {}//{n} {}//{n}", v(a), v(b), v(c));
            }
            vertices += 4;
        }
    }
    out
}

pub fn mtl_text(room: &Room) -> String {
    let mut out = format!(
        "# {} materials: Kd is the linear-RGB diffuse albedo, chosen (not measured) so that\n\
         # the walls' colours bleed onto the white surfaces.\n",
        room.stem
    );
    out += &generated(room);
    for (name, kd) in room.materials {
        let _ = write!(out, "\nnewmtl {name}\nKd {} {} {}\n", kd[0], kd[1], kd[2]);
    }
    out
}
