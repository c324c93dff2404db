//! Binned SAH construction: deterministic, in place over one array of triangle records.

use glam::{DVec3, Vec3};

use crate::bvh::{Bvh, Node};
use crate::triangle::Triangle;
use crate::{BOX_PAD, LEAF_SIZE, MAX_DEPTH, MAX_TRIANGLES};

/// Bins per axis over the centroid bounds.
const BINS: usize = 16;

/// A kept triangle while building: its box, the centre of that box (f64, so that the binning
/// arithmetic never overflows) and where it came from.
#[derive(Debug, Clone, Copy)]
struct Item {
    min: Vec3,
    max: Vec3,
    centroid: DVec3,
    input: u32,
    triangle: Triangle,
}

#[derive(Debug, Clone, Copy)]
struct Bounds {
    min: Vec3,
    max: Vec3,
}

impl Bounds {
    const EMPTY: Self = Self {
        min: Vec3::INFINITY,
        max: Vec3::NEG_INFINITY,
    };

    fn grow(&mut self, item: &Item) {
        self.min = self.min.min(item.min);
        self.max = self.max.max(item.max);
    }

    fn union(self, other: Self) -> Self {
        Self {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// Half the surface area, in f64 (the SAH only compares them).
    fn half_area(&self) -> f64 {
        let e = (self.max.as_dvec3() - self.min.as_dvec3()).max(DVec3::ZERO);
        e.x * e.y + e.y * e.z + e.z * e.x
    }
}

impl Bvh {
    /// Builds the tree over `triangles`, skipping those with a non-finite vertex or edge or zero
    /// area (see [`Bvh::skipped`]). Binned SAH over 16 bins of the centroid bounds on each axis,
    /// leaves of at most [`LEAF_SIZE`] triangles except at [`MAX_DEPTH`], where a node becomes a
    /// leaf whatever its size. Deterministic: the same input gives the same tree.
    pub fn build(triangles: &[[Vec3; 3]]) -> Bvh {
        let mut items = Vec::with_capacity(triangles.len().min(MAX_TRIANGLES));
        for (input, v) in triangles.iter().enumerate().take(MAX_TRIANGLES) {
            if let Some(triangle) = Triangle::new(v) {
                let (min, max) = (v[0].min(v[1]).min(v[2]), v[0].max(v[1]).max(v[2]));
                items.push(Item {
                    min,
                    max,
                    centroid: (min.as_dvec3() + max.as_dvec3()) * 0.5,
                    // In range: MAX_TRIANGLES < 2^32.
                    input: input as u32,
                    triangle,
                });
            }
        }
        let mut builder = Builder {
            items,
            nodes: Vec::new(),
            depth: 0,
        };
        if !builder.items.is_empty() {
            builder.node(0, builder.items.len(), 1);
        }
        let scale = pad(&mut builder.nodes);
        Bvh {
            nodes: builder.nodes,
            triangles: builder.items.iter().map(|item| item.triangle).collect(),
            vertices: builder
                .items
                .iter()
                .map(|item| triangles[item.input as usize])
                .collect(),
            order: builder.items.iter().map(|item| item.input).collect(),
            skipped: triangles.len() - builder.items.len(),
            depth: builder.depth,
            scale,
        }
    }
}

/// Widens every box by `BOX_PAD` times the largest coordinate magnitude of the root box, so
/// that rounding in the f32 slab test (and the GPU's less exact division) cannot cull a triangle
/// the triangle test hits; returns that magnitude after padding.
pub(crate) fn pad(nodes: &mut [Node]) -> f32 {
    let Some(root) = nodes.first() else {
        return 0.0;
    };
    let pad = root.min.abs().max(root.max.abs()).max_element() * BOX_PAD;
    for node in nodes.iter_mut() {
        node.min -= pad;
        node.max += pad;
    }
    nodes
        .first()
        .map_or(0.0, |root| root.min.abs().max(root.max.abs()).max_element())
}

struct Builder {
    items: Vec<Item>,
    nodes: Vec<Node>,
    depth: usize,
}

impl Builder {
    /// Appends the subtree over `items[start..end]` (non-empty) at `level` (the root is 1) and
    /// returns its index. Leaves point into `items`, whose order at the end is the leaf order.
    fn node(&mut self, start: usize, end: usize, level: usize) -> u32 {
        let index = self.nodes.len();
        let mut bounds = Bounds::EMPTY;
        for item in &self.items[start..end] {
            bounds.grow(item);
        }
        // In range: at most 2 * MAX_TRIANGLES nodes and MAX_TRIANGLES triangles.
        self.nodes.push(Node {
            min: bounds.min,
            max: bounds.max,
            first: start as u32,
            count: (end - start) as u32,
        });
        self.depth = self.depth.max(level);
        if end - start > LEAF_SIZE && level < MAX_DEPTH {
            let mid = self.split(start, end);
            self.node(start, mid, level + 1);
            let right = self.node(mid, end, level + 1);
            self.nodes[index].first = right;
            self.nodes[index].count = 0;
        }
        index as u32
    }

    /// Reorders `items[start..end]` (more than one) into two non-empty halves and returns where
    /// the second begins: the cheapest binned SAH split, or the middle when every centroid is the
    /// same point (nothing to bin).
    fn split(&mut self, start: usize, end: usize) -> usize {
        let items = &mut self.items[start..end];
        let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
        for item in items.iter() {
            lo = lo.min(item.centroid);
            hi = hi.max(item.centroid);
        }
        let extent = hi - lo;
        // The bin of a centroid on an axis; the largest centroid lands in the last bin, the
        // smallest in the first, so a split between them always leaves both sides non-empty.
        let bin = |c: DVec3, axis: usize| {
            let b = ((c[axis] - lo[axis]) * (BINS as f64 / extent[axis])) as usize;
            b.min(BINS - 1)
        };
        let mut best: Option<(f64, usize, usize)> = None;
        for axis in 0..3 {
            if extent[axis] <= 0.0 {
                continue;
            }
            let mut counts = [0usize; BINS];
            let mut boxes = [Bounds::EMPTY; BINS];
            for item in items.iter() {
                let b = bin(item.centroid, axis);
                counts[b] += 1;
                boxes[b].grow(item);
            }
            // Right-to-left sweep first, then left to right: cost of splitting before bin s.
            let mut right_cost = [0.0f64; BINS];
            let (mut acc, mut n) = (Bounds::EMPTY, 0usize);
            for s in (1..BINS).rev() {
                acc = acc.union(boxes[s]);
                n += counts[s];
                right_cost[s] = if n > 0 {
                    acc.half_area() * n as f64
                } else {
                    -1.0
                };
            }
            let (mut acc, mut n) = (Bounds::EMPTY, 0usize);
            for s in 1..BINS {
                acc = acc.union(boxes[s - 1]);
                n += counts[s - 1];
                if n == 0 || right_cost[s] < 0.0 {
                    continue;
                }
                let cost = acc.half_area() * n as f64 + right_cost[s];
                if best.is_none_or(|(c, _, _)| cost < c) {
                    best = Some((cost, axis, s));
                }
            }
        }
        let Some((_, axis, s)) = best else {
            return start + items.len() / 2;
        };
        let mut mid = 0;
        for j in 0..items.len() {
            if bin(items[j].centroid, axis) < s {
                items.swap(mid, j);
                mid += 1;
            }
        }
        start + mid
    }
}
