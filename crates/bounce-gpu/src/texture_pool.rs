//! Textures kept between plans, keyed by descriptor and usage. A renderer takes the textures
//! its plan needs out of the pool (so two live renderers never share one) and gives them back
//! when it is dropped, each with the record of what it holds ([`crate::change`]'s content tags).

use crate::allocate::TextureViews;
use bounce_graph::TextureDesc;

/// What a texture is interchangeable by.
pub type TextureKey = (TextureDesc, wgpu::TextureUsages);

/// A texture a renderer holds: the texture, its views, and what it was allocated as.
pub struct Leased {
    pub key: TextureKey,
    pub texture: wgpu::Texture,
    pub views: TextureViews,
    /// The logical textures living in it in the plan that holds it (joined names): a later
    /// plan prefers the texture that held the same names, which is the one whose contents it
    /// can keep.
    pub names: String,
}

struct Pooled {
    leased: Leased,
    /// What it holds (`None`: unknown).
    content: Option<u64>,
    used: u64,
}

#[derive(Default)]
pub struct TexturePool {
    free: Vec<Pooled>,
}

impl TexturePool {
    /// A free texture of `key`, preferring one that held `names`; with what it holds.
    pub fn take(&mut self, key: &TextureKey, names: &str) -> Option<(Leased, Option<u64>)> {
        let same = |p: &Pooled| p.leased.key == *key;
        let i = self
            .free
            .iter()
            .position(|p| same(p) && p.leased.names == names)
            .or_else(|| self.free.iter().position(same))?;
        let p = self.free.swap_remove(i);
        // A content tag is a hash of how the contents were computed, not of which resource
        // they were: it stays valid whoever takes the texture.
        Some((p.leased, p.content))
    }

    /// Gives a texture back, last used by generation `used`.
    pub fn give(&mut self, leased: Leased, content: Option<u64>, used: u64) {
        self.free.push(Pooled {
            leased,
            content,
            used,
        });
    }

    /// Drops the free textures the last `keep` plans did not use.
    pub fn trim(&mut self, now: u64, keep: u64) {
        self.free.retain(|p| p.used + keep > now);
    }

    pub fn len(&self) -> usize {
        self.free.len()
    }

    pub fn is_empty(&self) -> bool {
        self.free.is_empty()
    }
}
