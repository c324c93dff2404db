//! MTL libraries: reading them (so that "missing" and "broken" can be told apart, which tobj does
//! not do) and converting tobj's materials into ours, textures included.

use std::fs;
use std::io::ErrorKind;
use std::path::{Path, PathBuf};

use crate::error::SceneError;
use crate::material::{DEFAULT_ALBEDO, Material};
use crate::mesh::LoadStats;
use crate::texture::TextureImage;

/// What happened to one `mtllib`, in the order tobj asked for them (which is the order in which
/// tobj appends their materials, so material ids line up).
pub(super) enum Library {
    Loaded {
        path: PathBuf,
        materials: Vec<tobj::Material>,
    },
    Missing,
    Failed {
        path: PathBuf,
        reason: String,
    },
}

pub(super) fn read_library(path: &Path) -> (Library, tobj::MTLLoadResult) {
    let text = match fs::read_to_string(path) {
        Ok(text) => text,
        Err(e) if e.kind() == ErrorKind::NotFound => {
            return (Library::Missing, Err(tobj::LoadError::OpenFileFailed));
        }
        Err(e) => {
            let failed = Library::Failed {
                path: path.to_path_buf(),
                reason: format!("cannot read: {e}"),
            };
            return (failed, Err(tobj::LoadError::ReadError));
        }
    };
    match tobj::load_mtl_buf(&mut text.as_bytes()) {
        Ok((materials, names)) => {
            let loaded = Library::Loaded {
                path: path.to_path_buf(),
                materials: materials.clone(),
            };
            (loaded, Ok((materials, names)))
        }
        Err(e) => {
            let failed = Library::Failed {
                path: path.to_path_buf(),
                reason: format!("cannot parse material library: {e}"),
            };
            (failed, Err(e))
        }
    }
}

/// Converts every loaded material, in tobj's order.
pub(super) fn convert(
    obj: &Path,
    obj_dir: &Path,
    libraries: &[Library],
    stats: &mut LoadStats,
) -> Result<Vec<Material>, SceneError> {
    let mut out = Vec::new();
    for library in libraries {
        match library {
            Library::Missing => stats.missing_materials = true,
            Library::Failed { path, reason } => {
                return Err(SceneError::Material {
                    path: path.clone(),
                    obj: obj.to_path_buf(),
                    reason: reason.clone(),
                });
            }
            Library::Loaded { path, materials } => {
                for material in materials {
                    out.push(convert_one(obj, obj_dir, path, material, stats)?);
                }
            }
        }
    }
    Ok(out)
}

fn convert_one(
    obj: &Path,
    obj_dir: &Path,
    mtl: &Path,
    material: &tobj::Material,
    stats: &mut LoadStats,
) -> Result<Material, SceneError> {
    let kd = material.diffuse.unwrap_or(DEFAULT_ALBEDO);
    if kd.iter().any(|c| !c.is_finite()) {
        return Err(SceneError::Material {
            path: mtl.to_path_buf(),
            obj: obj.to_path_buf(),
            reason: format!("material '{}' has a non-finite Kd {kd:?}", material.name),
        });
    }
    let albedo = kd.map(|c| {
        let clamped = c.clamp(0.0, 1.0);
        if clamped != c {
            stats.albedo_clamped += 1;
        }
        clamped
    });
    let albedo_texture = match &material.diffuse_texture {
        None => None,
        Some(spec) => Some(load_texture(obj, obj_dir, mtl, &material.name, spec)?),
    };
    Ok(Material {
        name: material.name.clone(),
        albedo,
        albedo_texture,
        alpha_cutoff: None,
        sampling: Default::default(),
    })
}

/// `map_Kd` may carry options before the file name (`-s 1 1 1 wood.png`); tobj hands over the
/// whole rest of the line. With options present the file name is taken to be the last word (file
/// names with spaces and options together are not supported).
fn texture_file_name(spec: &str) -> &str {
    let spec = spec.trim();
    if spec.starts_with('-') {
        spec.split_whitespace().last().unwrap_or(spec)
    } else {
        spec
    }
}

fn load_texture(
    obj: &Path,
    obj_dir: &Path,
    mtl: &Path,
    material: &str,
    spec: &str,
) -> Result<TextureImage, SceneError> {
    let name = texture_file_name(spec);
    // Textures are relative to the OBJ's folder; exporters that write the MTL elsewhere write
    // paths relative to the MTL, so that folder is the fallback.
    let primary = obj_dir.join(name);
    let mtl_relative = mtl.parent().map(|dir| dir.join(name));
    let path = match mtl_relative {
        Some(alt) if !primary.exists() && alt.exists() => alt,
        _ => primary,
    };
    TextureImage::load(&path).map_err(|reason| SceneError::Texture {
        texture: path.clone(),
        material: material.to_owned(),
        mtl: mtl.to_path_buf(),
        obj: obj.to_path_buf(),
        reason,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texture_options_are_skipped() {
        assert_eq!(texture_file_name("wood.png"), "wood.png");
        assert_eq!(texture_file_name("  my wood.png "), "my wood.png");
        assert_eq!(texture_file_name("-s 2 2 1 -bm 0.5 wood.png"), "wood.png");
    }
}
