//! Turning a scene file's `mesh:` and `objects:` into loaded meshes (each file once) and the
//! objects that place them, with errors at the line and column of the offending object.

use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};

use super::file::ObjectFile;
use super::{Object, SceneMesh, Transform};
use crate::error::SceneError;
use crate::gltf::{LoadedGltf, Names, is_gltf, load_gltf};
use crate::light::is_valid_light_name;
use crate::material::Material;
use crate::obj::{LoadedObj, load_obj};
use crate::ron_spans::{LineCol, list_items};

/// The name of the object a scene file's `mesh:` becomes.
const MESH_OBJECT_NAME: &str = "mesh";

/// What a scene's geometry is made of, before it is baked into one world mesh.
pub struct Objects {
    pub meshes: Vec<SceneMesh>,
    /// Every mesh's materials, in the order the meshes were loaded.
    pub materials: Vec<Material>,
    pub objects: Vec<Object>,
}

impl Objects {
    pub fn empty() -> Objects {
        Objects {
            meshes: Vec::new(),
            materials: Vec::new(),
            objects: Vec::new(),
        }
    }

    /// A loaded glTF's meshes (all indexing one block of the file's materials) and its
    /// objects. The file's own warnings and notes go with its first mesh, so the scene's
    /// statistics say them once.
    pub fn add_gltf(&mut self, gltf: LoadedGltf) {
        let first_material = self.materials.len();
        let material_count = gltf.materials.len();
        let base = self.meshes.len();
        let mut file_stats = Some(gltf.stats);
        for (label, obj) in gltf.meshes {
            let mut stats = obj.stats;
            if let Some(file) = file_stats.take() {
                stats.warnings.extend(file.warnings);
                stats.notes.extend(file.notes);
                stats.albedo_clamped += file.albedo_clamped;
            }
            self.meshes.push(SceneMesh {
                path: label,
                mesh: obj.mesh,
                first_material,
                material_count,
                stats,
                bounds: obj.bounds,
            });
        }
        self.materials.extend(gltf.materials);
        self.objects
            .extend(gltf.objects.into_iter().map(|o| Object {
                name: o.name,
                mesh: base + o.mesh,
                transform: o.transform,
                animation: o.animation,
            }));
    }

    /// One mesh, placed as it is: a bare OBJ, or a scene file's `mesh:`.
    pub fn single(path: PathBuf, obj: LoadedObj) -> Objects {
        let mut objects = Objects {
            meshes: Vec::new(),
            materials: Vec::new(),
            objects: Vec::new(),
        };
        let mesh = objects.add_mesh(path, obj);
        objects.objects.push(Object {
            name: MESH_OBJECT_NAME.to_owned(),
            mesh,
            transform: Transform::IDENTITY,
            animation: None,
        });
        objects
    }

    pub fn add_mesh(&mut self, path: PathBuf, obj: LoadedObj) -> usize {
        let first_material = self.materials.len();
        self.meshes.push(SceneMesh::new(
            path,
            obj.mesh,
            &obj.materials,
            first_material,
            obj.stats,
            obj.bounds,
        ));
        self.materials.extend(obj.materials);
        self.meshes.len() - 1
    }
}

