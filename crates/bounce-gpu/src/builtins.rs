//! The builtin uniform blocks as one table: for each field the shader contract names
//! ([`bounce_shader::contract::builtin_fields`], which also fixes its type), the function that
//! computes it this frame. A contract field with no entry here, or an entry of the wrong type,
//! fails the tests below instead of reaching a shader as zeros.

use crate::frame::{FrameInputs, FrameSizes, LightInput, LightSlot};
use crate::history::Clock;
use crate::uniforms::UniformValue;
use bounce_graph::{Builtin, LightKind};
use glam::{Mat4, Vec4};

/// What a field is computed from.
pub struct Context<'a> {
    pub frame: &'a FrameInputs,
    pub sizes: &'a FrameSizes,
    pub slot: LightSlot,
    pub clock: &'a Clock,
}

impl Context<'_> {
    /// The camera's view-projection, offset by this frame's jitter.
    fn view_proj(&self) -> Mat4 {
        let c = &self.frame.camera;
        self.jitter_shift() * c.projection * c.view
    }

    /// The clip-space shift of this frame's jitter ([`crate::jitter::shift`]). The previous
    /// frame's view-projection takes this frame's shift, not its own: a point that has not moved
    /// then projects to the pixel that shows it now, as without jitter, so the passes that
    /// reproject find a pixel's own history where nothing moved.
    fn jitter_shift(&self) -> Mat4 {
        crate::jitter::shift(self.clock.jitter, self.sizes.output)
    }

    fn light(&self) -> Option<&LightInput> {
        self.frame
            .lights
            .get(self.frame.light_index(self.slot.light))
    }

    fn light_view_proj(&self) -> Option<Mat4> {
        let l = self.light()?;
        Some(match self.slot.face {
            Some(face) => l.faces[face.min(5)],
            None => l.view_proj,
        })
    }

    fn resolution(&self) -> (u32, u32) {
        self.sizes
            .lights
            .get(&self.slot.light)
            .copied()
            .unwrap_or((1, 1))
    }

    fn texel_area(&self) -> Option<f32> {
        Some(self.light()?.texel_area(self.resolution()))
    }
}

fn size_vec(size: (u32, u32)) -> Vec4 {
    let (w, h) = (size.0.max(1) as f32, size.1.max(1) as f32);
    Vec4::new(w, h, 1.0 / w, 1.0 / h)
}

/// How one field is filled; `None` when the frame has nothing to fill it from (a Light block in
/// a scene without lights).
pub type Fill = fn(&Context<'_>) -> Option<UniformValue>;

use UniformValue as U;

const CAMERA: &[(&str, Fill)] = &[
    ("view_proj", |c| Some(U::Mat4(c.view_proj()))),
    ("inv_view_proj", |c| Some(U::Mat4(c.view_proj().inverse()))),
    ("view", |c| Some(U::Mat4(c.frame.camera.view))),
    ("position", |c| {
        Some(U::Vec4(c.frame.camera.position.extend(1.0)))
    }),
    ("viewport", |c| Some(U::Vec4(size_vec(c.sizes.output)))),
    ("scene_diagonal", |c| {
        Some(U::F32((c.frame.bounds_max - c.frame.bounds_min).length()))
    }),
];

const LIGHT: &[(&str, Fill)] = &[
    ("view_proj", |c| Some(U::Mat4(c.light_view_proj()?))),
    ("inv_view_proj", |c| {
        Some(U::Mat4(c.light_view_proj()?.inverse()))
    }),
    ("kind", |c| {
        Some(U::U32(match c.light()?.kind {
            LightKind::Directional => 0,
            LightKind::Spot => 1,
            LightKind::Point => 2,
        }))
    }),
    ("direction", |c| {
        Some(U::Vec4(c.light()?.direction_to_light.extend(0.0)))
    }),
    ("position", |c| {
        Some(U::Vec4(c.light()?.position.extend(1.0)))
    }),
    ("irradiance", |c| {
        Some(U::Vec4(c.light()?.irradiance().extend(0.0)))
    }),
    ("intensity", |c| {
        Some(U::Vec4(c.light()?.intensity().extend(0.0)))
    }),
    ("cone", |c| {
        let l = c.light()?;
        Some(U::Vec4(Vec4::new(
            l.cone.x,
            l.cone.y,
            0.5 * l.extent.x,
            0.0,
        )))
    }),
    ("near_far", |c| {
        Some(U::Vec4(c.light()?.near_far.extend(0.0).extend(0.0)))
    }),
    ("texel_scale", |c| {
        let l = c.light()?;
        Some(U::Vec4(l.texel_scale(c.resolution()).extend(0.0)))
    }),
    ("texel_area", |c| Some(U::F32(c.texel_area()?))),
    ("texel_size", |c| Some(U::F32(c.texel_area()?.sqrt()))),
    ("depth_range", |c| Some(U::F32(c.light()?.depth_range))),
    ("face", |c| {
        c.light()?;
        Some(U::U32(c.slot.face.unwrap_or(0).min(5) as u32))
    }),
    ("resolution", |c| {
        c.light()?;
        Some(U::Vec4(size_vec(c.resolution())))
    }),
];

const VIEW: &[(&str, Fill)] = &[
    ("bounds_min", |c| {
        Some(U::Vec4(c.frame.bounds_min.extend(1.0)))
    }),
    ("bounds_max", |c| {
        Some(U::Vec4(c.frame.bounds_max.extend(1.0)))
    }),
    ("output_size", |c| Some(U::Vec4(size_vec(c.sizes.output)))),
    ("mode", |c| Some(U::U32(c.sizes.view_mode))),
];

const FRAME: &[(&str, Fill)] = &[
    ("index", |c| Some(U::U32(c.clock.index))),
    ("seed", |c| Some(U::U32(c.clock.seed()))),
    ("prev_view_proj", |c| {
        Some(U::Mat4(c.jitter_shift() * c.clock.prev_view_proj))
    }),
    ("steady", |c| Some(U::U32(c.clock.steady))),
    ("jitter", |c| {
        Some(U::Vec4(c.clock.jitter.extend(0.0).extend(0.0)))
    }),
    ("moved", |c| Some(U::U32(u32::from(c.clock.moved)))),
    ("objects_moved", |c| {
        Some(U::U32(u32::from(c.clock.objects_moved)))
    }),
    ("lights_changed", |c| {
        Some(U::U32(u32::from(c.clock.lights_changed)))
    }),
    ("prev_seed", |c| Some(U::U32(c.clock.prev_seed()))),
];

/// The fields the engine fills for `builtin`, by name.
pub fn table(builtin: Builtin) -> &'static [(&'static str, Fill)] {
    match builtin {
        Builtin::Camera => CAMERA,
        Builtin::Light => LIGHT,
        Builtin::View => VIEW,
        Builtin::Frame => FRAME,
    }
}

