//! Everything about the scene on the CPU: meshes, the objects that place them (with their
//! animations), materials, textures, camera, lights, bounds and
//! the light-space math the renderer needs. This crate never sees wgpu: it hands the GPU crate
//! plain arrays and matrices.
//!
//! Conventions (shared with the shaders, see `shared/design/RADIOMETRY.md`):
//! - right-handed world space; clip depth 0..1 (WebGPU), clip y up;
//! - a light's `direction` (directional, spot) is the direction in which its light travels;
//! - a spot or point light's intensity is in W/sr with lengths in scene units: it gives the
//!   irradiance `I cos / d²` with `d` in scene units, comparable to a directional `E_L`;
//! - material albedo is linear; textures are sRGB-encoded and decoded on sampling / upload.

mod basis;
mod bounds;
mod camera;
mod error;
mod gltf;
mod light;
mod material;
mod mesh;
mod obj;
mod object;
mod orbit;
mod ron_spans;
mod scene;
mod scene_file;
pub mod stage;
mod texture;

pub use bounce_graph::EffectsSetting;
pub use bounds::Bounds;
pub use camera::Camera;
pub use error::SceneError;
pub use gltf::{LUMENS_PER_WATT, SAMPLES_PER_SECOND, STEP_SECONDS};
pub use light::{
    AnimatedLight, CubeLightView, DirectionalLight, Light, LightFile, LightKind, LightView,
    PerspectiveLightView, PointLight, SpotLight, assign_light_names, cube_face_uv,
    default_light_names, is_valid_light_name, perspective_texel_solid_angle, spot_falloff,
};
pub use material::{Material, Sampling, Wrap};
pub use mesh::{Draw, LoadStats, Mesh};
pub use obj::{LoadedObj, load_obj};
pub use object::file::{AnimationFile, KeyframeFile, ObjectFile, ScaleFile, TransformFile};
pub use object::{Animation, Keyframe, Object, SceneMesh, Transform, WorldGeometry};
pub use orbit::Orbit;
pub use scene::{FEATURE_VOCABULARY, LightInstance, Scene};
pub use scene_file::SceneFile;
pub use stage::{Stage, Staging, UpAxis};
pub use texture::{TextureImage, srgb_decode, srgb_encode, srgb_to_linear};

/// glam is part of this crate's API (`Vec3`, `Mat4` in public fields); re-exported so that
/// users get the same version.
pub use glam;
