//! The shape of the tree: what is skipped, leaf sizes, depth bounds, determinism, the packed
//! layout word by word.

mod support;

use std::collections::BTreeSet;

use bounce_bvh::{Bvh, LEAF_SIZE, MAX_DEPTH, occluded_packed};
use glam::Vec3;
use support::{brute_force, quad, terrain};

/// Every triangle appears in exactly one leaf, the depth-first layout holds (left child next,
/// right child after the whole left subtree), and the recorded depth is the real one.
fn check_tree(bvh: &Bvh) -> usize {
    fn walk(
        bvh: &Bvh,
        n: usize,
        level: usize,
        seen: &mut Vec<usize>,
        deepest: &mut usize,
    ) -> usize {
        let node = bvh.nodes()[n];
        *deepest = (*deepest).max(level);
        if node.is_leaf() {
            seen.extend(node.first as usize..(node.first + node.count) as usize);
            return n + 1;
        }
        let after_left = walk(bvh, n + 1, level + 1, seen, deepest);
        assert_eq!(
            node.first as usize, after_left,
            "node {n}: right child after the left subtree"
        );
        walk(bvh, after_left, level + 1, seen, deepest)
    }
    let (mut seen, mut deepest) = (Vec::new(), 0);
    if bvh.node_count() > 0 {
        assert_eq!(walk(bvh, 0, 1, &mut seen, &mut deepest), bvh.node_count());
    }
    seen.sort_unstable();
    assert_eq!(seen, (0..bvh.triangle_count()).collect::<Vec<_>>());
    assert_eq!(bvh.depth(), deepest);
    deepest
}

#[test]
fn an_empty_input_has_no_nodes_and_blocks_nothing() {
    let bvh = Bvh::build(&[]);
    assert_eq!(
        (
            bvh.node_count(),
            bvh.triangle_count(),
            bvh.skipped(),
            bvh.depth()
        ),
        (0, 0, 0, 0)
    );
    assert!(!bvh.occluded(Vec3::ZERO, Vec3::ONE));
    assert!(!bvh.occluded_exact(Vec3::ZERO, Vec3::ONE));
    let words = bvh.gpu_words();
    assert_eq!(words.len(), 1, "the header alone");
    assert_eq!(words[0].map(f32::to_bits), [0, 0, 1, 0]);
    assert!(!occluded_packed(&words, Vec3::ZERO, Vec3::ONE));
    assert!(!occluded_packed(&[], Vec3::ZERO, Vec3::ONE));
}

#[test]
fn degenerate_and_non_finite_triangles_are_skipped_and_counted() {
    let good = quad(Vec3::new(-1.0, -1.0, 0.0), Vec3::X * 2.0, Vec3::Y * 2.0);
    let input = [
        good[0],
        [Vec3::ZERO, Vec3::X, Vec3::X * 3.0], // collinear
        [Vec3::ONE, Vec3::ONE, Vec3::ZERO],   // two vertices coincide
        [Vec3::NAN, Vec3::X, Vec3::Y],        // NaN vertex
        [Vec3::ZERO, Vec3::new(f32::INFINITY, 0.0, 0.0), Vec3::Y],
        good[1],
    ];
    let bvh = Bvh::build(&input);
    assert_eq!((bvh.triangle_count(), bvh.skipped()), (2, 4));
    let mut indices = bvh.input_indices().to_vec();
    indices.sort_unstable();
    assert_eq!(indices, [0, 5]);
    // The kept quad still blocks, and nothing blocks beside it.
    assert!(bvh.occluded(Vec3::new(0.5, 0.5, -1.0), Vec3::new(0.5, 0.5, 1.0)));
    assert!(!bvh.occluded(Vec3::new(2.0, 0.0, -1.0), Vec3::new(2.0, 0.0, 1.0)));
    check_tree(&bvh);
}

#[test]
fn a_large_mesh_has_small_leaves_and_a_bounded_depth() {
    let triangles = terrain(160);
    assert_eq!(triangles.len(), 51_200);
    let bvh = Bvh::build(&triangles);
    assert_eq!(bvh.skipped(), 0);
    let depth = check_tree(&bvh);
    assert!(depth <= MAX_DEPTH, "depth {depth}");
    // No tree with leaves of 4 is shallower than 1 + log2(51200 / 4) = 14.6 levels; this one is
    // below MAX_DEPTH, so no leaf was forced and every leaf is small.
    assert!((15..MAX_DEPTH).contains(&depth), "depth {depth}");
    assert!(bvh.nodes().iter().all(|n| n.count as usize <= LEAF_SIZE));
    // Spot checks against the loop over all triangles.
    for k in 0..200 {
        let a = Vec3::new((k as f32 * 0.37).sin(), (k as f32 * 0.71).cos(), 0.5);
        let b = Vec3::new(
            (k as f32 * 0.13).cos(),
            (k as f32 * 0.29).sin(),
            -0.5 + 0.006 * k as f32,
        );
        assert_eq!(
            bvh.occluded(a, b),
            brute_force(&triangles, a, b),
            "segment {k}"
        );
    }
}

#[test]
fn triangles_sharing_one_centroid_still_split_into_small_leaves() {
    // 1000 triangles rotated about one point: nothing to bin, so the build halves the list.
    let triangles: Vec<[Vec3; 3]> = (0..1000)
        .map(|k| {
            let a = k as f32 * 0.01;
            let (u, v) = (
                Vec3::new(a.cos(), a.sin(), 0.0),
                Vec3::new(-a.sin(), a.cos(), 0.3),
            );
            [u, v, -u - v]
        })
        .collect();
    let bvh = Bvh::build(&triangles);
    let depth = check_tree(&bvh);
    assert!(depth <= MAX_DEPTH);
    assert!(bvh.nodes().iter().all(|n| n.count as usize <= LEAF_SIZE));
    assert_eq!(bvh.triangle_count(), 1000);
}

