//! Refitting: the same tree over moved triangles. Objects that move keep their triangles (and
//! their order), so the tree's topology can stay and only its boxes follow, bottom up: a pass
//! over the nodes instead of a build, which costs many times more (docs/visibility.md has the
//! build and refit times of the Stanford bunny).
//! The tree then grows looser as things move apart from what they were built with;
//! [`Bvh::box_cost`] says how much, and the caller rebuilds when it has grown too much.

use glam::Vec3;

use crate::build::pad;
use crate::bvh::Bvh;
use crate::triangle::Triangle;

impl Bvh {
    /// The tree over `triangles`, which must be the input of the build with its vertices moved:
    /// the same triangles in the same order. Returns false, leaving the tree as it was, when
    /// that cannot give the tree a build would: a different count, a kept triangle that is now
    /// skipped (non-finite, zero area), or a skipped one that is now kept. Occlusion answers do
    /// not depend on the tree's shape (any triangle that blocks, blocks), so they are a fresh
    /// build's.
    pub fn refit(&mut self, triangles: &[[Vec3; 3]]) -> bool {
        if triangles.len() != self.order.len() + self.skipped {
            return false;
        }
        let mut kept = vec![false; triangles.len()];
        let mut stored = Vec::with_capacity(self.order.len());
        for &input in &self.order {
            let Some(v) = triangles.get(input as usize) else {
                return false;
            };
            let Some(t) = Triangle::new(v) else {
                return false;
            };
            kept[input as usize] = true;
            stored.push((t, *v));
        }
        // A triangle the build skipped (past MAX_TRIANGLES, or degenerate) must still be skipped.
        let limit = crate::MAX_TRIANGLES;
        let skipped_now_kept = triangles
            .iter()
            .enumerate()
            .take(limit)
            .any(|(i, v)| !kept[i] && Triangle::new(v).is_some());
        if skipped_now_kept {
            return false;
        }
        for (k, (t, v)) in stored.into_iter().enumerate() {
            self.triangles[k] = t;
            self.vertices[k] = v;
        }
        // Children follow their parent in depth-first order: from the last node back, every
        // child's box is done before its parent's.
        for i in (0..self.nodes.len()).rev() {
            let node = self.nodes[i];
            let (min, max) = if node.is_leaf() {
                let range = node.first as usize..(node.first + node.count) as usize;
                self.vertices[range].iter().flatten().fold(
                    (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
                    |(lo, hi), &p| (lo.min(p), hi.max(p)),
                )
            } else {
                let (left, right) = (self.nodes[i + 1], self.nodes[node.first as usize]);
                (left.min.min(right.min), left.max.max(right.max))
            };
            self.nodes[i].min = min;
            self.nodes[i].max = max;
        }
        // The padding is the build's rule, taken again from the unpadded root box: the
        // children's boxes above were unpadded too (leaves from vertices).
        self.scale = pad(&mut self.nodes);
        true
    }

    /// The surface area of the tree's interior boxes over that of its leaves. The leaves hold
    /// their triangles tightly whatever the topology, so this says how loose the interior is: a
    /// refit that tore a subtree apart (half its triangles moved away) grows the boxes above it
    /// and with them this ratio, while moving everything alike leaves it as it was.
    pub fn box_cost(&self) -> f64 {
        let area = |min: Vec3, max: Vec3| {
            let e = (max - min).max(Vec3::ZERO).as_dvec3();
            e.x * e.y + e.y * e.z + e.z * e.x
        };
        let (mut interior, mut leaves) = (0.0, 0.0);
        for n in &self.nodes {
            if n.is_leaf() {
                leaves += area(n.min, n.max);
            } else {
                interior += area(n.min, n.max);
            }
        }
        if leaves > 0.0 && (interior / leaves).is_finite() {
            interior / leaves
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use proptest::prelude::*;

    /// A grid of small triangles with one degenerate among them (skipped).
    fn scene(offset: Vec3, moved: std::ops::Range<usize>) -> Vec<[Vec3; 3]> {
        (0..200)
            .map(|i| {
                let o = Vec3::new((i % 10) as f32, ((i / 10) % 5) as f32, (i / 50) as f32);
                let o = if moved.contains(&i) { o + offset } else { o };
                if i == 17 {
                    return [o, o, o + Vec3::X];
                }
                [o, o + Vec3::X * 0.8, o + Vec3::Y * 0.8]
            })
            .collect()
    }

    proptest! {
        /// After moving some triangles, the refitted tree answers every segment as a fresh
        /// build does, and it is a valid tree: every node's box holds its triangles.
        #[test]
        fn a_refit_answers_as_a_build(
            dx in -20f32..20.0, dy in -20f32..20.0, dz in -20f32..20.0,
            from in prop::array::uniform3(-5f32..15.0),
            to in prop::array::uniform3(-5f32..15.0),
        ) {
            let mut bvh = Bvh::build(&scene(Vec3::ZERO, 0..0));
            let moved = scene(Vec3::new(dx, dy, dz), 40..90);
            prop_assert!(bvh.refit(&moved));
            let fresh = Bvh::build(&moved);
            let (from, to) = (Vec3::from(from), Vec3::from(to));
            prop_assert_eq!(bvh.occluded(from, to), fresh.occluded(from, to));
            prop_assert_eq!(
                crate::occluded_packed(&bvh.gpu_words(), from, to),
                fresh.occluded(from, to)
            );
            for (k, t) in bvh.triangles().iter().enumerate() {
                let leaf = bvh.nodes().iter().find(|n| {
                    n.is_leaf() && (n.first..n.first + n.count).contains(&(k as u32))
                });
                let leaf = leaf.expect("every triangle is in a leaf");
                for p in [t.v0, t.v0 + t.e1, t.v0 + t.e2] {
                    prop_assert!(p.cmpge(leaf.min).all() && p.cmple(leaf.max).all());
                }
            }
        }
    }

    #[test]
    fn a_refit_that_cannot_match_a_build_is_refused() {
        let base = scene(Vec3::ZERO, 0..0);
        let mut bvh = Bvh::build(&base);
        let before = bvh.clone();
        // Another count.
        assert!(!bvh.refit(&base[..199]));
        // A kept triangle collapsed to a line.
        let mut collapsed = base.clone();
        collapsed[3] = [Vec3::ZERO, Vec3::X, Vec3::X * 2.0];
        assert!(!bvh.refit(&collapsed));
        // The skipped one grown into a real triangle.
        let mut grown = base.clone();
        grown[17] = [Vec3::ZERO, Vec3::X, Vec3::Y];
        assert!(!bvh.refit(&grown));
        assert_eq!(bvh, before, "a refused refit leaves the tree as it was");
        // The same triangles: the same tree.
        assert!(bvh.refit(&base));
        assert_eq!(bvh, before);
    }

    #[test]
    fn moving_triangles_apart_loosens_the_tree() {
        let mut bvh = Bvh::build(&scene(Vec3::ZERO, 0..0));
        let built = bvh.box_cost();
        assert!(built > 0.0);
        assert!(bvh.refit(&scene(Vec3::new(0.0, 0.0, 40.0), 0..200)));
        // All moved alike: only the padding (relative to the coordinates) differs.
        assert!(
            (bvh.box_cost() - built).abs() < 1e-3 * built,
            "all moved alike"
        );
        assert!(bvh.refit(&scene(Vec3::new(0.0, 40.0, 0.0), 40..90)));
        assert!(
            bvh.box_cost() > 1.5 * built,
            "{} vs {built}",
            bvh.box_cost()
        );
    }
}
