//! Objects: a mesh placed in the scene with a transform, optionally animated. Several objects
//! may draw the same mesh (instancing): the scene loads each mesh file once and objects refer
//! to it by index.

mod animation;
pub(crate) mod file;
mod load;
mod transform;
mod world;

use std::path::PathBuf;

pub use animation::{Animation, Keyframe};
pub(crate) use load::{Objects, load_objects};
pub use transform::Transform;
pub use world::WorldGeometry;
pub(crate) use world::bake;

use crate::bounds::Bounds;
use crate::material::Material;
use crate::mesh::{LoadStats, Mesh};

/// A mesh file as loaded, in its own (object) space; shared by every object that names it.
#[derive(Clone, Debug)]
pub struct SceneMesh {
    /// The file, as the scene resolved it (relative paths against the scene file's folder).
    pub path: PathBuf,
    pub mesh: Mesh,
    /// Where this mesh's materials start in [`crate::Scene::materials`]: its `Draw::material`
    /// indices are relative to that.
    pub first_material: usize,
    pub material_count: usize,
    pub stats: LoadStats,
    /// `None` when the mesh has no triangles.
    pub bounds: Option<Bounds>,
}

impl SceneMesh {
    pub(crate) fn new(
        path: PathBuf,
        mesh: Mesh,
        materials: &[Material],
        first_material: usize,
        stats: LoadStats,
        bounds: Option<Bounds>,
    ) -> Self {
        SceneMesh {
            path,
            mesh,
            first_material,
            material_count: materials.len(),
            stats,
            bounds,
        }
    }
}

/// One placed mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// Unique in the scene, `[A-Za-z0-9_]+` (like light names: it will name per-object
    /// resources). The object a scene's single `mesh:` becomes is named `mesh`.
    pub name: String,
    /// Index into [`crate::Scene::meshes`].
    pub mesh: usize,
    /// Where the object stands; its animation, if it has one, moves it from there.
    pub transform: Transform,
    pub animation: Option<Animation>,
}

impl Object {
    /// The object's transform at `t` seconds: its own, moved by its animation if it has one.
    pub fn transform_at(&self, t: f32) -> Transform {
        match &self.animation {
            Some(animation) => self.transform.then(&animation.motion_at(t)),
            None => self.transform,
        }
    }
}
