//! The file's mesh nodes as objects: each glTF mesh converted once (its index cached), each
//! node an object placed by its world matrix (as a translation, rotation and scale; a shearing
//! one baked into a copy of the mesh), and what was left out, said once per kind.

use std::collections::HashMap;
use std::path::PathBuf;

use glam::{Mat3, Mat4, Vec3};

use super::nodes::Placed;
use super::{Fail, GltfObject, mesh};
use crate::bounds::Bounds;
use crate::mesh::{LoadStats, Mesh};
use crate::obj::LoadedObj;
use crate::object::{Animation, Transform};

/// The meshes and objects so far, and the pointers of what was left out.
pub struct Builder<'f> {
    file: &'f str,
    default_material: usize,
    pub meshes: Vec<(PathBuf, LoadedObj)>,
    by_index: HashMap<usize, usize>,
    pub objects: Vec<GltfObject>,
    skipped: Vec<String>,
    morphed: Vec<String>,
    skinned: Vec<String>,
    hidden: Vec<String>,
}

impl<'f> Builder<'f> {
    pub fn new(file: &'f str, default_material: usize) -> Self {
        Builder {
            file,
            default_material,
            meshes: Vec::new(),
            by_index: HashMap::new(),
            objects: Vec::new(),
            skipped: Vec::new(),
            morphed: Vec::new(),
            skinned: Vec::new(),
            hidden: Vec::new(),
        }
    }

    /// The index in [`Builder::meshes`] of glTF mesh `gltf_mesh`, converted on first use.
    pub fn mesh(
        &mut self,
        gltf_mesh: &::gltf::Mesh<'_>,
        buffers: &[Vec<u8>],
    ) -> Result<usize, Fail> {
        if let Some(&m) = self.by_index.get(&gltf_mesh.index()) {
            return Ok(m);
        }
        let converted = mesh::convert(gltf_mesh, buffers, self.default_material)?;
        self.skipped.extend(converted.skipped);
        if converted.morphed {
            self.morphed.push(format!("/meshes/{}", gltf_mesh.index()));
        }
        let bounds = converted.mesh.bounds();
        let obj = LoadedObj {
            mesh: converted.mesh,
            materials: Vec::new(),
            stats: converted.stats,
            bounds,
        };
        let label = PathBuf::from(format!("{}#/meshes/{}", self.file, gltf_mesh.index()));
        self.meshes.push((label, obj));
        self.by_index
            .insert(gltf_mesh.index(), self.meshes.len() - 1);
        Ok(self.meshes.len() - 1)
    }

    /// `node` drawing mesh `mesh` as the object `name`: moved by `animated` (its base transform
    /// and keyframes) if the animation moves it, else placed by its world matrix.
    pub fn add(
        &mut self,
        node: &Placed,
        mesh: usize,
        name: String,
        animated: Option<(Transform, Animation)>,
    ) {
        if node.skinned {
            self.skinned.push(format!("/nodes/{}", node.node));
        }
        if let Some((transform, animation)) = animated {
            self.objects.push(GltfObject {
                name,
                mesh,
                transform,
                animation: Some(animation),
            });
            return;
        }
        match place(&node.world) {
            Placement::Transform(transform) => self.objects.push(GltfObject {
                name,
                mesh,
                transform,
                animation: None,
            }),
            Placement::Sheared => {
                let (label, source) = &self.meshes[mesh];
                let baked = bake(source, &node.world);
                let label = PathBuf::from(format!("{}@/nodes/{}", label.display(), node.node));
                self.meshes.push((label, baked));
                self.objects.push(GltfObject {
                    name,
                    mesh: self.meshes.len() - 1,
                    transform: Transform::IDENTITY,
                    animation: None,
                });
            }
            Placement::Flat => self.hidden.push(format!("/nodes/{}", node.node)),
        }
    }

    /// One warning per kind of thing left out, listing their pointers.
    pub fn warn(&self, stats: &mut LoadStats) {
        for (pointers, what) in [
            (
                &self.skipped,
                "primitives are not triangles (points or lines) or have no POSITION; skipped",
            ),
            (
                &self.morphed,
                "meshes have morph targets, which bounce does not support; drawn in their base \
                 shape",
            ),
            (
                &self.skinned,
                "nodes are skinned, which bounce does not support; drawn unskinned at their \
                 node's transform",
            ),
            (
                &self.hidden,
                "nodes have a world matrix that flattens them (a zero scale); not drawn",
            ),
        ] {
            if !pointers.is_empty() {
                stats.warnings.push(format!(
                    "{}: {} {what}: {}",
                    self.file,
                    pointers.len(),
                    pointers.join(", ")
                ));
            }
        }
    }
}

enum Placement {
    Transform(Transform),
    /// The matrix shears: the mesh is baked with it.
    Sheared,
    /// The matrix is singular: nothing to draw.
    Flat,
}

/// A world matrix as bounce's translation, rotation and scale (a mirroring matrix as a
/// negative x scale), when it is one.
fn place(world: &Mat4) -> Placement {
    let linear = Mat3::from_mat4(*world);
    let det = linear.determinant();
    let size = linear
        .to_cols_array()
        .iter()
        .fold(0.0f32, |m, c| m.max(c.abs()));
    // NaN counts as flat.
    if det.is_nan() || det.abs() <= 1e-12 * size * size * size {
        return Placement::Flat;
    }
    let (scale, rotation, translation) = world.to_scale_rotation_translation();
    let transform = Transform {
        translation,
        rotation: rotation.normalize(),
        scale,
    };
    if !transform.is_finite() || scale.abs().min_element() <= 0.0 {
        return Placement::Flat;
    }
    if transform
        .matrix()
        .abs_diff_eq(*world, 1e-5 * size.max(translation.abs().max_element()))
    {
        Placement::Transform(transform)
    } else {
        Placement::Sheared
    }
}

/// The mesh with `world` applied to its vertices (normals by the inverse transpose, winding
/// reversed when it mirrors).
fn bake(source: &LoadedObj, world: &Mat4) -> LoadedObj {
    let normal = Mat3::from_mat4(*world).inverse().transpose();
    let mut mesh = Mesh {
        positions: source
            .mesh
            .positions
            .iter()
            .map(|&p| world.transform_point3(Vec3::from(p)).to_array())
            .collect(),
        normals: source
            .mesh
            .normals
            .iter()
            .map(|&n| {
                (normal * Vec3::from(n))
                    .normalize_or(Vec3::from(n))
                    .to_array()
            })
            .collect(),
        ..source.mesh.clone()
    };
    if world.determinant() < 0.0 {
        for t in mesh.indices.chunks_exact_mut(3) {
            t.swap(1, 2);
        }
    }
    let bounds = mesh.bounds();
    LoadedObj {
        mesh,
        materials: Vec::new(),
        stats: source.stats.clone(),
        bounds,
    }
}

/// The centre of the placed objects' bounds (at their transforms, animations aside): where a
/// file's camera's target is put.
pub fn world_centre(meshes: &[(PathBuf, LoadedObj)], objects: &[GltfObject]) -> Option<Vec3> {
    let mut bounds: Option<Bounds> = None;
    for object in objects {
        let Some(b) = meshes.get(object.mesh).and_then(|(_, m)| m.bounds) else {
            continue;
        };
        let matrix = object.transform.matrix();
        for corner in b.corners() {
            let p = matrix.transform_point3(corner);
            match &mut bounds {
                Some(bounds) => bounds.include(p),
                None => bounds = Bounds::from_points([p]),
            }
        }
    }
    bounds.map(|b| b.center())
}
