//! Loading glTF 2.0 (`.gltf` with external or `data:` buffers, `.glb`) into bounce's meshes,
//! objects, materials, lights and camera. The `gltf` crate parses and validates the JSON; this
//! module reads the buffers and accessors itself (every range checked) and turns the default
//! scene's nodes into objects:
//!
//! - [`document`]: the file, its required extensions, its buffers;
//! - [`accessor`]: typed, range-checked accessor reads;
//! - [`mesh`]: a glTF mesh's triangle primitives as one bounce mesh;
//! - [`material`]: base colour factor and texture as the albedo;
//! - [`nodes`]: the node hierarchy flattened into world matrices;
//! - [`objects`]: the mesh nodes as objects (meshes converted once, shears baked);
//! - [`lights`]: `KHR_lights_punctual` and the first perspective camera;
//! - [`animation`]: the first animation as keyframes per moved node.
//!
//! Every error names the file and the JSON pointer of what is wrong ([`SceneError::Gltf`]).

mod accessor;
mod animation;
pub(crate) mod document;
mod lights;
mod material;
mod mesh;
mod names;
mod nodes;
mod objects;

use std::path::{Path, PathBuf};

use glam::Mat4;

pub use animation::{SAMPLES_PER_SECOND, STEP_SECONDS};
pub use lights::LUMENS_PER_WATT;
pub(crate) use names::Names;

use crate::camera::Camera;
use crate::error::SceneError;
use crate::light::Light;
use crate::material::Material;
use crate::mesh::LoadStats;
use crate::obj::LoadedObj;
use crate::object::{Animation, Transform};
use objects::{Builder, world_centre};

/// Whether `path` names a glTF file (`.gltf` or `.glb`, in any case).
pub fn is_gltf(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// What went wrong, before the file's path is put in front: the JSON pointer (empty for the
/// file as a whole) and the reason.
#[derive(Debug)]
pub struct Fail {
    pub at: String,
    pub reason: String,
}

impl Fail {
    fn file(reason: String) -> Fail {
        Fail {
            at: String::new(),
            reason,
        }
    }

    fn at(at: String, reason: String) -> Fail {
        Fail { at, reason }
    }

    fn into_error(self, path: &Path) -> SceneError {
        SceneError::Gltf {
            path: path.to_path_buf(),
            at: self.at,
            reason: self.reason,
        }
    }
}

/// A placed node of the file, as an object to be.
#[derive(Clone, Debug)]
pub struct GltfObject {
    pub name: String,
    /// Index into [`LoadedGltf::meshes`].
    pub mesh: usize,
    pub transform: Transform,
    pub animation: Option<Animation>,
}

/// A loaded glTF: its meshes (each used by one or more objects), the materials they all index,
/// its objects, lights and camera.
#[derive(Clone, Debug)]
pub struct LoadedGltf {
    /// A label for messages (`file.glb#/meshes/2`) and the mesh, in its own space. A mesh
    /// whose node's matrix shears (which a translation, rotation and scale cannot express) is
    /// a copy baked into world space.
    pub meshes: Vec<(PathBuf, LoadedObj)>,
    /// Shared by every mesh of the file: the file's materials, then the default one.
    pub materials: Vec<Material>,
    pub objects: Vec<GltfObject>,
    pub lights: Vec<Light>,
    pub camera: Option<Camera>,
    /// The warnings and notes about the file as a whole.
    pub stats: LoadStats,
}

/// Loads `path` with every node placed under `parent` (the identity for a file loaded as a
/// scene; a scene file's object's transform otherwise). Object names come from the nodes'
/// (cleaned, unique against `names`), prefixed by `prefix` when one is given.
pub fn load_gltf(
    path: &Path,
    parent: Mat4,
    names: &mut Names,
    prefix: Option<&str>,
) -> Result<LoadedGltf, SceneError> {
    load(path, parent, names, prefix).map_err(|f| f.into_error(path))
}

fn load(
    path: &Path,
    parent: Mat4,
    names: &mut Names,
    prefix: Option<&str>,
) -> Result<LoadedGltf, Fail> {
    let file = path.display().to_string();
    let dir = path.parent().unwrap_or(Path::new(""));
    let loaded = document::read(path)?;
    let (document, buffers) = (&loaded.document, &loaded.buffers);
    let mut stats = LoadStats::default();
    let unused: Vec<&str> = document
        .extensions_used()
        .filter(|e| !document::SUPPORTED_EXTENSIONS.contains(e))
        .collect();
    if !unused.is_empty() {
        stats.notes.push(format!(
            "{file}: extensions used but not required, read past: {}",
            unused.join(", ")
        ));
    }
    let materials = material::convert(document, buffers, dir, &mut stats, &file)?;
    let default_material = materials.len() - 1;
    let mut placed = nodes::flatten(document)?;
    for node in &mut placed {
        node.world = parent * node.world;
    }
    let animations = animation::read(document, buffers)?;

    let mut built = Builder::new(&file, default_material);
    let mesh_nodes: Vec<_> = placed.iter().filter(|n| n.mesh.is_some()).collect();
    let single = mesh_nodes.len() == 1;
    for node in mesh_nodes {
        let Some(gltf_mesh) = node.mesh.and_then(|m| document.meshes().nth(m)) else {
            continue;
        };
        let mesh = built.mesh(&gltf_mesh, buffers)?;
        let name = match (prefix, single) {
            (Some(prefix), true) => names.unique(Some(prefix), prefix),
            (Some(prefix), false) => names.unique(Some(&format!("{prefix}_{}", node.name)), prefix),
            (None, _) => names.unique(Some(&node.name), &format!("node{}", node.node)),
        };
        built.add(node, mesh, name, animations.of(node, parent));
    }
    built.warn(&mut stats);
    let Builder {
        meshes, objects, ..
    } = built;
    let animation_count = document.animations().len();
    if animation_count > 1 {
        stats.warnings.push(format!(
            "{file}: the file has {animation_count} animations; bounce plays the first, \
             /animations/0"
        ));
    }
    let mut notes = Vec::new();
    let lights = lights::lights(document, &placed, &mut notes);
    stats
        .notes
        .extend(notes.into_iter().map(|n| format!("{file}: {n}")));
    let focus = world_centre(&meshes, &objects);
    let camera = lights::camera(document, &placed, focus);
    Ok(LoadedGltf {
        meshes,
        materials,
        objects,
        lights,
        camera,
        stats,
    })
}
