//! Baking placed objects into the one world-space mesh that the renderer, the reference
//! renderer and the BVH read today.

use glam::{Mat3, Mat4, Vec3};

use super::{Object, SceneMesh, Transform};
use crate::bounds::Bounds;
use crate::mesh::{Draw, LoadStats, Mesh};

/// The scene's triangles in world space, with what goes with them.
#[derive(Clone, Debug)]
pub struct WorldGeometry {
    pub mesh: Mesh,
    /// `None` when there are no triangles.
    pub bounds: Option<Bounds>,
    /// Each mesh file's load statistics counted once (however many objects draw it), except
    /// `triangles`, which counts the world's.
    pub stats: LoadStats,
}

/// Why an object could not be placed: the index of the object and the reason.
#[derive(Debug)]
pub struct BakeError {
    pub object: usize,
    pub reason: String,
}

/// Every object's mesh transformed by its transform (`transforms[i]` for `objects[i]`) and
/// concatenated: positions by the model matrix, normals by its inverse transpose (renormalised),
/// triangle winding reversed for a mirroring transform, draws kept per object with their
/// materials offset into the scene's list. An object with the identity transform is copied bit
/// for bit, so a scene of one untransformed mesh is exactly that mesh.
pub fn bake(
    meshes: &[SceneMesh],
    objects: &[Object],
    transforms: &[Transform],
) -> Result<WorldGeometry, BakeError> {
    let mut mesh = Mesh::default();
    let mut bounds: Option<Bounds> = None;
    let mut triangles = 0usize;
    for (index, (object, transform)) in objects.iter().zip(transforms).enumerate() {
        let fail = |reason: String| BakeError {
            object: index,
            reason,
        };
        let source = meshes.get(object.mesh).ok_or_else(|| {
            fail(format!(
                "refers to mesh {}, which is not loaded",
                object.mesh
            ))
        })?;
        let too_many = || {
            fail(format!(
                "with this object the scene has more than 2^32 vertices or indices \
                 (it places {} of {})",
                source.mesh.vertex_count(),
                source.path.display()
            ))
        };
        let base = u32::try_from(mesh.positions.len()).map_err(|_| too_many())?;
        let first_index = u32::try_from(mesh.indices.len()).map_err(|_| too_many())?;
        let placed = place(&source.mesh, transform);
        if !placed
            .positions
            .iter()
            .all(|p| p.iter().all(|c| c.is_finite()))
        {
            return Err(fail(format!(
                "placed with its transform, {} has positions beyond f32's range",
                source.path.display()
            )));
        }
        let object_bounds = if transform.is_identity() {
            source.bounds
        } else {
            Bounds::from_points(
                placed
                    .indices
                    .iter()
                    .map(|&i| Vec3::from(placed.positions[i as usize])),
            )
        };
        bounds = match (bounds, object_bounds) {
            (Some(a), Some(b)) => Some(a.union(&b)),
            (a, b) => a.or(b),
        };
        for &i in &placed.indices {
            mesh.indices.push(base.checked_add(i).ok_or_else(too_many)?);
        }
        for draw in &placed.draws {
            mesh.draws.push(Draw {
                first_index: first_index
                    .checked_add(draw.first_index)
                    .ok_or_else(too_many)?,
                index_count: draw.index_count,
                material: source.first_material + draw.material,
            });
        }
        triangles += placed.triangle_count();
        mesh.positions.extend(placed.positions);
        mesh.normals.extend(placed.normals);
        mesh.uvs.extend(placed.uvs);
    }
    if u32::try_from(mesh.positions.len()).is_err() {
        return Err(BakeError {
            object: objects.len().saturating_sub(1),
            reason: "the scene has more than 2^32 vertices".into(),
        });
    }
    let mut stats = LoadStats::default();
    for source in meshes {
        add_stats(&mut stats, &source.stats);
    }
    stats.triangles = triangles;
    Ok(WorldGeometry {
        mesh,
        bounds,
        stats,
    })
}

/// One mesh placed by one transform, still with its own indices (from 0).
fn place(source: &Mesh, transform: &Transform) -> Mesh {
    if transform.is_identity() {
        return source.clone();
    }
    let model: Mat4 = transform.matrix();
    let normal: Mat3 = transform.normal_matrix();
    let positions = source
        .positions
        .iter()
        .map(|&p| model.transform_point3(Vec3::from(p)).to_array())
        .collect();
    let normals = source
        .normals
        .iter()
        .map(|&n| {
            let n = Vec3::from(n);
            // Scale is bounded away from 0 and infinity, so this is never zero for a unit n;
            // keep the input should it be (a zero normal stays zero rather than NaN).
            (normal * n).try_normalize().unwrap_or(n).to_array()
        })
        .collect();
    let mut indices = source.indices.clone();
    if transform.mirrors() {
        // Reversed winding keeps the front faces outside a mirrored mesh.
        for triangle in indices.chunks_exact_mut(3) {
            triangle.swap(1, 2);
        }
    }
    Mesh {
        positions,
        normals,
        uvs: source.uvs.clone(),
        indices,
        draws: source.draws.clone(),
    }
}

fn add_stats(total: &mut LoadStats, one: &LoadStats) {
    total.triangles += one.triangles;
    total.degenerate_skipped += one.degenerate_skipped;
    total.normals_generated |= one.normals_generated;
    total.normals_repaired += one.normals_repaired;
    total.normals_normalised += one.normals_normalised;
    total.uvs_repaired += one.uvs_repaired;
    total.missing_materials |= one.missing_materials;
    total.albedo_clamped += one.albedo_clamped;
}
