//! A light's maps read back as the CPU reference takes them, the scene's triangles for its exact
//! visibility, and its whole-map estimator: what the visibility and bounce tests compare with.

use super::{image4, read};
use bounce::session::Session;
use bounce_gpu::{LightInput, Renderer};
use bounce_reference::{Bvh, GatherParams, LightSpace, Rsm, Sampler, indexed_triangles};
use glam::Vec3;

/// The scene's triangles in the reference's BVH.
pub fn scene_bvh(s: &Session) -> Bvh {
    let mesh = &s.scene.mesh;
    let positions: Vec<Vec3> = mesh
        .positions
        .iter()
        .map(|&p| Vec3::from_array(p))
        .collect();
    Bvh::build(&indexed_triangles(&positions, &mesh.indices).expect("the mesh indexes"))
}

/// Every texel of the map, strength 1.
pub fn whole(clamp_k: f32) -> GatherParams {
    GatherParams {
        sampler: Sampler::Whole,
        vpl_count: 1,
        radius_texels: 0.0,
        strength: 1.0,
        clamp_k,
    }
}

/// Light `name`'s maps with `rsm.{name}.{flux}` as their flux.
pub fn read_maps(s: &Session, renderer: &Renderer, name: &str, flux: &str) -> Rsm {
    Rsm {
        flux: image4(read(s, renderer, &format!("rsm.{name}.{flux}"))),
        normal: image4(read(s, renderer, &format!("rsm.{name}.normal"))),
        position: image4(read(s, renderer, &format!("rsm.{name}.position"))),
    }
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
