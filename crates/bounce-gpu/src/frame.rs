//! What the caller provides each frame: the camera, the light and the scene's bounds. The
//! renderer derives the builtin blocks' fields from these and the plan's texture sizes.

use bounce_graph::{LightKind, ParamValues};
use glam::{Mat4, Vec2, Vec3};

#[derive(Debug, Clone, PartialEq)]
pub struct CameraInput {
    pub view: Mat4,
    pub projection: Mat4,
    pub position: Vec3,
}

/// One light of the frame, as its Light block needs it. Built by the session from the scene.
#[derive(Debug, Clone, PartialEq)]
pub struct LightInput {
    pub kind: LightKind,
    /// The map's projection: directional and spot; a point light's first face.
    pub view_proj: Mat4,
    /// A point light's six faces in cube-layer order (+X -X +Y -Y +Z -Z); the others repeat
    /// `view_proj`.
    pub faces: [Mat4; 6],
    /// Unit vector from surfaces towards the light (a spot: against its axis).
    pub direction_to_light: Vec3,
    /// Spot and point: where the light is.
    pub position: Vec3,
    /// Directional: E_L, W/m^2 per channel on a plane perpendicular to the light. Spot and point:
    /// the intensity I, W/sr per channel (a spot's along its axis).
    pub radiometry: Vec3,
    /// Directional: the orthographic rectangle's width and height in world units. Spot and point:
    /// the map's extent at unit distance, `2 tan(half angle)` on both axes.
    pub extent: Vec2,
    /// World depth covered by the light's projection.
    pub depth_range: f32,
    /// Spot and point: the projection's near and far distances.
    pub near_far: Vec2,
    /// Spot: (cos outer, cos inner) of the falloff; point: (-1, -1), no falloff.
    pub cone: Vec2,
}

impl LightInput {
    /// A directional light's input (the only kind before spot and point lights).
    pub fn directional(
        view_proj: Mat4,
        direction_to_light: Vec3,
        irradiance: Vec3,
        extent: Vec2,
        depth_range: f32,
    ) -> Self {
        LightInput {
            kind: LightKind::Directional,
            view_proj,
            faces: [view_proj; 6],
            direction_to_light,
            position: Vec3::ZERO,
            radiometry: irradiance,
            extent,
            depth_range,
            near_far: Vec2::ZERO,
            cone: Vec2::new(-1.0, -1.0),
        }
    }

    /// The Light block's `texel_area`: a directional light's `A_t`, the world area one texel of
    /// maps of `resolution` covers perpendicular to the light; for spot and point lights
    /// `Omega_0`, the solid angle of the texel on the map's axis (its area at unit distance).
    pub fn texel_area(&self, resolution: (u32, u32)) -> f32 {
        let (rx, ry) = (resolution.0.max(1) as f32, resolution.1.max(1) as f32);
        self.extent.x * self.extent.y / (rx * ry)
    }

    /// The power through one texel of the light's maps per unit of stored value (the Light
    /// block's `texel_scale`): `E_L * A_t`, or `I * Omega_0`. A light map may store values of at
    /// most 1 and scale them back by this, so no channel of a 16-bit map underflows whatever the
    /// light's colour.
    pub fn texel_scale(&self, resolution: (u32, u32)) -> Vec3 {
        self.radiometry * self.texel_area(resolution)
    }

    /// E_L of a directional light (zero for the others).
    pub fn irradiance(&self) -> Vec3 {
        match self.kind {
            LightKind::Directional => self.radiometry,
            LightKind::Spot | LightKind::Point => Vec3::ZERO,
        }
    }

    /// I of a spot or point light (zero for a directional one).
    pub fn intensity(&self) -> Vec3 {
        match self.kind {
            LightKind::Directional => Vec3::ZERO,
            LightKind::Spot | LightKind::Point => self.radiometry,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct FrameInputs {
    pub camera: CameraInput,
    /// The scene's lights, in the order of the graph's lights (`Graph::lights`).
    pub lights: Vec<LightInput>,
    pub bounds_min: Vec3,
    pub bounds_max: Vec3,
    pub params: ParamValues,
    /// The caller renders no later frame of this view (`bounce render`'s last): the view counts
    /// as settled, so a host pass that waits for that (`once_settled`) runs in this frame even
    /// when the history is shorter than the pipeline's `still_frames`.
    pub last: bool,
}

impl FrameInputs {
    /// The light a block of light `light` is filled from. `None` is a Light block outside any
    /// template (pipelines written for one directional light): the first directional light.
    pub fn light_index(&self, light: Option<usize>) -> usize {
        light
            .or_else(|| {
                self.lights
                    .iter()
                    .position(|l| l.kind == LightKind::Directional)
            })
            .unwrap_or(0)
    }
}

/// Sizes the builtin values depend on, taken from the plan.
#[derive(Debug, Clone)]
pub struct FrameSizes {
    pub output: (u32, u32),
    /// The resolution of each light's maps (the targets of its raster passes), by the light of
    /// the Light block (`None`: blocks outside templates); lights with no map have (1, 1).
    pub lights: std::collections::BTreeMap<Option<usize>, (u32, u32)>,
    pub view_mode: u32,
}

/// Which light block a uniform slot holds: the light's index (`None`: the scene's first light)
/// and, for a point light's raster passes, the cube face.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LightSlot {
    pub light: Option<usize>,
    pub face: Option<usize>,
}
