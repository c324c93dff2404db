//! The one error type of the crate. Every variant that comes from a file names that file first,
//! so a message can be read without its context ("assets/x.obj: vertex 12 has ...").

use std::path::PathBuf;

use thiserror::Error;

use crate::light::LightKind;

#[derive(Debug, Error)]
pub enum SceneError {
    /// The reason is part of the message and deliberately not an error `source`: printed with its
    /// chain (anyhow's `{:#}`) it would appear twice.
    #[error("{}: cannot read: {error}", path.display())]
    Io {
        path: PathBuf,
        error: std::io::Error,
    },

    #[error(
        "{}: unsupported scene file: expected a .ron scene file, a bare .obj mesh or a \
         .gltf/.glb",
        path.display()
    )]
    UnsupportedExtension { path: PathBuf },

    /// A glTF file that cannot be used. `at` is the JSON pointer of the offending part
    /// (`/accessors/3`, `/meshes/0/primitives/1`), empty for the file as a whole; it is written
    /// as a URI fragment after the file (`model.glb#/accessors/3`).
    #[error("{}{}{at}: {reason}", path.display(), if at.is_empty() { "" } else { "#" })]
    Gltf {
        path: PathBuf,
        at: String,
        reason: String,
    },

    #[error("{}: cannot parse OBJ: {reason}", path.display())]
    ObjParse { path: PathBuf, reason: String },

    /// `index` is the index as written in the file (1-based, or negative for relative indices);
    /// `count` is how many elements of that kind it could refer to.
    #[error(
        "{}:{line}: face refers to {kind} {index}, but there are only {count}",
        path.display()
    )]
    IndexOutOfRange {
        path: PathBuf,
        line: usize,
        kind: &'static str,
        index: i64,
        count: usize,
    },

    /// `vertex` is the 1-based `v` number of the OBJ file (the number a face uses to refer to it).
    #[error(
        "{}: vertex {vertex} has a non-finite position ({}, {}, {})",
        path.display(), position[0], position[1], position[2]
    )]
    NonFinitePosition {
        path: PathBuf,
        vertex: usize,
        position: [f32; 3],
    },

    #[error("{}: {count} vertices do not fit 32-bit indices", path.display())]
    TooManyVertices { path: PathBuf, count: usize },

    /// An error in a material library; `path` is the .mtl, `obj` the file that uses it.
    #[error("{}: {reason} (material library of {})", path.display(), obj.display())]
    Material {
        path: PathBuf,
        obj: PathBuf,
        reason: String,
    },

    /// `texture` is the path that was tried (resolved against the OBJ's folder).
    #[error(
        "{}: cannot load texture (map_Kd of material '{material}' in {}, used by {}): {reason}",
        texture.display(), mtl.display(), obj.display()
    )]
    Texture {
        texture: PathBuf,
        material: String,
        mtl: PathBuf,
        obj: PathBuf,
        reason: String,
    },

    #[error(
        "{}: material '{material}' has a texture, but some of its faces have no texture coordinates",
        path.display()
    )]
    MissingTexcoords { path: PathBuf, material: String },

    /// A syntax or schema error in a scene file, with the position RON reports.
    #[error("{}:{line}:{col}: {reason}", path.display())]
    SceneSyntax {
        path: PathBuf,
        line: usize,
        col: usize,
        reason: String,
    },

    /// An entry of a scene file's `objects` list that parses but is unusable (a zero or
    /// non-finite scale, a duplicate name, a mesh that cannot be loaded, ...); `line:col` is
    /// where the entry starts.
    #[error("{}:{line}:{col}: objects[{index}] ({name:?}): {reason}", path.display())]
    InvalidObject {
        path: PathBuf,
        line: usize,
        col: usize,
        index: usize,
        name: String,
        reason: String,
    },

    /// A scene file with neither `mesh:` nor any `objects:`.
    #[error(
        "{}: the scene has no geometry: give it a `mesh: \"file.obj\"`, a list \
         `objects: [(name: .., mesh: ..), ..]`, or both",
        path.display()
    )]
    NoGeometry { path: PathBuf },

    /// The objects' meshes, placed, do not fit one 32-bit index buffer, or a placed position
    /// overflows f32.
    #[error("{}: objects[{index}] ({name:?}): {reason}", path.display())]
    WorldMesh {
        path: PathBuf,
        index: usize,
        name: String,
        reason: String,
    },

    /// A scene file that parses but describes something unusable (a degenerate camera, a zero
    /// light direction, ...).
    #[error("{}: {reason}", path.display())]
    InvalidScene { path: PathBuf, reason: String },

    #[error("invalid camera: {0}")]
    InvalidCamera(&'static str),

    #[error("invalid light: {0}")]
    InvalidLight(String),

    #[error("cannot fit the light view: {0}")]
    LightFit(&'static str),

    /// A light name that cannot become part of a pass or texture name.
    #[error(
        "lights[{index}] ({} light): name {name:?} must be one or more of A-Z, a-z, 0-9 and _ \
         (it becomes part of pass and texture names)",
        kind.as_str()
    )]
    InvalidLightName {
        index: usize,
        kind: LightKind,
        name: String,
    },

    /// Two lights with the same name; `how` says which one got it by default, if one did.
    #[error(
        "lights[{second}] is named {name:?}, like lights[{first}]{how}: light names must be unique"
    )]
    DuplicateLightName {
        name: String,
        first: usize,
        second: usize,
        how: String,
    },
}