/// The value of field `name` of builtin `builtin` this frame.
pub fn builtin_value(
    builtin: Builtin,
    name: &str,
    frame: &FrameInputs,
    sizes: &FrameSizes,
    slot: LightSlot,
    clock: &Clock,
) -> Option<UniformValue> {
    let (_, fill) = table(builtin).iter().find(|(n, _)| *n == name)?;
    fill(&Context {
        frame,
        sizes,
        slot,
        clock,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::CameraInput;
    use crate::uniforms::encode;
    use bounce_shader::contract::builtin_fields;
    use glam::{Vec2, Vec3};

    const ALL: [Builtin; 4] = [
        Builtin::Camera,
        Builtin::Light,
        Builtin::View,
        Builtin::Frame,
    ];

    fn frame() -> FrameInputs {
        FrameInputs {
            camera: CameraInput {
                view: Mat4::IDENTITY,
                projection: Mat4::IDENTITY,
                position: Vec3::ONE,
            },
            lights: vec![LightInput::directional(
                Mat4::IDENTITY,
                Vec3::Y,
                Vec3::ONE,
                Vec2::ONE,
                1.0,
            )],
            bounds_min: Vec3::ZERO,
            bounds_max: Vec3::ONE,
            params: Default::default(),
            last: false,
        }
    }

    fn sizes() -> FrameSizes {
        FrameSizes {
            output: (4, 4),
            lights: [(None, (8, 8))].into_iter().collect(),
            view_mode: 0,
        }
    }

    #[test]
    fn every_contract_field_is_filled_with_a_value_of_its_type() {
        let (frame, sizes) = (frame(), sizes());
        for builtin in ALL {
            for &(name, ty) in builtin_fields(builtin) {
                let clock = Clock::default();
                let value =
                    builtin_value(builtin, name, &frame, &sizes, LightSlot::default(), &clock)
                        .unwrap_or_else(|| {
                            panic!("{builtin:?}.{name} is in the contract, unfilled")
                        });
                assert!(
                    encode(ty, value).is_some(),
                    "{builtin:?}.{name}: the engine fills {value:?}, the contract says {ty:?}"
                );
            }
        }
    }

    #[test]
    fn every_filled_field_is_in_the_contract() {
        for builtin in ALL {
            for (name, _) in table(builtin) {
                assert!(
                    builtin_fields(builtin).iter().any(|(n, _)| n == name),
                    "{builtin:?}.{name} is filled but not in the contract (shaders cannot declare it)"
                );
            }
        }
    }

    #[test]
    fn a_light_block_without_lights_is_left_empty() {
        let mut frame = frame();
        frame.lights.clear();
        let value = builtin_value(
            Builtin::Light,
            "kind",
            &frame,
            &sizes(),
            LightSlot::default(),
            &Clock::default(),
        );
        assert_eq!(value, None);
    }
}
