//! Turning tobj's per-object meshes into one vertex buffer and one index buffer grouped by
//! material, rejecting what cannot be drawn and dropping what need not be.

use std::cmp::Ordering;
use std::path::Path;

use glam::DVec3;

use super::{diagnose, normals};
use crate::bounds::Bounds;
use crate::error::SceneError;
use crate::material::Material;
use crate::mesh::{Draw, LoadStats, Mesh};

pub(super) struct Assembled {
    pub mesh: Mesh,
    pub bounds: Option<Bounds>,
    /// Some triangles have no (known) material: they refer to index `materials.len()`, which the
    /// caller fills with the default material.
    pub uses_default_material: bool,
}

pub(super) fn assemble(
    path: &Path,
    text: &str,
    models: &[tobj::Model],
    materials: &[Material],
    stats: &mut LoadStats,
) -> Result<Assembled, SceneError> {
    let default_material = materials.len();
    let mut mesh = Mesh::default();
    // Triangles (in global vertex indices) per material, the default material last.
    let mut buckets: Vec<Vec<u32>> = vec![Vec::new(); materials.len() + 1];

    for model in models {
        let material = model
            .mesh
            .material_id
            .filter(|&id| id < materials.len())
            .unwrap_or(default_material);
        let object = convert_object(path, text, model, materials.get(material), stats)?;
        let base = u32::try_from(mesh.positions.len()).map_err(|_| too_many(path, &mesh))?;
        let bucket = &mut buckets[material];
        for triangle in &object.triangles {
            for &v in triangle {
                bucket.push(base.checked_add(v).ok_or_else(|| too_many(path, &mesh))?);
            }
        }
        stats.triangles += object.triangles.len();
        mesh.positions.extend(object.positions);
        mesh.normals.extend(object.normals);
        mesh.uvs.extend(object.uvs);
    }
    if u32::try_from(mesh.positions.len()).is_err() {
        return Err(too_many(path, &mesh));
    }

    for (material, bucket) in buckets.iter().enumerate() {
        if bucket.is_empty() {
            continue;
        }
        let first_index = u32::try_from(mesh.indices.len()).map_err(|_| too_many(path, &mesh))?;
        let index_count = u32::try_from(bucket.len()).map_err(|_| too_many(path, &mesh))?;
        mesh.draws.push(Draw {
            first_index,
            index_count,
            material,
        });
        mesh.indices.extend_from_slice(bucket);
    }
    let uses_default_material = !buckets[default_material].is_empty();
    let bounds = mesh.bounds();
    Ok(Assembled {
        mesh,
        bounds,
        uses_default_material,
    })
}

fn too_many(path: &Path, mesh: &Mesh) -> SceneError {
    SceneError::TooManyVertices {
        path: path.to_path_buf(),
        count: mesh.positions.len().max(mesh.indices.len()),
    }
}

/// One tobj object, checked, with degenerate triangles dropped and normals resolved; vertex
/// indices are local to the object.
struct Object {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    triangles: Vec<[u32; 3]>,
}

