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
// Whole: one loop over the objects appending each transformed mesh; the offsets are its state.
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
            placed.bounds()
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
    total.warnings.extend(one.warnings.iter().cloned());
    total.notes.extend(one.notes.iter().cloned());
}

#[cfg(test)]
mod tests {
    use glam::{EulerRot, Quat};
    use proptest::prelude::*;

    use super::*;

    /// One triangle with its geometric normal at every vertex, as the loader writes them.
    fn triangle(corners: [Vec3; 3]) -> Mesh {
        let n = (corners[1] - corners[0])
            .cross(corners[2] - corners[0])
            .normalize()
            .to_array();
        Mesh {
            positions: corners.map(|c| c.to_array()).to_vec(),
            normals: vec![n; 3],
            uvs: vec![[0.0, 0.0]; 3],
            indices: vec![0, 1, 2],
            draws: vec![Draw {
                first_index: 0,
                index_count: 3,
                material: 0,
            }],
        }
    }

    fn scene_mesh(mesh: Mesh) -> SceneMesh {
        SceneMesh {
            path: "t.obj".into(),
            bounds: Bounds::from_points(mesh.positions.iter().map(|&p| Vec3::from(p))),
            mesh,
            first_material: 2,
            material_count: 1,
            stats: LoadStats::default(),
        }
    }

    fn object(mesh: usize) -> Object {
        Object {
            name: format!("o{mesh}"),
            mesh,
            transform: Transform::IDENTITY,
            animation: None,
        }
    }

    fn axis_scale() -> impl Strategy<Value = f32> {
        // Either sign, 1e-2 to 1e2 in magnitude.
        (any::<bool>(), -2f32..2.0).prop_map(|(negative, e)| {
            let s = 10f32.powf(e);
            if negative { -s } else { s }
        })
    }

    proptest! {
        /// Under any rotation and any per-axis scale (mirrors included) the placed normal is
        /// unit, perpendicular to the placed triangle and on its front side.
        #[test]
        fn placed_normals_are_the_placed_triangles_normals(
            corners in prop::array::uniform3((-10f32..10.0, -10f32..10.0, -10f32..10.0)),
            angles in (-3.2f32..3.2, -3.2f32..3.2, -3.2f32..3.2),
            scale in (axis_scale(), axis_scale(), axis_scale()),
            translation in (-1e3f32..1e3, -1e3f32..1e3, -1e3f32..1e3),
        ) {
            let corners = corners.map(|(x, y, z)| Vec3::new(x, y, z));
            let area = (corners[1] - corners[0]).cross(corners[2] - corners[0]).length();
            prop_assume!(area > 1.0);
            let transform = Transform {
                translation: Vec3::new(translation.0, translation.1, translation.2),
                rotation: Quat::from_euler(EulerRot::ZYX, angles.0, angles.1, angles.2),
                scale: Vec3::new(scale.0, scale.1, scale.2),
            };
            let world = bake(&[scene_mesh(triangle(corners))], &[object(0)], &[transform])
                .map_err(|e| TestCaseError::fail(e.reason))?;
            let p = |k: usize| Vec3::from(world.mesh.positions[world.mesh.indices[k] as usize]);
            let (a, b, c) = (p(0), p(1), p(2));
            let geometric = (b - a).cross(c - a).normalize();
            prop_assume!(geometric.is_finite());
            for n in &world.mesh.normals {
                let n = Vec3::from(*n);
                prop_assert!((n.length() - 1.0).abs() < 1e-4);
                prop_assert!(n.dot(geometric) > 0.999, "{} vs {}", n, geometric);
            }
            prop_assert_eq!(world.mesh.draws[0].material, 2, "offset into the scene's list");
        }
    }

    #[test]
    fn instances_are_concatenated_with_offset_indices() {
        let meshes = [scene_mesh(triangle([Vec3::ZERO, Vec3::X, Vec3::Y]))];
        let moved = Transform {
            translation: Vec3::new(0.0, 0.0, 5.0),
            ..Transform::IDENTITY
        };
        let world = bake(
            &meshes,
            &[object(0), object(0)],
            &[Transform::IDENTITY, moved],
        )
        .unwrap();
        assert_eq!(world.mesh.indices, [0, 1, 2, 3, 4, 5]);
        assert_eq!(world.mesh.draws.len(), 2);
        assert_eq!(world.mesh.draws[1].first_index, 3);
        assert_eq!(world.mesh.positions[3], [0.0, 0.0, 5.0]);
        assert_eq!(world.stats.triangles, 2);
        let bounds = world.bounds.unwrap();
        assert_eq!(
            (bounds.min, bounds.max),
            (Vec3::ZERO, Vec3::new(1.0, 1.0, 5.0))
        );
        // An object naming a mesh that is not there is an error, not a panic.
        assert_eq!(bake(&meshes, &[object(3)], &[moved]).unwrap_err().object, 0);
    }
}
