//! A light's maps read back as the CPU reference takes them, the scene's triangles for its exact
//! visibility, and its whole-map estimator: what the visibility and bounce tests compare with.

use super::{image4, read};
use bounce::session::Session;
use bounce_gpu::Renderer;
use bounce_reference::{Bvh, Rsm, indexed_triangles};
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

/// Light `name`'s maps with `rsm.{name}.{flux}` as their flux.
pub fn read_maps(s: &Session, renderer: &Renderer, name: &str, flux: &str) -> Rsm {
    Rsm {
        flux: image4(read(s, renderer, &format!("rsm.{name}.{flux}"))),
        normal: image4(read(s, renderer, &format!("rsm.{name}.normal"))),
        position: image4(read(s, renderer, &format!("rsm.{name}.position"))),
    }
}

// The cube's solid angles and the light space the reference gathers in are the library's, which
// `--effects auto` estimates with (src/effects/maps.rs).
pub use bounce::effects::maps::{cube_texel_solid_angle, light_space};