// Whole: one pass over the model's faces; its vertex map and counters are shared by every corner.
fn convert_object(
    path: &Path,
    text: &str,
    model: &tobj::Model,
    material: Option<&Material>,
    stats: &mut LoadStats,
) -> Result<Object, SceneError> {
    let m = &model.mesh;
    let positions: Vec<[f32; 3]> = m
        .positions
        .chunks_exact(3)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    if let Some(bad) = positions.iter().find(|p| p.iter().any(|c| !c.is_finite())) {
        return Err(diagnose::non_finite_position(path, text, *bad));
    }

    let mut triangles = Vec::with_capacity(m.indices.len() / 3);
    for t in m.indices.chunks(3) {
        // tobj already bounds-checks and triangulates; this keeps indexing below panic-free
        // should it ever let something through.
        let &[a, b, c] = t else {
            return Err(obj_error(
                path,
                model,
                "a face with fewer than three vertices",
            ));
        };
        if let Some(&bad) = [a, b, c].iter().find(|&&i| i as usize >= positions.len()) {
            let reason = format!(
                "vertex index {bad} out of range ({} vertices)",
                positions.len()
            );
            return Err(obj_error(path, model, &reason));
        }
        if is_degenerate(
            positions[a as usize],
            positions[b as usize],
            positions[c as usize],
        ) {
            stats.degenerate_skipped += 1;
        } else {
            triangles.push([a, b, c]);
        }
    }

    // With `single_index`, tobj pushes a normal (texture coordinate) only for the face corners
    // that have one, so a partially specified object gives fewer than one per vertex and no way
    // to tell which vertex each belongs to: treat that as "no normals" (and "no coordinates").
    let file_normals = (m.normals.len() == m.positions.len() && !m.normals.is_empty()).then(|| {
        m.normals
            .chunks_exact(3)
            .map(|n| [n[0], n[1], n[2]])
            .collect()
    });
    let normals = normals::resolve(&positions, &triangles, file_normals, stats);

    let has_uvs = m.texcoords.len() == 2 * positions.len() && !positions.is_empty();
    let textured = material.is_some_and(|mat| mat.albedo_texture.is_some());
    if textured && !has_uvs && !triangles.is_empty() {
        return Err(SceneError::MissingTexcoords {
            path: path.to_path_buf(),
            material: material.map(|mat| mat.name.clone()).unwrap_or_default(),
        });
    }
    let uvs = if has_uvs {
        m.texcoords
            .chunks_exact(2)
            .map(|uv| {
                if uv[0].is_finite() && uv[1].is_finite() {
                    [uv[0], uv[1]]
                } else {
                    stats.uvs_repaired += 1;
                    [0.0, 0.0]
                }
            })
            .collect()
    } else {
        vec![[0.0, 0.0]; positions.len()]
    };

    Ok(Object {
        positions,
        normals,
        uvs,
        triangles,
    })
}

fn obj_error(path: &Path, model: &tobj::Model, reason: &str) -> SceneError {
    SceneError::ObjParse {
        path: path.to_path_buf(),
        reason: format!("object '{}': {reason}", model.name),
    }
}

/// Zero area, or so thin that f32 cannot resolve its orientation: twice the area below
/// f32::EPSILON times the longest edge squared. Relative, so it means the same at any scale.
/// Anything not clearly above the threshold (NaN included) is degenerate.
pub(crate) fn is_degenerate(a: [f32; 3], b: [f32; 3], c: [f32; 3]) -> bool {
    let (a, b, c) = (to_f64(a), to_f64(b), to_f64(c));
    let (ab, ac, bc) = (b - a, c - a, c - b);
    let twice_area = ab.cross(ac).length();
    let longest_squared = ab
        .length_squared()
        .max(ac.length_squared())
        .max(bc.length_squared());
    let threshold = f64::from(f32::EPSILON) * longest_squared;
    !matches!(twice_area.partial_cmp(&threshold), Some(Ordering::Greater))
}

fn to_f64(p: [f32; 3]) -> DVec3 {
    DVec3::from(p.map(f64::from))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degenerate_triangles_at_any_scale() {
        for scale in [1e-6f32, 1.0, 1e6] {
            let p = |x: f32, y: f32| [x * scale, y * scale, 0.0];
            assert!(!is_degenerate(p(0.0, 0.0), p(1.0, 0.0), p(0.0, 1.0)));
            assert!(
                is_degenerate(p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0)),
                "collinear"
            );
            assert!(
                is_degenerate(p(0.0, 0.0), p(0.0, 0.0), p(0.0, 1.0)),
                "repeated"
            );
        }
        assert!(is_degenerate([0.0; 3], [0.0; 3], [0.0; 3]));
        assert!(is_degenerate(
            [0.0; 3],
            [f32::INFINITY, 0.0, 0.0],
            [0.0, 1.0, 0.0]
        ));
    }
}
