//! The tree answers exactly like a loop over every triangle, in f32 and in f64, and the packed
//! words answer exactly like the tree.

mod support;

use bounce_bvh::{Bvh, occluded_packed, triangle_blocks, triangle_blocks_exact};
use glam::Vec3;
use proptest::prelude::*;
use support::{brute_force, brute_force_exact, closed_box, on_triangle, point, soup};

/// The tree (f32 and f64) and its packed words answer like the loop over every triangle.
fn agree(
    bvh: &Bvh,
    words: &[[f32; 4]],
    triangles: &[[Vec3; 3]],
    from: Vec3,
    to: Vec3,
) -> Result<(), TestCaseError> {
    let expected = brute_force(triangles, from, to);
    prop_assert_eq!(bvh.occluded(from, to), expected);
    prop_assert_eq!(occluded_packed(words, from, to), expected);
    prop_assert_eq!(
        bvh.occluded_exact(from, to),
        brute_force_exact(triangles, from, to)
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn random_segments_in_a_soup(
        triangles in soup(80),
        segments in prop::collection::vec((point(1.5), point(1.5)), 32),
    ) {
        let bvh = Bvh::build(&triangles);
        let words = bvh.gpu_words();
        for (from, to) in segments {
            agree(&bvh, &words, &triangles, from, to)?;
        }
    }

    #[test]
    fn segments_ending_on_a_triangle(
        triangles in soup(60).prop_filter("a triangle to end on", |t| !t.is_empty()),
        ends in prop::collection::vec((any::<prop::sample::Index>(), 0.0f32..1.0, 0.0f32..1.0, point(1.5)), 32),
    ) {
        let bvh = Bvh::build(&triangles);
        let words = bvh.gpu_words();
        for (index, a, b, far) in ends {
            let tri = &triangles[index.index(triangles.len())];
            let on = on_triangle(tri, a, b);
            for (from, to) in [(far, on), (on, far)] {
                agree(&bvh, &words, &triangles, from, to)?;
            }
            // The triangle the segment ends on does not block it: exactly, unless the segment
            // grazes it; in f32 also unless it is a sliver, whose tiny determinant moves the
            // f32 hit by more than 1 - T_MAX.
            let (e1, e2) = (tri[1] - tri[0], tri[2] - tri[0]);
            let normal = e1.cross(e2).normalize_or_zero();
            let grazing = normal.dot((far - on).normalize_or_zero()).abs() < 0.05;
            let longest = e1.length().max(e2.length()).max((tri[2] - tri[1]).length());
            let sliver = e1.cross(e2).length() < 0.1 * longest * longest;
            if !grazing {
                prop_assert!(!triangle_blocks_exact(tri, far, on));
                prop_assert!(!triangle_blocks_exact(tri, on, far));
                if !sliver {
                    prop_assert!(!triangle_blocks(tri, far, on));
                    prop_assert!(!triangle_blocks(tri, on, far));
                }
            }
        }
    }

    #[test]
    fn segments_through_vertices_and_edges(
        triangles in soup(40).prop_filter("a triangle to aim at", |t| !t.is_empty()),
        aims in prop::collection::vec((any::<prop::sample::Index>(), 0usize..3, prop_oneof![Just(0.0f32), 0.0f32..1.0], point(1.5), 0.1f32..2.0), 32),
    ) {
        // Through a vertex or a point of an edge: the triangle test is decided by rounding, and
        // the box test (whose faces pass through the vertices) must not decide it differently.
        let bvh = Bvh::build(&triangles);
        let words = bvh.gpu_words();
        for (index, corner, along, from, beyond) in aims {
            let tri = &triangles[index.index(triangles.len())];
            let (a, b) = (tri[corner], tri[(corner + 1) % 3]);
            let target = a + (b - a) * along;
            let to = target + (target - from) * beyond;
            agree(&bvh, &words, &triangles, from, to)?;
        }
    }

    #[test]
    fn segments_inside_a_closed_box(
        segments in prop::collection::vec((point(0.99), point(0.99)), 64),
        block in point(0.5),
    ) {
        // A closed box with a smaller closed block inside: segments between interior points are
        // blocked only by the block, segments to outside points always by the walls.
        let mut triangles = closed_box(Vec3::splat(-1.0), Vec3::splat(1.0), 3);
        triangles.extend(closed_box(block - 0.2, block + 0.2, 1));
        let bvh = Bvh::build(&triangles);
        let words = bvh.gpu_words();
        for (from, to) in segments {
            agree(&bvh, &words, &triangles, from, to)?;
            let outside = from * 3.0 + Vec3::splat(0.01);
            if outside.abs().max_element() > 1.0 + 1e-3 && from.abs().max_element() < 0.99 {
                prop_assert!(bvh.occluded(from, outside), "{from} -> {outside}");
                prop_assert!(bvh.occluded_exact(from, outside));
            }
        }
    }
}
