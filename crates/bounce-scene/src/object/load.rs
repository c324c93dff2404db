//! Turning a scene file's `mesh:` and `objects:` into loaded meshes (each file once) and the
//! objects that place them, with errors at the line and column of the offending object.

use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};

use super::file::ObjectFile;
use super::{Object, SceneMesh, Transform};
use crate::error::SceneError;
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

    fn add_mesh(&mut self, path: PathBuf, obj: LoadedObj) -> usize {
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
