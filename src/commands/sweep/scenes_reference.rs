//! The scenes axis's reference: the seed pipeline's whole-map gather (`--pipeline
//! pipelines/rsm.ron --set rsm.sampler=whole --view indirect`) rendered on the GPU, in-process,
//! at the axis's output size and RSM size. The CPU reference of the frames axis has no cube (point
//! light) gather and is far too slow for every pixel of a scene; this one covers every light kind
//! and several lights, and is what docs/converging.md's tables compare with. Each is rendered
//! once per scene, size and RSM size in a run.

use super::config::GPU_REFERENCE;
use anyhow::{Context as _, Result, anyhow};
use bounce::session::{FrameRequest, Session};
use bounce_gpu::{Gpu, ImageF32};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One rendered reference.
pub struct Reference {
    pub image: image::Rgba32FImage,
    /// Mean over the geometry pixels (alpha > 0.5) and rgb: zero where no light reaches a
    /// surface the camera sees by a bounce.
    pub mean: f64,
    /// Wall clock of its render, ms.
    pub wall_ms: f64,
}

/// The references of a run, by scene, output size and RSM size.
pub struct References<'a> {
    pub gpu: &'a Gpu,
    pub pipeline: PathBuf,
    /// The sweep's `--set` values; the reference takes those its pipeline declares, except the
    /// sampling ones (config.rs's `GPU_REFERENCE.sampling`).
    pub sets: &'a [String],
    cache: HashMap<(PathBuf, (u32, u32), u32), Reference>,
}

impl<'a> References<'a> {
    pub fn new(gpu: &'a Gpu, pipeline: PathBuf, sets: &'a [String]) -> References<'a> {
        References {
            gpu,
            pipeline,
            sets,
            cache: HashMap::new(),
        }
    }

    /// The reference of `scene` at `size` and `rsm`, rendered the first time it is asked for.
    pub fn get(&mut self, scene: &Path, size: (u32, u32), rsm: u32) -> Result<&Reference> {
        let key = (scene.to_owned(), size, rsm);
        if !self.cache.contains_key(&key) {
            let reference = self
                .render(scene, size, rsm)
                .with_context(|| format!("{}: the whole-map reference", scene.display()))?;
            self.cache.insert(key.clone(), reference);
        }
        self.cache
            .get(&key)
            .ok_or_else(|| anyhow!("{}: the reference was not kept", scene.display()))
    }

    fn render(&self, scene: &Path, size: (u32, u32), rsm: u32) -> Result<Reference> {
        self.render_scene(bounce_scene::Scene::load(scene)?, size, rsm)
    }

    /// The reference of a loaded scene (placed at a time of its animations: the light sweep's
    /// frames), not cached.
    pub fn render_scene(
        &self,
        loaded: bounce_scene::Scene,
        size: (u32, u32),
        rsm: u32,
    ) -> Result<Reference> {
        let session = Session::with_gpu(self.gpu.clone(), &self.pipeline, loaded)?;
        GPU_REFERENCE.check(&self.pipeline, &session.graph)?;
        let names = &GPU_REFERENCE;
        let decls = &session.graph.loaded.pipeline.parameters;
        let mut params = session.default_params();
        let taken = self.sets.iter().filter(|s| {
            let name = s.split_once('=').map_or(s.as_str(), |(n, _)| n.trim());
            decls.contains_key(name) && !names.sampling.contains(&name)
        });
        let own = [
            format!("{}={}", names.map_size, rsm),
            format!("{}={}", names.sampler, names.whole),
        ];
        for s in taken.chain(own.iter()) {
            params
                .set_assignment(decls, s)
                .with_context(|| format!("the reference: {s}"))?;
        }
        let request = FrameRequest {
            view: Some(names.view.to_owned()),
            size,
            params,
            keep_all: false,
        };
        let started = Instant::now();
        let (renderer, _) = session.render(&request)?;
        let view = renderer.plan().view_resource;
        let image = rgba(renderer.read(&session.gpu, &session.graph.resources[view].name)?)?;
        let wall_ms = started.elapsed().as_secs_f64() * 1e3;
        Ok(Reference {
            mean: geometry_mean(&image),
            image,
            wall_ms,
        })
    }
}

/// A read-back image as the `image` crate's, which `bounce compare` measures.
pub fn rgba(image: ImageF32) -> Result<image::Rgba32FImage> {
    let (w, h) = (image.width, image.height);
    image::Rgba32FImage::from_raw(w, h, image.data.into_iter().flatten().collect())
        .ok_or_else(|| anyhow!("a {w}x{h} image with the wrong number of pixels"))
}

/// The mean over the geometry pixels (alpha > 0.5) and rgb; zero where there are none.
pub fn geometry_mean(image: &image::Rgba32FImage) -> f64 {
    let (sum, count) = image
        .pixels()
        .filter(|p| p[3] > 0.5)
        .fold((0.0f64, 0usize), |(s, n), p| {
            (
                s + p.0[..3].iter().map(|&c| f64::from(c)).sum::<f64>(),
                n + 3,
            )
        });
    if count == 0 { 0.0 } else { sum / count as f64 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mean_counts_geometry_pixels_only() {
        let image = ImageF32 {
            width: 2,
            height: 1,
            data: vec![[1.0, 2.0, 3.0, 1.0], [9.0, 9.0, 9.0, 0.0]],
        };
        let image = rgba(image).expect("2x1");
        assert!((geometry_mean(&image) - 2.0).abs() < 1e-12);
        let sky = rgba(ImageF32 {
            width: 1,
            height: 1,
            data: vec![[5.0, 5.0, 5.0, 0.0]],
        })
        .expect("1x1");
        assert_eq!(geometry_mean(&sky), 0.0);
        assert!(
            rgba(ImageF32 {
                width: 2,
                height: 2,
                data: vec![[0.0; 4]],
            })
            .is_err()
        );
    }
}