#[test]
fn a_chain_that_binning_cannot_balance_is_cut_at_max_depth() {
    // Similar triangles of size x = 12^k side by side in z = 0: the largest centroid alone in
    // the last bin, the next in bin 1, the rest in bin 0, and SAH peels off the largest each
    // time, a chain of 33 levels without the forced leaf.
    let sizes: Vec<f32> = (-17..=18).map(|k| 12f32.powi(k)).collect();
    let triangles: Vec<[Vec3; 3]> = sizes
        .iter()
        .map(|&x| {
            [
                Vec3::new(x, 0.0, 0.0),
                Vec3::new(2.0 * x, 0.0, 0.0),
                Vec3::new(x, x, 0.0),
            ]
        })
        .collect();
    let bvh = Bvh::build(&triangles);
    let depth = check_tree(&bvh);
    assert_eq!(depth, MAX_DEPTH);
    assert!(
        bvh.nodes().iter().any(|n| n.count as usize > LEAF_SIZE),
        "the forced leaf"
    );
    // Every triangle is still found, those in the forced leaf included, by a segment through it
    // alone (at x = 1.2 size, the others span [12^j, 2 * 12^j]). The f32 test misses the
    // extremes (det = size^3 leaves [1e-30, f32::MAX]); it still agrees with the loop.
    let words = bvh.gpu_words();
    for (k, &x) in sizes.iter().enumerate() {
        let (a, b) = (
            Vec3::new(1.2 * x, 0.2 * x, -0.5 * x),
            Vec3::new(1.2 * x, 0.2 * x, 0.5 * x),
        );
        assert!(bvh.occluded_exact(a, b), "triangle {k}");
        let expected = brute_force(&triangles, a, b);
        assert_eq!(bvh.occluded(a, b), expected, "triangle {k}");
        assert_eq!(occluded_packed(&words, a, b), expected, "triangle {k}");
        if (1e-9..1e12).contains(&x) {
            assert!(expected, "triangle {k}");
        }
        // Beside it, in the gap to the next: nothing.
        let (c, d) = (a.with_x(3.0 * x), b.with_x(3.0 * x));
        assert!(
            !bvh.occluded(c, d) && !bvh.occluded_exact(c, d),
            "beside triangle {k}"
        );
    }
}

#[test]
fn the_build_is_deterministic() {
    let triangles = terrain(40);
    assert_eq!(Bvh::build(&triangles), Bvh::build(&triangles));
}

#[test]
fn packed_words_follow_the_layout() {
    let triangles = terrain(12);
    let bvh = Bvh::build(&triangles);
    let words = bvh.gpu_words();
    let (nodes, tris) = (bvh.node_count(), bvh.triangle_count());
    let tri_off = 1 + 2 * nodes;
    assert_eq!(words.len(), tri_off + 3 * tris);
    assert_eq!(
        words[0].map(f32::to_bits),
        [nodes as u32, tris as u32, tri_off as u32, 0]
    );
    for (n, node) in bvh.nodes().iter().enumerate() {
        let (a, b) = (words[1 + 2 * n], words[2 + 2 * n]);
        assert_eq!([a[0], a[1], a[2]], node.min.to_array());
        assert_eq!([b[0], b[1], b[2]], node.max.to_array());
        assert_eq!((a[3].to_bits(), b[3].to_bits()), (node.first, node.count));
    }
    let mut inputs = BTreeSet::new();
    for (t, tri) in bvh.triangles().iter().enumerate() {
        let w = tri_off + 3 * t;
        assert_eq!(words[w], tri.v0.extend(0.0).to_array());
        assert_eq!(words[w + 1], tri.e1.extend(0.0).to_array());
        assert_eq!(words[w + 2], tri.e2.extend(0.0).to_array());
        // The stored triangle is the input triangle it maps back to, edges formed in f32.
        let input = triangles[bvh.input_indices()[t] as usize];
        assert_eq!(
            (tri.v0, tri.e1, tri.e2),
            (input[0], input[1] - input[0], input[2] - input[0])
        );
        inputs.insert(bvh.input_indices()[t]);
    }
    assert_eq!(inputs.len(), tris);
    // Each box holds its triangles' vertices (boxes are padded outward, never inward).
    for node in bvh.nodes().iter().filter(|n| n.is_leaf()) {
        for tri in &bvh.triangles()[node.first as usize..(node.first + node.count) as usize] {
            for v in [tri.v0, tri.v0 + tri.e1, tri.v0 + tri.e2] {
                assert!(v.cmpge(node.min).all() && v.cmple(node.max).all());
            }
        }
    }
}

#[test]
fn malformed_words_neither_panic_nor_hang() {
    let bvh = Bvh::build(&terrain(4));
    let mut words = bvh.gpu_words();
    let (a, b) = (Vec3::new(0.1, 0.1, 1.0), Vec3::new(0.1, 0.1, -1.0));
    assert!(occluded_packed(&words, a, b));
    // Truncated: reads past the end end the search.
    assert!(!occluded_packed(&words[..3], a, b));
    // The root's right child pointing at the root: a cycle, bounded by the visit count.
    words[1][3] = f32::from_bits(0);
    let _ = occluded_packed(&words, a, b);
}
