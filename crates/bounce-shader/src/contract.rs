//! What the engine provides to shaders: the fields of each builtin uniform block, the material
//! group of raster passes and the vertex layout. The GPU crate fills exactly these by name, so a
//! shader may declare any subset of a block's fields, in any order.

use crate::FieldType;
use bounce_graph::{Builtin, Parameter};

/// The fields of a builtin uniform block, with the one type each must have.
pub fn builtin_fields(builtin: Builtin) -> &'static [(&'static str, FieldType)] {
    use FieldType::*;
    match builtin {
        Builtin::Camera => &[
            ("view_proj", Mat4),
            ("inv_view_proj", Mat4),
            ("view", Mat4),
            // xyz, w = 1
            ("position", Vec4),
            // (width, height, 1 / width, 1 / height) of the camera's target
            ("viewport", Vec4),
            // length of the scene bounds' diagonal: the unit every epsilon is relative to
            ("scene_diagonal", F32),
        ],
        // One block per light (a template instance's own). For a point light's raster passes the
        // engine renders six faces and `view_proj` is the face's (layer order +X -X +Y -Y +Z -Z).
        Builtin::Light => &[
            ("view_proj", Mat4),
            ("inv_view_proj", Mat4),
            // 0 directional, 1 spot, 2 point
            ("kind", U32),
            // directional: towards the light; spot: against its axis (towards the lamp); w = 0
            ("direction", Vec4),
            // spot and point: the light's position, w = 1
            ("position", Vec4),
            // directional: E_L in rgb (W/m^2), w = 0; zero for the others
            ("irradiance", Vec4),
            // spot and point: I in rgb (W/sr; a spot's along its axis), w = 0; zero for directional
            ("intensity", Vec4),
            // spot: (cos outer, cos inner, tan of the half-angle, 0): the falloff is
            // smoothstep(cos_outer, cos_inner, cos theta); point faces: (-1, -1, 1, 0)
            ("cone", Vec4),
            // spot and point: the projection's (near, far, 0, 0)
            ("near_far", Vec4),
            // the power through one texel of the light's maps per unit of stored value, w = 0:
            // directional E_L * A_t; spot and point I * Omega_0, Omega_0 the solid angle of a texel
            // on the map's axis (a map may store values <= 1 and scale them back by this)
            ("texel_scale", Vec4),
            // directional: world area of a light texel perpendicular to the light; spot and point:
            // Omega_0 = (2 tan(half angle) / resolution)^2, the area at unit distance
            ("texel_area", F32),
            // sqrt(texel_area)
            ("texel_size", F32),
            // world depth covered by the light's projection
            ("depth_range", F32),
            // (width, height, 1 / width, 1 / height) of the light's maps
            ("resolution", Vec4),
            // the cube face (0 to 5, order +X -X +Y -Y +Z -Z) of a pass that runs once per face
            // (a point light's raster passes; a compute pass writing a cube through a 2D
            // storage binding); 0 otherwise
            ("face", U32),
        ],
        Builtin::View => &[
            ("bounds_min", Vec4),
            ("bounds_max", Vec4),
            ("output_size", Vec4),
            ("mode", U32),
        ],
        // The frame clock of a pipeline with history (`NAME@last_frame`).
        Builtin::Frame => &[
            // frames since the history was reset: 0 on its first frame (a new plan, a resize,
            // a reload, a change of what the history depends on besides the camera)
            ("index", U32),
            // a different random number each frame of a history (a hash of `index`)
            ("seed", U32),
            // the camera's view-projection in the previous frame (the current one at index 0)
            ("prev_view_proj", Mat4),
            // 1 if the camera moved since the previous frame, else 0
            ("moved", U32),
            // 1 if an object stands elsewhere than in the previous frame, else 0: the lighting
            // may have changed anywhere its light or shadow reaches
            ("objects_moved", U32),
            // frames since the camera, an object or a light last moved, or since the reset: 0
            // in the frame that moved
            ("steady", U32),
            // this frame's sub-pixel offset of the camera's projection, in pixels (+x right,
            // +y down; zero unless the pipeline's `jitter` parameter is on). Camera.view_proj
            // and prev_view_proj include it.
            ("jitter", Vec2),
            // 1 if a light feeding a history changed since the previous frame (no reset: the
            // temporal gradients weigh each pixel's history), else 0
            ("lights_changed", U32),
            // the previous frame's `seed` (this frame's at index 0)
            ("prev_seed", U32),
        ],
    }
}

