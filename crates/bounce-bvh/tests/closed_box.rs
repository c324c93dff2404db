//! Two facing walls of a closed box with a block between them: the geometry of a Cornell box.

mod support;

use bounce_bvh::{Bvh, occluded_packed};
use glam::Vec3;
use support::closed_box;

#[test]
fn a_block_between_facing_walls_blocks_exactly_the_segments_through_it() {
    // Room [0, 1]^3 of 4x4 quads a face; a block [0.4, 0.6] x [0.3, 0.7] x [0, 0.5] standing on
    // the floor between the walls x = 0 and x = 1.
    let mut triangles = closed_box(Vec3::ZERO, Vec3::ONE, 4);
    let (block_min, block_max) = (Vec3::new(0.4, 0.3, 0.0), Vec3::new(0.6, 0.7, 0.5));
    triangles.extend(closed_box(block_min, block_max, 1));
    let bvh = Bvh::build(&triangles);
    let words = bvh.gpu_words();
    let blocked = |a: Vec3, b: Vec3| {
        let answer = bvh.occluded_exact(a, b);
        assert_eq!(bvh.occluded(a, b), answer, "{a} -> {b}");
        assert_eq!(occluded_packed(&words, a, b), answer, "{a} -> {b}");
        answer
    };
    for k in 0..=20 {
        for l in 0..=20 {
            // Straight across, from a point on one wall to the facing point on the other: the
            // walls' own triangles never block (the ends lie on them), the block does exactly
            // where (y, z) falls in its cross-section.
            let (y, z) = (0.025 + 0.0475 * k as f32, 0.025 + 0.0475 * l as f32);
            let (a, b) = (Vec3::new(0.0, y, z), Vec3::new(1.0, y, z));
            let inside = (0.3..=0.7).contains(&y) && z <= 0.5;
            let near_edge =
                (y - 0.3).abs() < 1e-3 || (y - 0.7).abs() < 1e-3 || (z - 0.5).abs() < 1e-3;
            if !near_edge {
                assert_eq!(blocked(a, b), inside, "y {y}, z {z}");
                assert_eq!(blocked(b, a), inside, "y {y}, z {z}");
            }
        }
    }
    // Over the block, wall to wall, descending from z = 0.9 to 0.6 (0.78 to 0.72 above it): free.
    assert!(!blocked(Vec3::new(0.0, 0.5, 0.9), Vec3::new(1.0, 0.5, 0.6)));
    // The room's diagonal runs through the block (z = 0.4 at x = y = 0.4).
    assert!(blocked(Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 1.0)));
    // From a wall through the block's top face down to the floor behind it.
    assert!(blocked(Vec3::new(0.0, 0.5, 0.9), Vec3::new(0.9, 0.5, 0.0)));
    // Out through a wall.
    assert!(blocked(Vec3::splat(0.2), Vec3::new(1.5, 0.2, 0.2)));
}
