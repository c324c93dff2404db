//! Phase 7: map logical textures onto physical ones, reusing a texture whose last use is over.
//!
//! wgpu has no memory aliasing, so reuse is of whole textures with equal descriptors.

use crate::Format;
use crate::handles::{IdVec, PhysicalId, ResourceId, StepId};
use crate::lifetime::Lifetime;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TextureDesc {
    pub format: Format,
    pub width: u32,
    pub height: u32,
    /// 1, or 6 for a cube.
    pub layers: u32,
}

impl TextureDesc {
    /// Saturating: two u32 sides of 16-byte texels can exceed u64 (`--size 4294967295x4294967295`
    /// panicked with an overflow here); such a texture is refused by the device anyway.
    pub fn bytes(&self) -> u64 {
        u64::from(self.width)
            .saturating_mul(u64::from(self.height))
            .saturating_mul(u64::from(self.layers))
            .saturating_mul(self.format.bytes_per_texel())
    }
}

/// What [`assign`] returns: the physical texture of each logical one, and the physical
/// descriptors.
pub type Assignment = (
    IdVec<ResourceId, Option<PhysicalId>>,
    IdVec<PhysicalId, TextureDesc>,
);

/// `requests[r]` is the descriptor and lifetime of logical texture `r` (or `None` if unused);
/// returns the physical texture of each and the physical descriptors. Textures are placed in order
/// of first use; ties by their index, so the assignment is deterministic.
pub fn assign(
    requests: &IdVec<ResourceId, Option<(TextureDesc, Lifetime)>>,
    reuse: bool,
) -> Assignment {
    assign_with(requests, reuse, &IdVec::new())
}

/// Like [`assign`], but a texture marked in `exclusive` (a persistent texture, whose contents
/// must survive to the next frame) neither takes a freed texture nor hands its own to another.
pub fn assign_with(
    requests: &IdVec<ResourceId, Option<(TextureDesc, Lifetime)>>,
    reuse: bool,
    exclusive: &IdVec<ResourceId, bool>,
) -> Assignment {
    let exclusive = |i: ResourceId| exclusive.get(i).copied().unwrap_or(false);
    let mut order: Vec<ResourceId> = requests.ids().filter(|&i| requests[i].is_some()).collect();
    order.sort_by_key(|&i| requests[i].map(|(_, l)| (l.first, i)));

    // Descriptor, last use so far (`None`: held by an exclusive texture for good).
    let mut physical: IdVec<PhysicalId, (TextureDesc, Option<StepId>)> = IdVec::new();
    let mut assignment = IdVec::filled(None, requests.len());
    for i in order {
        let Some((desc, life)) = requests[i] else {
            continue;
        };
        let held = (!exclusive(i)).then_some(life.last);
        let free = (reuse && !exclusive(i))
            .then(|| {
                physical.position(|(d, last)| *d == desc && last.is_some_and(|l| l < life.first))
            })
            .flatten();
        let slot = match free {
            Some(slot) => {
                physical[slot].1 = held;
                slot
            }
            None => physical.push((desc, held)),
        };
        assignment[i] = Some(slot);
    }
    (assignment, physical.into_iter().map(|(d, _)| d).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The physical index of each request, as plain numbers.
    fn slots(assignment: &IdVec<ResourceId, Option<PhysicalId>>) -> Vec<Option<usize>> {
        assignment
            .iter()
            .map(|a| a.map(PhysicalId::index))
            .collect()
    }

    fn tex(format: Format, first: usize, last: usize) -> Option<(TextureDesc, Lifetime)> {
        Some((
            TextureDesc {
                format,
                width: 4,
                height: 4,
                layers: 1,
            },
            Lifetime {
                first: StepId::new(first),
                last: StepId::new(last),
            },
        ))
    }

    #[test]
    fn reuses_only_equal_descriptors_after_the_last_use() {
        let requests = IdVec::from(vec![
            tex(Format::Rgba16Float, 0, 1), // a
            tex(Format::Rgba16Float, 1, 2), // b overlaps a at step 1: new texture
            tex(Format::Rgba16Float, 2, 3), // c starts after a ended: takes a's texture
            tex(Format::Rgba8Unorm, 3, 4),  // d: other format, new texture
            None,
            tex(Format::Rgba16Float, 4, 4), // e: both free again; the first one is taken
        ]);
        let (assignment, physical) = assign(&requests, true);
        assert_eq!(
            slots(&assignment),
            [Some(0), Some(1), Some(0), Some(2), None, Some(0)]
        );
        assert_eq!(physical.len(), 3);
        let (assignment, physical) = assign(&requests, false);
        assert_eq!(
            slots(&assignment),
            [Some(0), Some(1), Some(2), Some(3), None, Some(4)]
        );
        assert_eq!(physical.len(), 5);
    }

    #[test]
    fn an_exclusive_texture_neither_takes_nor_gives() {
        let requests = IdVec::from(vec![
            tex(Format::Rgba16Float, 0, 1), // a
            tex(Format::Rgba16Float, 2, 3), // b, exclusive: would take a's texture
            tex(Format::Rgba16Float, 4, 4), // c: would take a's or b's; only a's is free
        ]);
        let exclusive = IdVec::from(vec![false, true, false]);
        let (assignment, physical) = assign_with(&requests, true, &exclusive);
        assert_eq!(slots(&assignment), [Some(0), Some(1), Some(0)]);
        assert_eq!(physical.len(), 2);
        // Exclusive a: b and c share the second texture, a keeps its own.
        let exclusive = IdVec::from(vec![true, false, false]);
        let (assignment, _) = assign_with(&requests, true, &exclusive);
        assert_eq!(slots(&assignment), [Some(0), Some(1), Some(1)]);
    }
}
