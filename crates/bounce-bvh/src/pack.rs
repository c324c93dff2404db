//! The GPU layout (crate docs, "Packed layout") and a traversal that reads only it, written the
//! way the WGSL is.

use glam::Vec3;

use crate::STACK_SIZE;
use crate::bvh::Bvh;
use crate::triangle::{Segment, Triangle};

/// A u32 as the f32 with its bits, as the shader's `bitcast<u32>` reads it back.
fn bits(u: u32) -> f32 {
    f32::from_bits(u)
}

fn xyz(word: [f32; 4]) -> Vec3 {
    Vec3::new(word[0], word[1], word[2])
}

impl Bvh {
    /// The tree as `vec4<f32>` words: the header, two words per node, three per triangle (see the
    /// crate docs). Never empty: an empty tree is its header alone.
    pub fn gpu_words(&self) -> Vec<[f32; 4]> {
        // In range: the build keeps at most MAX_TRIANGLES triangles, so counts and word offsets
        // (< 1 + 4 * MAX_TRIANGLES + 3 * MAX_TRIANGLES) fit in a u32.
        let node_count = self.nodes.len() as u32;
        let triangle_count = self.triangles.len() as u32;
        let mut words = Vec::with_capacity(1 + 2 * self.nodes.len() + 3 * self.triangles.len());
        words.push([
            bits(node_count),
            bits(triangle_count),
            bits(1 + 2 * node_count),
            bits(0),
        ]);
        for node in &self.nodes {
            words.push(node.min.extend(bits(node.first)).to_array());
            words.push(node.max.extend(bits(node.count)).to_array());
        }
        for tri in &self.triangles {
            words.push(tri.v0.extend(0.0).to_array());
            words.push(tri.e1.extend(0.0).to_array());
            words.push(tri.e2.extend(0.0).to_array());
        }
        words
    }
}

/// [`Bvh::occluded`] computed from [`Bvh::gpu_words`] alone, statement for statement what the
/// WGSL does (the crate docs list it). Malformed words never panic or loop: a read past the end
/// ends the search with `false` (the shader's reads are clamped by robust buffer access
/// instead), the stack never grows past 32 entries, and at most `node_count` nodes are visited.
pub fn occluded_packed(words: &[[f32; 4]], from: Vec3, to: Vec3) -> bool {
    let Some(header) = words.first() else {
        return false;
    };
    let node_count = header[0].to_bits();
    let tri_off = header[2].to_bits() as usize;
    if node_count == 0 {
        return false;
    }
    let Some(segment) = Segment::new(from, to) else {
        return false;
    };
    let word = |index: usize| words.get(index).copied();
    let mut stack = [0u32; STACK_SIZE];
    let mut len = 1;
    let mut visits = 0;
    while len > 0 && visits < node_count {
        visits += 1;
        len -= 1;
        let n = stack[len] as usize;
        let (Some(a), Some(b)) = (word(1 + 2 * n), word(2 + 2 * n)) else {
            return false;
        };
        if !segment.hits_box(xyz(a), xyz(b)) {
            continue;
        }
        let (first, count) = (a[3].to_bits(), b[3].to_bits());
        if count > 0 {
            for t in first as usize..first as usize + count as usize {
                let w = tri_off + 3 * t;
                let (Some(v0), Some(e1), Some(e2)) = (word(w), word(w + 1), word(w + 2)) else {
                    return false;
                };
                let tri = Triangle {
                    v0: xyz(v0),
                    e1: xyz(e1),
                    e2: xyz(e2),
                };
                if segment.hits_triangle(&tri) {
                    return true;
                }
            }
        } else if len + 2 <= STACK_SIZE {
            stack[len] = first;
            stack[len + 1] = n as u32 + 1;
            len += 2;
        }
    }
    false
}
