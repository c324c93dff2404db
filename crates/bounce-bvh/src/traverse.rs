//! Any-hit traversal of the tree, in f32 (the shader's algorithm) and in f64 (exact visibility).

use glam::Vec3;

use crate::bvh::{Bvh, Node};
use crate::triangle::{ExactSegment, Segment};
use crate::{EXACT_PAD, STACK_SIZE};

impl Bvh {
    /// Whether a triangle blocks the open segment from `from` to `to`: a hit at a parameter `t`
    /// in `(T_MIN, T_MAX)` along `d = to - from`, so a segment whose ends lie on surfaces is not
    /// blocked by those surfaces. f32, the algorithm of the crate docs in the order of operations
    /// the WGSL follows. A non-finite `from`, `to` or `to - from` is never blocked.
    pub fn occluded(&self, from: Vec3, to: Vec3) -> bool {
        let Some(segment) = Segment::new(from, to) else {
            return false;
        };
        self.any_hit(
            |node| segment.hits_box(node.min, node.max),
            |t| segment.hits_triangle(&self.triangles[t]),
        )
    }

    /// [`Bvh::occluded`] in f64: each triangle is tested in f64 from its f32 input vertices, and
    /// the boxes, tested in f64 too, are widened by `EXACT_PAD` times the scene's and the
    /// segment's largest coordinate so that their rounding never culls a hit. The reference's
    /// exact visibility. A non-finite `from` or `to` is never blocked.
    pub fn occluded_exact(&self, from: Vec3, to: Vec3) -> bool {
        let Some(segment) = ExactSegment::new(from, to) else {
            return false;
        };
        let magnitude = from.abs().max(to.abs()).max_element().max(self.scale);
        let pad = f64::from(magnitude) * EXACT_PAD;
        self.any_hit(
            |node| segment.hits_box(node.min.as_dvec3(), node.max.as_dvec3(), pad),
            |t| segment.hits_triangle(&self.vertices[t]),
        )
    }

    /// Depth-first over an explicit stack of node indices: a node whose box is hit pushes its
    /// right child, then its left (popped first); a leaf's triangles are tested in order and the
    /// first hit ends the search.
    fn any_hit(
        &self,
        hits_box: impl Fn(&Node) -> bool,
        hits_triangle: impl Fn(usize) -> bool,
    ) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let mut stack = [0u32; STACK_SIZE];
        let mut len = 1;
        while len > 0 {
            len -= 1;
            let index = stack[len] as usize;
            let node = &self.nodes[index];
            if !hits_box(node) {
                continue;
            }
            if node.is_leaf() {
                let first = node.first as usize;
                if (first..first + node.count as usize).any(&hits_triangle) {
                    return true;
                }
            } else if len + 2 <= STACK_SIZE {
                // Always room: a path holds at most MAX_DEPTH nodes, the stack at most that many.
                stack[len] = node.first;
                stack[len + 1] = index as u32 + 1;
                len += 2;
            }
        }
        false
    }
}
