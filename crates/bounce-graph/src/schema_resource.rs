//! The resources of the pipeline file format: what a pass reads or writes, as a user writes it.

use serde::Deserialize;

/// Something a pass reads or writes.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Resource {
    Texture {
        format: Format,
        size: Size,
        /// Clear to this value before the first pass that renders to it (raster targets only).
        #[serde(default)]
        clear: Option<(f64, f64, f64, f64)>,
        /// Six square layers, one per cube face (the targets of a point light's raster passes;
        /// shaders bind it as `texture_cube`, or `texture_2d_array` to load texels by face).
        #[serde(default)]
        cube: bool,
    },
    /// A uniform buffer packed from parameters, in this order (checked against the shader struct).
    Uniform {
        params: Vec<String>,
    },
    /// A uniform buffer the engine fills from the scene each frame.
    Builtin(Builtin),
    Sampler(Filter),
    /// The scene's triangles in a bounding volume hierarchy, for visibility tests in compute
    /// passes: a read-only storage buffer, `var<storage, read> NAME: array<vec4<f32>>`, in the
    /// layout the `bounce-bvh` crate documents (shaders/lib/bvh.wgsl traverses it). The engine
    /// builds it with the scene's other buffers; a pass that binds it depends on the geometry.
    SceneBvh,
}

/// Engine-provided uniform blocks. Their layouts are fixed and checked by the shader crate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
pub enum Builtin {
    /// The camera's matrices and position.
    Camera,
    /// The light the pass renders from or shades with: matrices, direction, irradiance, texel area.
    Light,
    /// How the display pass should show the requested view (mode, exposure, scene bounds).
    View,
    /// The frame's place in its history: the frames since the history was reset, a seed that
    /// differs per frame, and the previous frame's camera (for reprojection).
    Frame,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
pub enum Filter {
    Nearest,
    Linear,
    /// A depth comparison sampler (`sampler_comparison`), for filtered shadow lookups.
    Compare,
}

/// Texture formats a pipeline may declare: the subset every wgpu backend we target can store.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Deserialize)]
pub enum Format {
    Rgba8Unorm,
    Rgba16Float,
    Rgba32Float,
    Rg16Float,
    R16Float,
    R32Float,
    Depth32Float,
}

impl Format {
    pub fn bytes_per_texel(self) -> u64 {
        match self {
            Format::R16Float => 2,
            Format::Rgba8Unorm | Format::Rg16Float | Format::R32Float | Format::Depth32Float => 4,
            Format::Rgba16Float => 8,
            Format::Rgba32Float => 16,
        }
    }

    pub fn is_depth(self) -> bool {
        self == Format::Depth32Float
    }

    /// The spelling WGSL uses for the format of a storage texture.
    pub fn wgsl_name(self) -> &'static str {
        match self {
            Format::Rgba8Unorm => "rgba8unorm",
            Format::Rgba16Float => "rgba16float",
            Format::Rgba32Float => "rgba32float",
            Format::Rg16Float => "rg16float",
            Format::R16Float => "r16float",
            Format::R32Float => "r32float",
            Format::Depth32Float => "depth32float",
        }
    }
}

/// How big a texture is.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub enum Size {
    /// A fraction of the output size on both axes (`Output(0.25)` is a quarter-resolution grid).
    Output(f64),
    Absolute(u32, u32),
    /// A square whose side is an integer parameter (the RSM resolution).
    Param(String),
    /// The output size divided by an integer parameter, rounded up on each axis, so the grid still
    /// covers every output pixel: `OutputDiv("interp.factor")` at 4 is 320x180 for 1280x720.
    OutputDiv(String),
}
