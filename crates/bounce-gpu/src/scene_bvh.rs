//! The visibility BVH of the objects' world triangles, for compute passes that trace shadow
//! rays (`bounce-bvh`'s packed layout). It is built on the CPU from where the objects stand
//! when a pass that binds it runs, and rebuilt only after they moved; its buffer is sized for
//! the largest tree of the scene's triangles, so a rebuild rewrites it in place and the bind
//! groups that hold it stay valid.

use crate::Gpu;
use crate::geometry::SceneBuffers;
use crate::objects::Objects;
use bounce_scene::Transform;

pub(crate) struct SceneBvh {
    pub buffer: wgpu::Buffer,
    /// The transforms the buffer's tree was built for; `None` before the first build.
    built_for: Option<Vec<Transform>>,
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
        }
    }

    /// Builds the tree for where the objects stand, unless it is built for that already.
    pub fn update(&mut self, gpu: &Gpu, objects: &Objects, scene: &SceneBuffers) {
        if self.built_for.as_ref() == Some(&objects.current) {
            return;
        }
        let bvh = bounce_bvh::Bvh::build(&objects.world_triangles(scene));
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
