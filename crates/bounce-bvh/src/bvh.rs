//! The tree itself: nodes in depth-first order and the triangles in leaf order.

use glam::Vec3;

use crate::triangle::Triangle;

/// One node: a box (padded, see the crate docs) and either two children or a run of triangles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    pub min: Vec3,
    pub max: Vec3,
    /// Interior node (`count == 0`): the index of its right child (its left child is the next
    /// node). Leaf: the index of its first triangle.
    pub first: u32,
    /// The number of triangles of a leaf; 0 for an interior node.
    pub count: u32,
}

impl Node {
    pub fn is_leaf(&self) -> bool {
        self.count > 0
    }
}

/// A bounding volume hierarchy over triangles, for segment occlusion (see the crate docs).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Bvh {
    pub(crate) nodes: Vec<Node>,
    /// The f32 triangles the traversal (and the GPU) tests, in leaf order.
    pub(crate) triangles: Vec<Triangle>,
    /// The input vertices of the same triangles, for the f64 test.
    pub(crate) vertices: Vec<[Vec3; 3]>,
    /// The input index of each triangle, in leaf order.
    pub(crate) order: Vec<u32>,
    pub(crate) skipped: usize,
    pub(crate) depth: usize,
    /// The largest coordinate magnitude of the padded root box: the scale of the f64 box padding.
    pub(crate) scale: f32,
}

impl Bvh {
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The triangles kept (the input less the skipped ones).
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The input triangles left out: a non-finite vertex or edge, zero area, or past
    /// [`crate::MAX_TRIANGLES`].
    pub fn skipped(&self) -> usize {
        self.skipped
    }

    /// The number of nodes on the longest root-to-leaf path: 0 when empty, 1 for a single leaf,
    /// at most [`crate::MAX_DEPTH`].
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// The nodes, root first, depth-first.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The triangles as stored (`v0`, `e1`, `e2`), in leaf order.
    pub fn triangles(&self) -> &[Triangle] {
        &self.triangles
    }

    /// For each triangle in leaf order, its index in the input of [`Bvh::build`] (to find a
    /// hit triangle's material, say).
    pub fn input_indices(&self) -> &[u32] {
        &self.order
    }
}
