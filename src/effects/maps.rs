//! A frame's light maps and G-buffer read back as bounce-effects and the CPU reference take them,
//! and the scene's triangles for their exact visibility.

use anyhow::{Context, Result};
use bounce_effects::LightMaps;
use bounce_gpu::{FrameInputs, ImageF32, LightInput, Renderer};
use bounce_graph::LightKind;
use bounce_reference::{Bvh, DirectLight, GBuffer, Image4, LightSpace, Rsm, indexed_triangles};
use bounce_scene::Scene;
use bounce_session::session::Session;
use glam::Vec3;

/// The scene's triangles in the reference's BVH.
pub fn scene_bvh(scene: &Scene) -> Result<Bvh> {
    let mesh = &scene.mesh;
    let positions: Vec<Vec3> = mesh
        .positions
        .iter()
        .map(|&p| Vec3::from_array(p))
        .collect();
    let triangles = indexed_triangles(&positions, &mesh.indices).context("the scene's mesh")?;
    Ok(Bvh::build(&triangles))
}

pub fn image4(image: ImageF32) -> Image4 {
    Image4 {
        width: image.width,
        height: image.height,
        data: image.data,
    }
}

fn read(session: &Session, renderer: &Renderer, name: &str) -> Result<Image4> {
    Ok(image4(
        renderer
            .read(&session.gpu, name)
            .with_context(|| format!("reading back {name}"))?,
    ))
}

/// The G-buffer `prefix` (`gbuffer`, or a grid's `lo`) of the frame `renderer` rendered.
pub fn read_gbuffer(session: &Session, renderer: &Renderer, prefix: &str) -> Result<GBuffer> {
    Ok(GBuffer {
        albedo: read(session, renderer, &format!("{prefix}.albedo"))?,
        normal: read(session, renderer, &format!("{prefix}.normal"))?,
        position: read(session, renderer, &format!("{prefix}.position"))?,
    })
}

/// Light `name`'s maps with `rsm.{name}.{flux}` as their flux.
pub fn read_maps(session: &Session, renderer: &Renderer, name: &str, flux: &str) -> Result<Rsm> {
    Ok(Rsm {
        flux: read(session, renderer, &format!("rsm.{name}.{flux}"))?,
        normal: read(session, renderer, &format!("rsm.{name}.normal"))?,
        position: read(session, renderer, &format!("rsm.{name}.position"))?,
    })
}

/// The solid angle of texel `i` of a cube's faces stacked (`res` wide).
pub fn cube_texel_solid_angle(i: usize, res: u32) -> f32 {
    let (tx, ty) = (i as u32 % res, (i as u32 / res) % res);
    let delta = 2.0 / res as f32;
    let u = (tx as f32 + 0.5) * delta - 1.0;
    let v = 1.0 - (ty as f32 + 0.5) * delta;
    let r2 = 1.0 + u * u + v * v;
    delta * delta / (r2 * r2.sqrt())
}

/// The light space of `maps`, whose VPLs become what the reference gathers: a point light's cube
/// (six faces stacked, as read back) is one map whose texels carry their solid angle, so the
/// cube gather's `I * sum omega_t rho_p G` is the reference's sum of `Phi_p G` (compare
/// unclamped: the cube's and a spot's clamps grow with the distance from the lamp, the
/// reference's does not); a 2D map is taken as it is.
pub fn light_space(light: &LightInput, maps: &mut Rsm) -> LightSpace {
    let res = maps.flux.width;
    if maps.flux.height == 6 * res {
        for (i, texel) in maps.flux.data.iter_mut().enumerate() {
            let omega = cube_texel_solid_angle(i, res);
            for c in &mut texel[..3] {
                *c *= omega;
            }
        }
        return LightSpace {
            view_projection: light.view_proj,
            texel_area: 0.0,
            texel_flux: light.intensity(),
        };
    }
    LightSpace {
        view_projection: light.view_proj,
        texel_area: light.texel_area((res, res)),
        texel_flux: light.texel_scale((res, res)),
    }
}

/// The light's irradiance at a texel, as shaders/lib/bounce.wgsl computes it.
pub fn direct_light(light: &LightInput) -> DirectLight {
    match light.kind {
        LightKind::Directional => DirectLight::Directional {
            irradiance: light.irradiance(),
            to_light: light.direction_to_light,
        },
        LightKind::Point => DirectLight::Point {
            intensity: light.intensity(),
            position: light.position,
        },
        LightKind::Spot => DirectLight::Spot {
            intensity: light.intensity(),
            position: light.position,
            axis: -light.direction_to_light,
            cos_outer: light.cone.x,
            cos_inner: light.cone.y,
        },
    }
}

/// The maps of every light with indirect light in the frame `renderer` rendered with `inputs`.
pub fn scene_maps(
    session: &Session,
    renderer: &Renderer,
    inputs: &FrameInputs,
) -> Result<Vec<LightMaps>> {
    session
        .scene
        .lights
        .iter()
        .zip(&inputs.lights)
        .filter(|(l, _)| l.indirect())
        .map(|(l, input)| {
            let mut rsm = read_maps(session, renderer, l.name(), "flux")?;
            let space = light_space(input, &mut rsm);
            Ok(LightMaps {
                rsm,
                space,
                direct: direct_light(input),
            })
        })
        .collect()
}
