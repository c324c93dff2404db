//! Generated geometry and proptest strategies shared by the tests.

#![allow(dead_code)] // each test binary uses its own subset

use bounce_bvh::triangle_blocks;
use bounce_bvh::triangle_blocks_exact;
use glam::Vec3;
use proptest::prelude::*;

pub fn point(range: f32) -> impl Strategy<Value = Vec3> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// Random triangles of assorted sizes in `[-1, 1]^3`: a vertex and two offsets.
pub fn soup(max: usize) -> impl Strategy<Value = Vec<[Vec3; 3]>> {
    let triangle = (
        point(1.0),
        point(0.5),
        point(0.5),
        prop_oneof![Just(0.05f32), Just(0.3), Just(1.0)],
    )
        .prop_map(|(a, b, c, size)| [a, a + b * size, a + c * size]);
    prop::collection::vec(triangle, 0..max)
}

/// The loop over every triangle that the tree must agree with.
pub fn brute_force(triangles: &[[Vec3; 3]], from: Vec3, to: Vec3) -> bool {
    triangles.iter().any(|t| triangle_blocks(t, from, to))
}

pub fn brute_force_exact(triangles: &[[Vec3; 3]], from: Vec3, to: Vec3) -> bool {
    triangles.iter().any(|t| triangle_blocks_exact(t, from, to))
}

/// The point of `tri` at barycentric `(a, b)` (folded into the triangle when `a + b > 1`).
pub fn on_triangle(tri: &[Vec3; 3], a: f32, b: f32) -> Vec3 {
    let (a, b) = if a + b > 1.0 {
        (1.0 - a, 1.0 - b)
    } else {
        (a, b)
    };
    tri[0] + (tri[1] - tri[0]) * a + (tri[2] - tri[0]) * b
}

/// Two triangles covering the quad `origin + s u + t v`, `s, t` in `[0, 1]`.
pub fn quad(origin: Vec3, u: Vec3, v: Vec3) -> [[Vec3; 3]; 2] {
    [
        [origin, origin + u, origin + u + v],
        [origin, origin + u + v, origin + v],
    ]
}

/// The six faces of the box `[min, max]`, each split into `n x n` quads (`12 n^2` triangles).
pub fn closed_box(min: Vec3, max: Vec3, n: u32) -> Vec<[Vec3; 3]> {
    let size = max - min;
    let mut triangles = Vec::new();
    let faces = [
        (
            min,
            Vec3::new(size.x, 0.0, 0.0),
            Vec3::new(0.0, size.y, 0.0),
        ),
        (
            min.with_z(max.z),
            Vec3::new(size.x, 0.0, 0.0),
            Vec3::new(0.0, size.y, 0.0),
        ),
        (
            min,
            Vec3::new(0.0, size.y, 0.0),
            Vec3::new(0.0, 0.0, size.z),
        ),
        (
            min.with_x(max.x),
            Vec3::new(0.0, size.y, 0.0),
            Vec3::new(0.0, 0.0, size.z),
        ),
        (
            min,
            Vec3::new(size.x, 0.0, 0.0),
            Vec3::new(0.0, 0.0, size.z),
        ),
        (
            min.with_y(max.y),
            Vec3::new(size.x, 0.0, 0.0),
            Vec3::new(0.0, 0.0, size.z),
        ),
    ];
    for (origin, u, v) in faces {
        let (du, dv) = (u / n as f32, v / n as f32);
        for j in 0..n {
            for i in 0..n {
                triangles.extend(quad(origin + du * i as f32 + dv * j as f32, du, dv));
            }
        }
    }
    triangles
}

/// A wavy height field over `[-1, 1]^2` with `2 n^2` triangles: a stand-in for a scanned mesh.
pub fn terrain(n: u32) -> Vec<[Vec3; 3]> {
    let at = |i: u32, j: u32| {
        let (x, y) = (
            2.0 * i as f32 / n as f32 - 1.0,
            2.0 * j as f32 / n as f32 - 1.0,
        );
        Vec3::new(x, y, 0.1 * (7.0 * x).sin() * (5.0 * y).cos())
    };
    let mut triangles = Vec::with_capacity(2 * (n * n) as usize);
    for j in 0..n {
        for i in 0..n {
            triangles.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            triangles.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    triangles
}
