//! glTF materials as bounce's Lambertian ones: the `pbrMetallicRoughness` base colour (factor
//! times texture) is the albedo; what a diffuse one-bounce renderer cannot use is listed once.

use std::collections::HashMap;
use std::path::Path;

use super::Fail;
use super::document::read_uri;
use crate::material::{Material, Sampling, Wrap};
use crate::mesh::LoadStats;
use crate::texture::TextureImage;

/// The file's materials in order (`/materials/i` is `materials[i]`), then the default material
/// for primitives without one. Images are decoded once however many materials use them.
pub fn convert(
    document: &::gltf::Document,
    buffers: &[Vec<u8>],
    dir: &Path,
    stats: &mut LoadStats,
    file: &str,
) -> Result<Vec<Material>, Fail> {
    let mut images: HashMap<usize, TextureImage> = HashMap::new();
    let mut ignored: Vec<&str> = Vec::new();
    let mut materials = Vec::new();
    for material in document.materials() {
        let index = material.index().unwrap_or(materials.len());
        let name = material
            .name()
            .map_or_else(|| format!("material{index}"), str::to_owned);
        let pbr = material.pbr_metallic_roughness();
        let [r, g, b, alpha] = pbr.base_color_factor();
        let albedo = clamp_albedo([r, g, b], stats);
        let albedo_texture = match pbr.base_color_texture() {
            Some(info) if info.tex_coord() != 0 => {
                stats.warnings.push(format!(
                    "{file}#/materials/{index}: material {name:?}'s base colour texture uses \
                     TEXCOORD_{}; bounce reads only TEXCOORD_0, so it is drawn untextured",
                    info.tex_coord()
                ));
                None
            }
            Some(info) => {
                let image = info.texture().source();
                let decoded = match images.get(&image.index()) {
                    Some(decoded) => decoded.clone(),
                    None => {
                        let decoded = decode_image(&image, buffers, dir)?;
                        images.insert(image.index(), decoded.clone());
                        decoded
                    }
                };
                Some(decoded)
            }
            None => None,
        };
        let alpha_cutoff = match material.alpha_mode() {
            ::gltf::material::AlphaMode::Blend => {
                stats.warnings.push(format!(
                    "{file}#/materials/{index}: material {name:?} is alphaMode BLEND; bounce \
                     draws it opaque"
                ));
                None
            }
            ::gltf::material::AlphaMode::Mask => {
                Some(map_cutoff(material.alpha_cutoff().unwrap_or(0.5), alpha))
            }
            ::gltf::material::AlphaMode::Opaque => None,
        };
        ignored.extend(ignored_parts(&material));
        let sampling = pbr
            .base_color_texture()
            .map_or_else(Sampling::default, |info| {
                sampling(&info.texture().sampler())
            });
        materials.push(Material {
            name,
            albedo,
            albedo_texture,
            alpha_cutoff,
            sampling,
        });
    }
    ignored.sort_unstable();
    ignored.dedup();
    if !ignored.is_empty() {
        stats.notes.push(format!(
            "{file}: ignored (bounce's surfaces are diffuse, lit by the base colour alone): {}; \
             metallic and roughness factors too",
            ignored.join(", ")
        ));
    }
    materials.push(Material::default_material());
    Ok(materials)
}

/// The base colour factor's rgb in [0, 1] (an albedo above 1 would create energy; NaN is 0),
/// each channel changed counted.
fn clamp_albedo(mut albedo: [f32; 3], stats: &mut LoadStats) -> [f32; 3] {
    for c in &mut albedo {
        let clamped = if c.is_finite() {
            c.clamp(0.0, 1.0)
        } else {
            0.0
        };
        if clamped != *c {
            stats.albedo_clamped += 1;
        }
        *c = clamped;
    }
    albedo
}

/// What of the material a diffuse renderer reads past.
fn ignored_parts(material: &::gltf::Material<'_>) -> Vec<&'static str> {
    let mut ignored = Vec::new();
    if material
        .pbr_metallic_roughness()
        .metallic_roughness_texture()
        .is_some()
    {
        ignored.push("metallic-roughness textures");
    }
    if material.normal_texture().is_some() {
        ignored.push("normal maps");
    }
    if material.occlusion_texture().is_some() {
        ignored.push("occlusion maps");
    }
    if material.emissive_texture().is_some() || material.emissive_factor() != [0.0; 3] {
        ignored.push("emission");
    }
    ignored
}

/// The texture's sampler as bounce's: its wrap modes, and nearest filtering where the file asks
/// for it (a minification filter's mipmap part is moot: maps have no mipmaps).
fn sampling(sampler: &::gltf::texture::Sampler<'_>) -> Sampling {
    use ::gltf::texture::{MagFilter, MinFilter, WrappingMode};
    let wrap = |mode| match mode {
        WrappingMode::ClampToEdge => Wrap::ClampToEdge,
        WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
        WrappingMode::Repeat => Wrap::Repeat,
    };
    Sampling {
        wrap_u: wrap(sampler.wrap_s()),
        wrap_v: wrap(sampler.wrap_t()),
        mag_nearest: sampler.mag_filter() == Some(MagFilter::Nearest),
        min_nearest: matches!(
            sampler.min_filter(),
            Some(
                MinFilter::Nearest
                    | MinFilter::NearestMipmapNearest
                    | MinFilter::NearestMipmapLinear
            )
        ),
    }
}

/// glTF's test `factor alpha × map alpha < cutoff` as a test on the map's alpha alone: `map
/// alpha < cutoff / factor alpha`. A factor alpha of 0 (or NaN) cuts everything out: a
/// threshold above any map alpha.
fn map_cutoff(cutoff: f32, factor_alpha: f32) -> f32 {
    let cutoff = if cutoff.is_finite() {
        cutoff.max(0.0)
    } else {
        0.5
    };
    if factor_alpha > 0.0 {
        (cutoff / factor_alpha).min(2.0)
    } else {
        2.0
    }
}

/// The image's bytes (a buffer view, a `data:` URI or a file) decoded to 8-bit sRGB RGBA.
fn decode_image(
    image: &::gltf::Image<'_>,
    buffers: &[Vec<u8>],
    dir: &Path,
) -> Result<TextureImage, Fail> {
    let at = format!("/images/{}", image.index());
    let bytes = match image.source() {
        ::gltf::image::Source::View { view, .. } => {
            let end = view.offset().checked_add(view.length());
            buffers
                .get(view.buffer().index())
                .and_then(|b| end.and_then(|end| b.get(view.offset()..end)))
                .ok_or_else(|| {
                    Fail::at(
                        format!("/bufferViews/{}", view.index()),
                        format!("is past the end of its buffer (image {})", image.index()),
                    )
                })?
                .to_vec()
        }
        ::gltf::image::Source::Uri { uri, .. } => {
            read_uri(uri, dir).map_err(|reason| Fail::at(at.clone(), reason))?
        }
    };
    TextureImage::decode(&bytes)
        .map_err(|reason| Fail::at(at, format!("the image does not decode: {reason}")))
}
