//! Loading a Wavefront OBJ (with its MTL libraries and `map_Kd` textures) into one GPU-shaped
//! [`Mesh`]. tobj does the parsing; this module checks and repairs what tobj passes through
//! (non-finite positions, missing or broken normals, degenerate triangles) and turns tobj's
//! per-object meshes into one vertex buffer, one index buffer and one draw per material.

mod diagnose;
pub(crate) mod geometry;
mod materials;
pub(crate) mod normals;

use std::cell::RefCell;
use std::fs;
use std::path::Path;

use crate::bounds::Bounds;
use crate::error::SceneError;
use crate::material::Material;
use crate::mesh::{LoadStats, Mesh};

/// The result of [`load_obj`].
#[derive(Clone, Debug)]
pub struct LoadedObj {
    pub mesh: Mesh,
    /// Indexed by `Draw::material`. When some faces have no (known) material, the default
    /// material is the last entry.
    pub materials: Vec<Material>,
    pub stats: LoadStats,
    /// `None` when the mesh has no triangles.
    pub bounds: Option<Bounds>,
}

// tobj has feature-gated option fields; should another crate of the workspace enable those
// features (Cargo unifies them), the struct update is what keeps this compiling.
#[allow(clippy::needless_update)]
fn load_options() -> tobj::LoadOptions {
    tobj::LoadOptions {
        // One index for all attributes: the GPU's vertex buffers cannot index them separately.
        single_index: true,
        triangulate: true,
        // Points and lines would become zero-area triangles; they are not surfaces.
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    }
}

/// Loads an OBJ file. An OBJ without triangles is not an error (see `stats` and `bounds`); a
/// missing MTL is not an error either (`stats.missing_materials`), but a broken one is.
pub fn load_obj(path: &Path) -> Result<LoadedObj, SceneError> {
    // Read the text ourselves (instead of `tobj::load_obj`) to report I/O errors with their
    // cause and to re-scan it for line numbers when tobj reports an error without one.
    let text = fs::read_to_string(path).map_err(|error| SceneError::Io {
        path: path.to_path_buf(),
        error,
    })?;
    let obj_dir = path.parent().unwrap_or(Path::new(""));
    // Face indices are checked before tobj sees them: tobj 4.0.5 multiplies a texture-coordinate
    // or normal index by 2 or 3 before comparing it with the count, which overflows for indices
    // near 2^63 (a panic in debug builds, a wrong vertex in release ones).
    if let Some(error) = diagnose::find_out_of_range(path, &text) {
        return Err(error);
    }

    // tobj's material callback is a `Fn` whose errors tobj mostly swallows; record what happened
    // to each library so that a missing MTL and a broken one can be told apart.
    let libraries = RefCell::new(Vec::new());
    let parsed = tobj::load_obj_buf(&mut text.as_bytes(), &load_options(), |mtl| {
        let (library, result) = materials::read_library(&obj_dir.join(mtl));
        libraries.borrow_mut().push(library);
        result
    });
    let (models, _) = parsed.map_err(|error| diagnose::obj_error(path, &text, error))?;

    let mut stats = LoadStats::default();
    let mut materials = materials::convert(path, obj_dir, &libraries.into_inner(), &mut stats)?;
    let assembled = geometry::assemble(path, &text, &models, &materials, &mut stats)?;
    if assembled.uses_default_material {
        materials.push(Material::default_material());
    }
    Ok(LoadedObj {
        mesh: assembled.mesh,
        materials,
        stats,
        bounds: assembled.bounds,
    })
}
