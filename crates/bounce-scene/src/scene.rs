//! A loaded scene: mesh, materials, camera and lights, from a scene file or a bare OBJ.

use std::path::{Path, PathBuf};

use crate::bounds::Bounds;
use crate::camera::Camera;
use crate::error::SceneError;
use crate::light::{DirectionalLight, Light, LightKind, assign_light_names, default_light_names};
use crate::material::Material;
use crate::mesh::{LoadStats, Mesh};
use crate::obj::load_obj;
use crate::scene_file::SceneFile;
use crate::stage::{Staging, stage};

/// Every name [`Scene::features`] can return; pipelines condition passes on these.
pub const FEATURE_VOCABULARY: [&str; 4] = [
    "directional_light",
    "spot_light",
    "point_light",
    "textured_materials",
];

/// Vertical field of view of the camera a bare OBJ gets (that of the Cornell box camera).
const BARE_OBJ_FOV_DEGREES: f32 = 39.3;

#[derive(Clone, Debug)]
pub struct Scene {
    pub mesh: Mesh,
    pub materials: Vec<Material>,
    pub stats: LoadStats,
    /// `None` when the mesh has no triangles.
    pub bounds: Option<Bounds>,
    pub camera: Camera,
    /// Directions are unit length; every light has a unique name (given or assigned on load).
    /// Empty is fine: a scene with no light renders black (plus nothing indirect).
    pub lights: Vec<Light>,
    /// The file the scene was loaded from (the .ron, or the .obj for a bare mesh).
    pub source: PathBuf,
}

impl Scene {
    /// `.ron`: a scene file; `.obj`: a bare mesh as it is, framed by [`Camera::framing`] and lit
    /// by [`DirectionalLight::default_light`] (what tests of meshes want; the CLI and the viewer
    /// stage a bare mesh with [`Scene::load_staged`]). Anything else is an error.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("ron") => Self::load_scene_file(path),
            Some("obj") => Self::load_bare_obj(path),
            _ => Err(SceneError::UnsupportedExtension {
                path: path.to_path_buf(),
            }),
        }
    }

    /// Like [`Scene::load`], except that a bare `.obj` is staged ([`crate::stage`]): turned
    /// y-up if it is z-up, given a floor (or a floor and walls) under it, a three-quarter camera
    /// from the front and a light from the camera's side, so that its bounce light has something
    /// to land on. A scene file is loaded as it is: it says what it wants.
    pub fn load_staged(path: &Path, staging: Staging) -> Result<Scene, SceneError> {
        if !Self::is_bare_obj(path) {
            return Self::load(path);
        }
        let mut obj = load_obj(path)?;
        let staged = stage(&mut obj, staging);
        let mut lights = vec![Light::Directional(staged.light)];
        assign_light_names(&mut lights)?;
        Ok(Scene {
            camera: staged.camera,
            lights,
            mesh: obj.mesh,
            materials: obj.materials,
            stats: obj.stats,
            bounds: obj.bounds,
            source: path.to_path_buf(),
        })
    }

    /// Whether [`Scene::load`] reads `path` as a bare mesh (an `.obj`, in any case).
    pub fn is_bare_obj(path: &Path) -> bool {
        path.extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("obj"))
    }

    fn load_bare_obj(path: &Path) -> Result<Scene, SceneError> {
        let obj = load_obj(path)?;
        // Named like the shipped scenes' light, so a bare OBJ's passes are `shadow.sun`, ...
        let mut lights = vec![Light::Directional(DirectionalLight {
            name: Some("sun".to_owned()),
            ..DirectionalLight::default_light()
        })];
        assign_light_names(&mut lights)?;
        Ok(Scene {
            camera: Camera::framing(obj.bounds.as_ref(), BARE_OBJ_FOV_DEGREES),
            lights,
            mesh: obj.mesh,
            materials: obj.materials,
            stats: obj.stats,
            bounds: obj.bounds,
            source: path.to_path_buf(),
        })
    }

    fn load_scene_file(path: &Path) -> Result<Scene, SceneError> {
        let file = SceneFile::read(path)?;
        let invalid = |e: SceneError| SceneError::InvalidScene {
            path: path.to_path_buf(),
            reason: e.to_string(),
        };
        if let Some(camera) = &file.camera {
            camera.validate().map_err(invalid)?;
        }
        let mut lights = file
            .lights
            .into_iter()
            .enumerate()
            .map(|(i, light)| {
                light.validate().map_err(|e| SceneError::InvalidScene {
                    path: path.to_path_buf(),
                    reason: format!("lights[{i}] ({} light): {e}", light.kind().as_str()),
                })?;
                Ok(light.normalised())
            })
            .collect::<Result<Vec<_>, SceneError>>()?;
        // Names are checked against each other, so after every light is known to be valid.
        assign_light_names(&mut lights).map_err(invalid)?;

        let mesh_path = path.parent().unwrap_or(Path::new("")).join(&file.mesh);
        let obj = load_obj(&mesh_path)?;
        let camera = file
            .camera
            .unwrap_or_else(|| Camera::framing(obj.bounds.as_ref(), BARE_OBJ_FOV_DEGREES));
        Ok(Scene {
            mesh: obj.mesh,
            materials: obj.materials,
            stats: obj.stats,
            bounds: obj.bounds,
            camera,
            lights,
            source: path.to_path_buf(),
        })
    }

    /// The names (from [`FEATURE_VOCABULARY`], in its order) of what this scene has, so the
    /// pipeline compiler can cull passes for effects the scene does not call for.
    pub fn features(&self) -> Vec<&'static str> {
        let textured = self.mesh.draws.iter().any(|d| {
            self.materials
                .get(d.material)
                .is_some_and(|m| m.albedo_texture.is_some())
        });
        FEATURE_VOCABULARY
            .into_iter()
            .filter(|&feature| match feature {
                "textured_materials" => textured,
                light => self.lights.iter().any(|l| l.feature() == light),
            })
            .collect()
    }

    pub fn has_feature(&self, feature: &str) -> bool {
        self.features().contains(&feature)
    }

    /// One entry per light, in declaration order: what the pipeline compiler instantiates its
    /// per-light templates for. The names are the lights' own; a scene built in code with
    /// unnamed lights gets the defaults [`Scene::load`] would assign (`spot0`, ...).
    pub fn light_instances(&self) -> Vec<LightInstance> {
        default_light_names(&self.lights)
            .into_iter()
            .zip(&self.lights)
            .map(|(name, light)| LightInstance {
                name,
                kind: light.kind(),
                indirect: light.indirect(),
            })
            .collect()
    }
}

/// A light as the pipeline compiler sees it: which passes to instantiate and under what name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LightInstance {
    /// Unique in the scene, `[A-Za-z0-9_]+`: it becomes part of pass and texture names.
    pub name: String,
    pub kind: LightKind,
    /// `false`: shadows and direct light only, no RSM and no indirect gather for this light.
    pub indirect: bool,
}
