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

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{Mat3, Mat4, Vec3};

pub use animation::{SAMPLES_PER_SECOND, STEP_SECONDS};
pub use lights::LUMENS_PER_WATT;
pub(crate) use names::Names;

use crate::camera::Camera;
use crate::error::SceneError;
use crate::light::Light;
use crate::material::Material;
use crate::mesh::{LoadStats, Mesh};
use crate::obj::LoadedObj;
use crate::object::{Animation, Transform};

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

// Whole: one pass over the placed nodes, with the mesh cache and the lists it fills.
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

    let mut meshes: Vec<(PathBuf, LoadedObj)> = Vec::new();
    let mut by_index: HashMap<usize, usize> = HashMap::new();
    let mut objects = Vec::new();
    let (mut skipped, mut morphed, mut skinned, mut hidden) = (vec![], vec![], vec![], vec![]);
    let mesh_nodes: Vec<_> = placed.iter().filter(|n| n.mesh.is_some()).collect();
    let single = mesh_nodes.len() == 1;
    for node in mesh_nodes {
        let Some(gltf_mesh) = node.mesh.and_then(|m| document.meshes().nth(m)) else {
            continue;
        };
        let mesh = match by_index.get(&gltf_mesh.index()) {
            Some(&m) => m,
            None => {
                let converted = mesh::convert(&gltf_mesh, buffers, default_material)?;
                skipped.extend(converted.skipped);
                if converted.morphed {
                    morphed.push(format!("/meshes/{}", gltf_mesh.index()));
                }
                let bounds = converted.mesh.bounds();
                let obj = LoadedObj {
                    mesh: converted.mesh,
                    materials: Vec::new(),
                    stats: converted.stats,
                    bounds,
                };
                meshes.push((
                    PathBuf::from(format!("{file}#/meshes/{}", gltf_mesh.index())),
                    obj,
                ));
                by_index.insert(gltf_mesh.index(), meshes.len() - 1);
                meshes.len() - 1
            }
        };
        if node.skinned {
            skinned.push(format!("/nodes/{}", node.node));
        }
        let name = match (prefix, single) {
            (Some(prefix), true) => names.unique(Some(prefix), prefix),
            (Some(prefix), false) => names.unique(Some(&format!("{prefix}_{}", node.name)), prefix),
            (None, _) => names.unique(Some(&node.name), &format!("node{}", node.node)),
        };
        if let Some((transform, animation)) = animations.of(node, parent) {
            objects.push(GltfObject {
                name,
                mesh,
                transform,
                animation: Some(animation),
            });
            continue;
        }
        match place(&node.world) {
            Placement::Transform(transform) => objects.push(GltfObject {
                name,
                mesh,
                transform,
                animation: None,
            }),
            Placement::Sheared => {
                let (label, source) = &meshes[mesh];
                let baked = bake(source, &node.world);
                let label = PathBuf::from(format!("{}@/nodes/{}", label.display(), node.node));
                meshes.push((label, baked));
                objects.push(GltfObject {
                    name,
                    mesh: meshes.len() - 1,
                    transform: Transform::IDENTITY,
                    animation: None,
                });
            }
            Placement::Flat => hidden.push(format!("/nodes/{}", node.node)),
        }
    }
    warn(
        &mut stats,
        &file,
        &skipped,
        "primitives are not triangles (points or lines) or have no POSITION; skipped",
    );
    warn(
        &mut stats,
        &file,
        &morphed,
        "meshes have morph targets, which bounce does not support; drawn in their base shape",
    );
    warn(
        &mut stats,
        &file,
        &skinned,
        "nodes are skinned, which bounce does not support; drawn unskinned at their node's transform",
    );
    warn(
        &mut stats,
        &file,
        &hidden,
        "nodes have a world matrix that flattens them (a zero scale); not drawn",
    );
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

fn warn(stats: &mut LoadStats, file: &str, pointers: &[String], what: &str) {
    if !pointers.is_empty() {
        let count = pointers.len();
        stats
            .warnings
            .push(format!("{file}: {count} {what}: {}", pointers.join(", ")));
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
fn world_centre(meshes: &[(PathBuf, LoadedObj)], objects: &[GltfObject]) -> Option<Vec3> {
    let mut bounds: Option<crate::bounds::Bounds> = None;
    for object in objects {
        let Some(b) = meshes.get(object.mesh).and_then(|(_, m)| m.bounds) else {
            continue;
        };
        let matrix = object.transform.matrix();
        for corner in b.corners() {
            let p = matrix.transform_point3(corner);
            match &mut bounds {
                Some(bounds) => bounds.include(p),
                None => bounds = crate::bounds::Bounds::from_points([p]),
            }
        }
    }
    bounds.map(|b| b.center())
}
