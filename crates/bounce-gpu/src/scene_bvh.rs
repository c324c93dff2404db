//! The visibility BVH of the objects' world triangles, for compute passes that trace shadow
//! rays (`bounce-bvh`'s packed layout). It is built on the CPU from where the objects stand
//! when a pass that binds it runs. After objects moved it is refitted (the same tree, its boxes
//! following the triangles: a pass over the nodes instead of a build), until the refits have
//! loosened it to [`REBUILD_AT`] times its built looseness ([`bounce_bvh::Bvh::box_cost`]), when
//! it is built again. Either way its answers are a fresh build's. Its buffer is sized for the
//! largest tree of the scene's triangles, so an update rewrites it in place and the bind groups
//! that hold it stay valid.

use crate::Gpu;
use crate::geometry::SceneBuffers;
use crate::objects::Objects;
use bounce_scene::Transform;

/// A refitted tree is built again once its interior boxes are this many times as loose as
/// when it was built: the traversal's cost grows with them, and a build (docs/visibility.md
/// times one against a refit) is then worth it.
pub const REBUILD_AT: f64 = 1.5;

pub(crate) struct SceneBvh {
    pub buffer: wgpu::Buffer,
    /// The transforms the buffer's tree is for; `None` before the first build.
    built_for: Option<Vec<Transform>>,
    /// The tree, to refit, and its box cost when it was built.
    tree: Option<(bounce_bvh::Bvh, f64)>,
    /// Updates so far that rebuilt and that refitted (tests, measurements).
    pub builds: u64,
    pub refits: u64,
}

/// The most `vec4` words a tree of `triangles` triangles packs into: the header, at most
/// `2n - 1` nodes of two words, three words per triangle.
fn capacity_words(triangles: usize) -> usize {
    let n = triangles.min(bounce_bvh::MAX_TRIANGLES);
    1 + 2 * (2 * n).saturating_sub(1) + 3 * n
}

impl SceneBvh {
    pub fn new(gpu: &Gpu, triangles: usize) -> SceneBvh {
        let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("scene bvh"),
            size: (capacity_words(triangles) * 16) as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            // Zeros: a header of no nodes, an empty tree, until the first build.
            mapped_at_creation: false,
        });
        SceneBvh {
            buffer,
            built_for: None,
            tree: None,
            builds: 0,
            refits: 0,
        }
    }

    /// The tree for where the objects stand, unless it is for that already: refitted if there
    /// is one to refit and it stays tight enough, else built.
    pub fn update(&mut self, gpu: &Gpu, objects: &Objects, scene: &SceneBuffers) {
        if self.built_for.as_ref() == Some(&objects.current) {
            return;
        }
        let triangles = objects.world_triangles(scene);
        let refitted = match &mut self.tree {
            Some((tree, built)) => tree.refit(&triangles) && tree.box_cost() <= REBUILD_AT * *built,
            None => false,
        };
        if refitted {
            self.refits += 1;
        } else {
            let tree = bounce_bvh::Bvh::build(&triangles);
            let cost = tree.box_cost();
            self.tree = Some((tree, cost));
            self.builds += 1;
        }
        let Some((bvh, _)) = &self.tree else {
            return;
        };
        let words = bvh.gpu_words();
        let bytes: &[u8] = bytemuck::cast_slice(&words);
        if bytes.len() as u64 <= self.buffer.size() {
            gpu.queue.write_buffer(&self.buffer, 0, bytes);
        } else {
            // Cannot happen (capacity_words bounds every tree); an empty tree rather than a
            // truncated one keeps the shader's reads in range.
            log::error!("scene bvh of {} bytes exceeds its buffer", bytes.len());
            gpu.queue.write_buffer(&self.buffer, 0, &[0u8; 16]);
        }
        self.built_for = Some(objects.current.clone());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn every_tree_fits_its_capacity() {
        for n in [0usize, 1, 2, 3, 7, 100, 1000] {
            let triangles: Vec<[Vec3; 3]> = (0..n)
                .map(|i| {
                    let o = Vec3::new(i as f32 * 0.37, (i % 7) as f32, (i % 3) as f32);
                    [o, o + Vec3::X, o + Vec3::Y]
                })
                .collect();
            let words = bounce_bvh::Bvh::build(&triangles).gpu_words().len();
            assert!(words <= capacity_words(n), "{n}: {words} words");
        }
    }
}
