//! A loaded scene: meshes placed as objects, materials, camera and lights, from a scene file or
//! a bare OBJ.

use std::fs;
use std::path::{Path, PathBuf};

use glam::Mat4;

use crate::EffectsSetting;
use crate::bounds::Bounds;
use crate::camera::Camera;
use crate::error::SceneError;
use crate::gltf::{Names, is_gltf, load_gltf};
use crate::light::{
    AnimatedLight, DirectionalLight, Light, LightFile, LightKind, assign_light_names,
    default_light_names,
};
use crate::material::Material;
use crate::mesh::{LoadStats, Mesh};
use crate::obj::{LoadedObj, load_obj};
use crate::object::{
    Animation, Object, Objects, SceneMesh, Transform, WorldGeometry, bake, load_objects,
};
use crate::scene_file::SceneFile;
use crate::stage::{Stage, Staging, stage, stage_around};

/// Every object's transform at time 0, before a scene exists to ask.
fn transforms(objects: &Objects) -> Vec<Transform> {
    objects
        .objects
        .iter()
        .map(|o| o.transform_at(0.0))
        .collect()
}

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
    /// Every object's triangles in world space, placed as at time 0: what the renderer, the
    /// reference renderer and the BVH draw today ([`Scene::world_geometry_at`] bakes it).
    pub mesh: Mesh,
    /// Every mesh file's materials, one list; `mesh`'s draws index it.
    pub materials: Vec<Material>,
    pub stats: LoadStats,
    /// Of `mesh` (the placed objects); `None` when it has no triangles.
    pub bounds: Option<Bounds>,
    /// The mesh files, each loaded once however many objects draw it, in their own space.
    pub meshes: Vec<SceneMesh>,
    /// Names unique. A scene file's `mesh:` (and a bare OBJ) is the object named `mesh`, with the
    /// identity transform.
    pub objects: Vec<Object>,
    /// The time in seconds the objects are placed at ([`Scene::place_at`]): `mesh` holds them
    /// there, and [`Scene::object_transforms`] says where each stands.
    pub time: f32,
    pub camera: Camera,
    /// Directions are unit length; every light has a unique name (given or assigned on load).
    /// Empty is fine: a scene with no light renders black (plus nothing indirect). An animated
    /// light stands where [`Scene::place_at`] placed it.
    pub lights: Vec<Light>,
    /// The lights with an animation, in light order: where each rests and how it moves.
    pub animated_lights: Vec<AnimatedLight>,
    /// The file the scene was loaded from (the .ron, or the .obj for a bare mesh).
    pub source: PathBuf,
    /// A scene file's `effects:` (Manual for a bare mesh or a glTF file).
    pub effects: EffectsSetting,
}