/// The facts about a frame a compute shader may take as compile-time constants: WGSL `override`
/// declarations of these names (type `bool`) that the engine sets per frame, compiling one
/// pipeline per combination that can occur. `true` is a promise, `false` (always correct) says
/// nothing: a shader tests the fact *and* the Frame block's fields it stands for
/// (`if FRAME_STILL || frame.moved == 0u ...`), so that both variants compute the same image and
/// the specialised one has the work it cannot need this frame removed by the driver's compiler.
/// What that buys is a software rasteriser's: llvmpipe runs both sides of every branch, however
/// uniform, so a frame pays for each path it does not take (docs/backends.md#specialised-frames).
pub const FRAME_FACTS: &[(&str, &str)] = &[
    (
        FRAME_STILL,
        "the camera, the objects and the lights are as in the previous frame, and the history \
         goes on (Frame: index > 0, moved, objects_moved and lights_changed 0)",
    ),
    (
        FRAME_LIGHTS_STEADY,
        "no light feeding a history changed since the previous frame (Frame: lights_changed 0)",
    ),
];

/// The frame facts' names, as the shaders' overrides spell them.
pub const FRAME_STILL: &str = "FRAME_STILL";
pub const FRAME_LIGHTS_STEADY: &str = "FRAME_LIGHTS_STEADY";

/// The WGSL member name of a parameter in a `Uniform(params: [...])` block: dots become
/// underscores (`rsm.vpl_count` -> `rsm_vpl_count`).
pub fn member_name(parameter: &str) -> String {
    parameter.replace(['.', '-'], "_")
}

/// Whether a uniform member of type `ty` can hold this parameter.
pub fn parameter_fits(p: &Parameter, ty: FieldType) -> bool {
    match p {
        Parameter::Bool { .. } | Parameter::Enum { .. } => ty == FieldType::U32,
        Parameter::Int { range, .. } => {
            ty == FieldType::I32 || (ty == FieldType::U32 && range.0 >= 0)
        }
        Parameter::Float { .. } => ty == FieldType::F32,
        Parameter::Color { .. } | Parameter::Vec3 { .. } => {
            matches!(ty, FieldType::Vec3 | FieldType::Vec4)
        }
    }
}

/// The types parameter kinds map to, for error messages.
pub fn parameter_types(p: &Parameter) -> &'static str {
    match p {
        Parameter::Bool { .. } | Parameter::Enum { .. } => "u32",
        Parameter::Int { .. } => "i32 (or u32 if its range is non-negative)",
        Parameter::Float { .. } => "f32",
        Parameter::Color { .. } | Parameter::Vec3 { .. } => "vec3<f32> or vec4<f32>",
    }
}

/// Group 1 of a raster pass is the material, bound per draw by the engine.
pub const MATERIAL_GROUP: u32 = 1;
/// binding 0: uniform with `albedo: vec4<f32>` (rgb: linear Kd; w: the cut-out threshold on the
/// map's alpha, 0 for an opaque material); 1: the albedo map (an sRGB texture read as linear,
/// its alpha linear); 2: its sampler.
pub const MATERIAL_UNIFORM: u32 = 0;
pub const MATERIAL_TEXTURE: u32 = 1;
pub const MATERIAL_SAMPLER: u32 = 2;

/// Vertex attributes of scene geometry, by location: the mesh's, one per vertex (in the mesh's
/// own space), then the object's instance, one per object drawn ([`INSTANCE_ATTRIBUTES`]).
pub const VERTEX_ATTRIBUTES: &[(u32, &str, FieldType)] = &[
    (0, "position", FieldType::Vec3),
    (1, "normal", FieldType::Vec3),
    (2, "uv", FieldType::Vec2),
    (3, "model column 0", FieldType::Vec4),
    (4, "model column 1", FieldType::Vec4),
    (5, "model column 2", FieldType::Vec4),
    (6, "model column 3", FieldType::Vec4),
    (
        7,
        "normal matrix column 0 (w: 1 if the scale is not uniform)",
        FieldType::Vec4,
    ),
    (8, "normal matrix column 1", FieldType::Vec4),
    (9, "normal matrix column 2", FieldType::Vec4),
    (10, "previous frame's model column 0", FieldType::Vec4),
    (11, "previous frame's model column 1", FieldType::Vec4),
    (12, "previous frame's model column 2", FieldType::Vec4),
    (13, "previous frame's model column 3", FieldType::Vec4),
];

/// The instance's locations: `INSTANCE_ATTRIBUTES.start..` are one vec4 each, in this order,
/// in one buffer stepped per instance (lib/vertex.wgsl's `Instance`).
pub const INSTANCE_ATTRIBUTES: std::ops::Range<u32> = 3..14;
/// The model matrix's columns: a pass that reads positions must read these too, or it would
/// draw every object where its mesh was modelled.
pub const MODEL_ATTRIBUTES: std::ops::Range<u32> = 3..7;
/// The previous frame's model matrix: a pass that reads it depends on last frame's motion.
pub const PREVIOUS_MODEL_ATTRIBUTES: std::ops::Range<u32> = 10..14;
