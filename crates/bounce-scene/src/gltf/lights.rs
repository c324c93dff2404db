//! `KHR_lights_punctual` lights and the first perspective camera, placed by their nodes.
//!
//! Units: glTF gives photometric quantities (lux for a directional light, candela for point and
//! spot lights), bounce radiometric ones in its own scene units (irradiance `E` for a
//! directional light, intensity `I` in W/sr for point and spot lights, whose irradiance is
//! `I cos / d²` with `d` in scene units). bounce divides by 683 lm/W, the luminous efficacy of
//! 555 nm light that Blender's glTF exporter multiplies by, so a Blender sun of 1 W/m² (683 lux
//! in the file) is bounce's irradiance 1; lengths are the file's (metres, as glTF says).

use glam::{Mat3, Mat4, Vec3};

use super::names::Names;
use super::nodes::Placed;
use crate::camera::Camera;
use crate::light::{DirectionalLight, Light, PointLight, SpotLight};

/// Lumens per watt: photometric glTF intensities divided by this are bounce's radiometric ones.
pub const LUMENS_PER_WATT: f32 = 683.0;

/// bounce's spot cone must be narrower than a hemisphere; glTF allows up to π/2.
const MAX_SPOT_DEGREES: f32 = 89.0;

/// Where a node sits and where its -Z points, in world space.
fn position_and_forward(world: &Mat4) -> (Vec3, Vec3) {
    let position = world.transform_point3(Vec3::ZERO);
    let forward = (Mat3::from_mat4(*world) * Vec3::NEG_Z).normalize_or(Vec3::NEG_Z);
    (position, forward)
}

/// Every node's light, in node order. `notes` gets one line for ignored ranges.
pub fn lights(
    document: &::gltf::Document,
    placed: &[Placed],
    notes: &mut Vec<String>,
) -> Vec<Light> {
    let Some(file_lights) = document.lights() else {
        return Vec::new();
    };
    let file_lights: Vec<_> = file_lights.collect();
    let mut names = Names::default();
    let mut out = Vec::new();
    let mut ranged = false;
    for node in placed {
        let Some(light) = node.light.and_then(|i| file_lights.get(i)) else {
            continue;
        };
        ranged |= light.range().is_some();
        let name = Some(names.unique(light.name(), &format!("light{}", light.index())));
        let colour = Vec3::from(light.color()) * light.intensity().max(0.0) / LUMENS_PER_WATT;
        let colour = if colour.is_finite() {
            colour
        } else {
            Vec3::ZERO
        };
        let (position, direction) = position_and_forward(&node.world);
        out.push(match light.kind() {
            ::gltf::khr_lights_punctual::Kind::Directional => {
                Light::Directional(DirectionalLight {
                    name,
                    direction,
                    irradiance: colour,
                    indirect: true,
                })
            }
            ::gltf::khr_lights_punctual::Kind::Point => Light::Point(PointLight {
                name,
                position,
                intensity: colour,
                indirect: true,
            }),
            ::gltf::khr_lights_punctual::Kind::Spot {
                inner_cone_angle,
                outer_cone_angle,
            } => {
                let outer = outer_cone_angle.to_degrees().clamp(0.01, MAX_SPOT_DEGREES);
                Light::Spot(SpotLight {
                    name,
                    position,
                    direction,
                    intensity: colour,
                    outer_angle_degrees: outer,
                    inner_angle_degrees: inner_cone_angle.to_degrees().clamp(0.0, outer),
                    indirect: true,
                })
            }
        });
    }
    if ranged {
        notes.push(
            "a light's `range` is ignored: bounce's point and spot lights fall off with the \
             inverse square of the distance everywhere"
                .into(),
        );
    }
    out
}

/// The first node (in scene order) with a perspective camera, as bounce's camera: at the node,
/// looking down its -Z with its +Y up; the target (which orbits turn about) at `focus`'s depth
/// along the view, or one unit ahead when `focus` is behind the camera.
pub fn camera(
    document: &::gltf::Document,
    placed: &[Placed],
    focus: Option<Vec3>,
) -> Option<Camera> {
    let cameras: Vec<_> = document.cameras().collect();
    placed.iter().find_map(|node| {
        let camera = cameras.get(node.camera?)?;
        let ::gltf::camera::Projection::Perspective(perspective) = camera.projection() else {
            return None;
        };
        let (position, forward) = position_and_forward(&node.world);
        let up = Mat3::from_mat4(node.world) * Vec3::Y;
        let depth = focus
            .map(|f| (f - position).dot(forward))
            .filter(|d| d.is_finite() && *d > 0.0)
            .unwrap_or(1.0);
        let camera = Camera {
            position,
            target: position + forward * depth,
            up,
            fov_y_degrees: perspective.yfov().to_degrees(),
        };
        camera.validate().ok().map(|()| camera)
    })
}