impl Scene {
    /// `.ron`: a scene file; `.obj`: a bare mesh as it is, framed by [`Camera::framing`] and lit
    /// by [`DirectionalLight::default_light`] (what tests of meshes want; the CLI and the viewer
    /// stage a bare mesh with [`Scene::load_staged`]); `.gltf`, `.glb`: a glTF's default scene
    /// with its lights and camera (without lights, lit as a bare OBJ). Anything else is an
    /// error.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("ron") => Self::load_scene_file(path),
            Some("obj") => Self::load_bare_obj(path),
            Some("gltf" | "glb") => Self::load_gltf(path, None),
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
        if is_gltf(path) {
            return Self::load_gltf(path, Some(staging.stage));
        }
        if !Self::is_bare_obj(path) {
            return Self::load(path);
        }
        let mut obj = load_obj(path)?;
        let staged = stage(&mut obj, staging);
        let mut lights = vec![Light::Directional(staged.light)];
        assign_light_names(&mut lights)?;
        let objects = Objects::single(path.to_path_buf(), obj);
        Self::assemble(path, objects, Some(staged.camera), lights)
    }

    /// Whether [`Scene::load`] reads `path` as a bare mesh (an `.obj`, in any case).
    pub fn is_bare_obj(path: &Path) -> bool {
        path.extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("obj"))
    }

    /// Whether [`Scene::load`] reads `path` as a glTF (`.gltf` or `.glb`, in any case).
    pub fn is_gltf(path: &Path) -> bool {
        is_gltf(path)
    }

    /// A glTF as a scene: its nodes as objects, its lights and its first perspective camera
    /// (else framed as a bare OBJ is). Without lights it is lit like a bare OBJ: by the default
    /// light (`stage: None`, what [`Scene::load`] does), or staged: the stage's floor (walls)
    /// as an object named `stage`, the stage's light and camera (the file's camera only with
    /// [`Stage::None`], since it may stand outside the walls).
    fn load_gltf(path: &Path, stage: Option<Stage>) -> Result<Scene, SceneError> {
        let mut names = Names::default();
        let gltf = load_gltf(path, Mat4::IDENTITY, &mut names, None)?;
        let mut camera = gltf.camera;
        let mut lights = gltf.lights.clone();
        let mut objects = Objects::empty();
        objects.add_gltf(gltf);
        if lights.is_empty() {
            match stage {
                None => {
                    lights.push(Light::Directional(DirectionalLight {
                        name: Some("sun".to_owned()),
                        ..DirectionalLight::default_light()
                    }));
                }
                Some(stage) => {
                    let placed = bake(&objects.meshes, &objects.objects, &transforms(&objects))
                        .map_err(|e| SceneError::WorldMesh {
                            path: path.to_path_buf(),
                            index: e.object,
                            name: String::new(),
                            reason: e.reason,
                        })?;
                    let (geometry, staged) = stage_around(placed.bounds, stage);
                    if let Some(geometry) = geometry {
                        let mesh = objects.add_mesh(PathBuf::from("stage"), geometry);
                        objects.objects.push(Object {
                            name: names.unique(Some("stage"), "stage"),
                            mesh,
                            transform: Transform::IDENTITY,
                            animation: None,
                        });
                    }
                    lights.push(Light::Directional(staged.light));
                    // The stage is built round the stage's camera (the walls behind the model
                    // as it sees it); the file's camera may stand outside them.
                    if stage != Stage::None || camera.is_none() {
                        camera = Some(staged.camera);
                    }
                }
            }
        }
        assign_light_names(&mut lights)?;
        Self::assemble(path, objects, camera, lights)
    }

    fn load_bare_obj(path: &Path) -> Result<Scene, SceneError> {
        let obj = load_obj(path)?;
        // Named like the shipped scenes' light, so a bare OBJ's passes are `shadow.sun`, ...
        let mut lights = vec![Light::Directional(DirectionalLight {
            name: Some("sun".to_owned()),
            ..DirectionalLight::default_light()
        })];
        assign_light_names(&mut lights)?;
        let objects = Objects::single(path.to_path_buf(), obj);
        Self::assemble(path, objects, None, lights)
    }

    /// A scene of one mesh built in code (tests, generators): the object `mesh`, untransformed,
    /// with the bounds of its triangles. `source` names it in errors.
    pub fn from_mesh(
        source: PathBuf,
        mesh: Mesh,
        materials: Vec<Material>,
        camera: Camera,
        lights: Vec<Light>,
    ) -> Result<Scene, SceneError> {
        let bounds = mesh.bounds();
        let obj = LoadedObj {
            stats: LoadStats {
                triangles: mesh.triangle_count(),
                ..LoadStats::default()
            },
            mesh,
            materials,
            bounds,
        };
        let objects = Objects::single(source.clone(), obj);
        Self::assemble(&source, objects, Some(camera), lights)
    }

    /// The scene with its world mesh baked at time 0, and `camera` or, without one, a camera
    /// framing that mesh (so the framing sees the objects where they are placed).
    fn assemble(
        source: &Path,
        objects: Objects,
        camera: Option<Camera>,
        lights: Vec<Light>,
    ) -> Result<Scene, SceneError> {
        let Objects {
            meshes,
            materials,
            objects,
        } = objects;
        let framed = camera.is_none();
        let mut scene = Scene {
            mesh: Mesh::default(),
            materials,
            stats: LoadStats::default(),
            bounds: None,
            meshes,
            objects,
            time: 0.0,
            camera: camera.unwrap_or_else(|| Camera::framing(None, BARE_OBJ_FOV_DEGREES)),
            lights,
            animated_lights: Vec::new(),
            source: source.to_path_buf(),
            effects: EffectsSetting::Manual,
        };
        scene.place_at(0.0)?;
        if framed {
            scene.camera = Camera::framing(scene.bounds.as_ref(), BARE_OBJ_FOV_DEGREES);
        }
        Ok(scene)
    }

    /// Every object's world transform at `t` seconds (its animation applied), in object order.
    /// Deterministic, and finite for every `t` (a non-finite `t` is read as 0).
    pub fn object_transforms_at(&self, t: f32) -> Vec<Transform> {
        self.objects.iter().map(|o| o.transform_at(t)).collect()
    }

    /// The objects' meshes placed by their transforms at `t` seconds and concatenated into one
    /// world-space mesh, with its bounds: what [`Scene::mesh`] and [`Scene::bounds`] hold for
    /// `t = 0`. Normals go through the inverse transpose, so they stay perpendicular to their
    /// surfaces under non-uniform scale; each object keeps its mesh's materials.
    ///
    /// The GPU draws each object from its mesh and transform (`bounce_gpu::SceneGeometry`);
    /// this baked mesh is what the CPU reference renderer and the scene's bounds are made of.
    pub fn world_geometry_at(&self, t: f32) -> Result<WorldGeometry, SceneError> {
        bake(&self.meshes, &self.objects, &self.object_transforms_at(t)).map_err(|e| {
            SceneError::WorldMesh {
                path: self.source.clone(),
                index: e.object,
                name: self
                    .objects
                    .get(e.object)
                    .map_or_else(String::new, |o| o.name.clone()),
                reason: e.reason,
            }
        })
    }

    /// Whether any object or light has an animation: only then does the scene change with time.
    pub fn is_animated(&self) -> bool {
        self.objects_are_animated() || !self.animated_lights.is_empty()
    }

    /// Whether any object has an animation.
    pub fn objects_are_animated(&self) -> bool {
        self.objects.iter().any(|o| o.animation.is_some())
    }

    /// Places the objects and the lights as at `t` seconds: [`Scene::mesh`], its bounds and
    /// statistics become [`Scene::world_geometry_at`]`(t)` (baked again: a caller may have
    /// changed an object's own transform), and each animated light stands where its animation
    /// has it (the camera stays where it is).
    pub fn place_at(&mut self, t: f32) -> Result<(), SceneError> {
        let world = self.world_geometry_at(t)?;
        self.mesh = world.mesh;
        self.stats = world.stats;
        self.bounds = world.bounds;
        for animated in &self.animated_lights {
            if let Some(light) = self.lights.get_mut(animated.index) {
                *light = animated.at(t);
            }
        }
        self.time = t;
        Ok(())
    }

    /// Light `index` stands where it stands now at the scene's time, and its animation (if it
    /// has one) moves it from there: its rest becomes the pose the animation takes to it. For a
    /// change made to a light by hand (a command-line override, a slider), which the next
    /// [`Scene::place_at`] would otherwise undo.
    pub fn rest_light_where_it_stands(&mut self, index: usize) {
        let Some(light) = self.lights.get(index) else {
            return;
        };
        for animated in self.animated_lights.iter_mut().filter(|a| a.index == index) {
            let motion = animated.animation.motion_at(self.time);
            let back = Transform {
                translation: -motion.translation,
                rotation: motion.rotation.inverse(),
                scale: glam::Vec3::ONE,
            };
            animated.rest = light.moved_by(&back);
        }
    }

    /// Gives the lights their animations (`animations[i]` the `i`th light's, of the same length)
    /// and places them at the scene's time. Where they stand now is where they rest.
    pub fn animate_lights(&mut self, animations: Vec<Option<Animation>>) -> Result<(), SceneError> {
        self.animated_lights = animations
            .into_iter()
            .enumerate()
            .filter_map(|(index, animation)| {
                let rest = self.lights.get(index)?.clone();
                Some(AnimatedLight {
                    index,
                    rest,
                    animation: animation?,
                })
            })
            .collect();
        self.place_at(self.time)
    }

    /// Every object's world transform where [`Scene::place_at`] placed them.
    pub fn object_transforms(&self) -> Vec<Transform> {
        self.object_transforms_at(self.time)
    }

    /// The object named `name`, if there is one.
    pub fn object(&self, name: &str) -> Option<&Object> {
        self.objects.iter().find(|o| o.name == name)
    }

    /// Where the object named `name` is in `objects` (and in the transforms of
    /// [`Scene::object_transforms_at`]).
    pub fn object_index(&self, name: &str) -> Option<usize> {
        self.objects.iter().position(|o| o.name == name)
    }

    fn load_scene_file(path: &Path) -> Result<Scene, SceneError> {
        // The text is kept, not only parsed: errors in objects are reported at their line.
        let text = fs::read_to_string(path).map_err(|error| SceneError::Io {
            path: path.to_path_buf(),
            error,
        })?;
        let file = SceneFile::parse(&text, path)?;
        let invalid = |e: SceneError| SceneError::InvalidScene {
            path: path.to_path_buf(),
            reason: e.to_string(),
        };
        if let Some(camera) = &file.camera {
            camera.validate().map_err(invalid)?;
        }
        let mut lights = Vec::with_capacity(file.lights.len());
        let mut animations = Vec::with_capacity(file.lights.len());
        for (i, LightFile { light, animation }) in file.lights.into_iter().enumerate() {
            let at = |e: String| SceneError::InvalidScene {
                path: path.to_path_buf(),
                reason: format!("lights[{i}] ({} light): {e}", light.kind().as_str()),
            };
            light.validate().map_err(|e| at(e.to_string()))?;
            let animation = animation.map(|a| a.validate()).transpose();
            animations.push(animation.map_err(|e| at(format!("animation: {e}")))?);
            lights.push(light.normalised());
        }
        // Names are checked against each other, so after every light is known to be valid.
        assign_light_names(&mut lights).map_err(invalid)?;

        file.effects
            .validate()
            .map_err(|reason| SceneError::InvalidScene {
                path: path.to_path_buf(),
                reason: format!("effects: {reason}"),
            })?;
        let objects = load_objects(path, &text, file.mesh.as_deref(), &file.objects)?;
        let mut scene = Self::assemble(path, objects, file.camera, lights)?;
        scene.effects = file.effects;
        scene.animate_lights(animations)?;
        Ok(scene)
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