/// Loads the scene file `path`'s geometry: its `mesh` (an error there is the OBJ's own, as it
/// always was) and its `objects`, whose errors name `path`, the object's line and column (found
/// in `text`, the file's contents), its index and its name. Neither is [`SceneError::NoGeometry`].
// Whole: one loop over the entries; the loaded meshes and names it keeps serve every error.
pub fn load_objects(
    path: &Path,
    text: &str,
    mesh: Option<&Path>,
    entries: &[ObjectFile],
) -> Result<Objects, SceneError> {
    let dir = path.parent().unwrap_or(Path::new(""));
    // Mesh files by a key that makes `a/../m.obj` and `m.obj` the same file.
    let mut loaded: HashMap<PathBuf, usize> = HashMap::new();
    let key = |p: &Path| fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    // Names so far, with where each came from (for the duplicate's message).
    let mut names: HashMap<String, String> = HashMap::new();

    let mut objects = match mesh {
        Some(mesh) if is_gltf(&dir.join(mesh)) => {
            let mesh_path = dir.join(mesh);
            let mut taken = Names::default();
            let gltf = load_gltf(
                &mesh_path,
                glam::Mat4::IDENTITY,
                &mut taken,
                Some(MESH_OBJECT_NAME),
            )?;
            let mut objects = Objects::empty();
            for object in &gltf.objects {
                names.insert(
                    object.name.clone(),
                    "a node of the scene's `mesh:`".to_owned(),
                );
            }
            objects.add_gltf(gltf);
            objects
        }
        Some(mesh) => {
            let mesh_path = dir.join(mesh);
            let obj = load_obj(&mesh_path)?;
            loaded.insert(key(&mesh_path), 0);
            names.insert(
                MESH_OBJECT_NAME.to_owned(),
                "the object that the scene's `mesh:` becomes".to_owned(),
            );
            Objects::single(mesh_path, obj)
        }
        None => Objects {
            meshes: Vec::new(),
            materials: Vec::new(),
            objects: Vec::new(),
        },
    };
    if mesh.is_none() && entries.is_empty() {
        return Err(SceneError::NoGeometry {
            path: path.to_path_buf(),
        });
    }

    let starts = list_items(text, "objects");
    for (index, entry) in entries.iter().enumerate() {
        // The scanner finds every entry of a file RON has parsed; (1, 1) should it not.
        let at = starts
            .get(index)
            .copied()
            .unwrap_or(LineCol { line: 1, col: 1 });
        let fail = |reason: String| SceneError::InvalidObject {
            path: path.to_path_buf(),
            line: at.line,
            col: at.col,
            index,
            name: entry.name.clone(),
            reason,
        };
        if !is_valid_light_name(&entry.name) {
            return Err(fail(
                "an object's name must be one or more of A-Z, a-z, 0-9 and _ (like a light's, \
                 it will name per-object resources)"
                    .into(),
            ));
        }
        if let Some(first) = names.get(&entry.name) {
            return Err(fail(format!(
                "the name is already taken by {first}: object names must be unique"
            )));
        }
        names.insert(
            entry.name.clone(),
            format!("objects[{index}] at {}:{}", at.line, at.col),
        );
        let transform = entry.transform.validate().map_err(fail)?;
        let animation = entry
            .animation
            .as_ref()
            .map(|a| a.validate())
            .transpose()
            .map_err(fail)?;

        let mesh_path = dir.join(&entry.mesh);
        if is_gltf(&mesh_path) {
            let placed =
                place_gltf(&mesh_path, entry, transform, animation, &names).map_err(fail)?;
            for object in &placed.objects {
                names.insert(
                    object.name.clone(),
                    format!("a node of objects[{index}] at {}:{}", at.line, at.col),
                );
            }
            objects.add_gltf(placed);
            continue;
        }
        let mesh = match loaded.get(&key(&mesh_path)) {
            Some(&mesh) => mesh,
            None => {
                let obj =
                    load_obj(&mesh_path).map_err(|e| fail(format!("cannot load its mesh: {e}")))?;
                let mesh = objects.add_mesh(mesh_path.clone(), obj);
                loaded.insert(key(&mesh_path), mesh);
                mesh
            }
        };
        objects.objects.push(Object {
            name: entry.name.clone(),
            mesh,
            transform,
            animation,
        });
    }
    Ok(objects)
}

/// A scene file's object whose mesh is a glTF: the file's nodes under the object's transform,
/// named `<object>` (one node) or `<object>_<node>`. An animation of the object applies to a
/// file of one unanimated node; the file's own lights and camera are not the scene's (a scene
/// file says its own).
fn place_gltf(
    path: &Path,
    entry: &ObjectFile,
    transform: Transform,
    animation: Option<crate::object::Animation>,
    taken: &HashMap<String, String>,
) -> Result<LoadedGltf, String> {
    let mut names = Names::with_taken(taken.keys().cloned());
    let mut gltf = load_gltf(path, transform.matrix(), &mut names, Some(&entry.name))
        .map_err(|e| format!("cannot load its mesh: {e}"))?;
    if let Some(animation) = animation {
        match gltf.objects.as_mut_slice() {
            [only] if only.animation.is_none() => only.animation = Some(animation),
            _ => {
                return Err(format!(
                    "{}: an animation in the scene file applies to a glTF of one node without                      animations of its own; this one has {} mesh nodes{}",
                    path.display(),
                    gltf.objects.len(),
                    if gltf.objects.iter().any(|o| o.animation.is_some()) {
                        " and animates them"
                    } else {
                        ""
                    }
                ));
            }
        }
    }
    if !gltf.lights.is_empty() || gltf.camera.is_some() {
        gltf.stats.notes.push(format!(
            "{}: its lights and camera are not used: the scene file gives the scene's",
            path.display()
        ));
    }
    Ok(gltf)
}
