//! Synthetic inputs built on the CPU: lit shapes seen by an orthographic light straight from above,
//! and one-row G-buffers of chosen receivers.

#![allow(dead_code)] // each test binary uses its own subset

use bounce_reference::{GBuffer, GatherParams, Image4, LightSpace, Rsm, Sampler};
use glam::Vec3;

/// An orthographic light looking straight down (-z) onto the square `[-half, half]^2` of z = 0,
/// rendered into `res x res` texels: world +x is texel +x, world +y is texel -y (rows go down).
pub fn top_down_light(half: f64, res: u32) -> LightSpace {
    let view =
        glam::camera::rh::view::look_at_mat4(Vec3::new(0.0, 0.0, 100.0), Vec3::ZERO, Vec3::Y);
    let h = half as f32;
    let projection = glam::camera::rh::proj::directx::orthographic(-h, h, -h, h, 1.0, 200.0);
    let side = 2.0 * half / f64::from(res);
    LightSpace {
        view_projection: projection * view,
        texel_area: (side * side) as f32,
        texel_flux: Vec3::ONE,
    }
}

/// World position of the centre of texel `(i, j)` under [`top_down_light`].
pub fn texel_centre(half: f64, res: u32, i: u32, j: u32) -> Vec3 {
    let side = 2.0 * half / f64::from(res);
    let x = -half + (f64::from(i) + 0.5) * side;
    let y = half - (f64::from(j) + 0.5) * side;
    Vec3::new(x as f32, y as f32, 0.0)
}

/// The RSM of the horizontal plane z = 0 over `[-half, half]^2`, normal up, albedo `rho`, lit by
/// `e_l` from straight above, where `lit(position)` holds; other texels are empty. Each lit texel
/// carries `Phi = rho * e_l * A_t` (RADIOMETRY.md: no cosine factor).
pub fn lit_plane(
    half: f64,
    res: u32,
    rho: f64,
    e_l: f64,
    lit: impl Fn(Vec3) -> bool,
) -> (Rsm, LightSpace) {
    let light = top_down_light(half, res);
    let flux = (rho * e_l * f64::from(light.texel_area)) as f32;
    let mut rsm = Rsm {
        flux: Image4::filled(res, res, [0.0; 4]),
        normal: Image4::filled(res, res, [0.0; 4]),
        position: Image4::filled(res, res, [0.0; 4]),
    };
    for j in 0..res {
        for i in 0..res {
            let p = texel_centre(half, res, i, j);
            if lit(p) {
                let index = (j * res + i) as usize;
                rsm.flux.data[index] = [flux, flux, flux, 1.0];
                rsm.normal.data[index] = [0.0, 0.0, 1.0, 0.0];
                rsm.position.data[index] = [p.x, p.y, p.z, 1.0];
            }
        }
    }
    (rsm, light)
}

/// A lit square filling the whole map.
pub fn lit_square(half: f64, res: u32, rho: f64, e_l: f64) -> (Rsm, LightSpace) {
    lit_plane(half, res, rho, e_l, |_| true)
}

/// A lit disk of `radius` centred in a map of `[-radius, radius]^2`.
pub fn lit_disk(radius: f64, res: u32, rho: f64, e_l: f64) -> (Rsm, LightSpace) {
    let r2 = (radius * radius) as f32;
    lit_plane(radius, res, rho, e_l, |p| p.x * p.x + p.y * p.y <= r2)
}

/// A receiver: world position, normal and albedo.
#[derive(Debug, Clone, Copy)]
pub struct Receiver {
    pub position: Vec3,
    pub normal: Vec3,
    pub albedo: Vec3,
}

impl Receiver {
    /// Facing straight down at `(x, y, height)`, albedo 1.
    pub fn facing_down(x: f32, y: f32, height: f32) -> Self {
        Self {
            position: Vec3::new(x, y, height),
            normal: Vec3::NEG_Z,
            albedo: Vec3::ONE,
        }
    }
}

/// A one-row G-buffer: the receivers, then `background` background pixels.
pub fn gbuffer_of(receivers: &[Receiver], background: u32) -> GBuffer {
    let width = receivers.len() as u32 + background;
    let mut gbuffer = GBuffer {
        albedo: Image4::filled(width, 1, [0.0; 4]),
        normal: Image4::filled(width, 1, [0.0; 4]),
        position: Image4::filled(width, 1, [0.0; 4]),
    };
    for (index, r) in receivers.iter().enumerate() {
        gbuffer.albedo.data[index] = r.albedo.extend(1.0).to_array();
        gbuffer.normal.data[index] = r.normal.extend(0.0).to_array();
        gbuffer.position.data[index] = r.position.extend(1.0).to_array();
    }
    gbuffer
}

pub fn params(sampler: Sampler, vpl_count: u32, radius_texels: f32) -> GatherParams {
    GatherParams {
        sampler,
        vpl_count,
        radius_texels,
        strength: 1.0,
        clamp_k: 1.0,
    }
}

/// The relative difference `|a / b - 1|`.
pub fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// The lit plane the sampler tests share: [-4, 4]^2 at 256 texels (a texel is 1/32).
pub fn plane() -> (Rsm, LightSpace) {
    lit_square(4.0, 256, 0.7, 2.0)
}

/// The gather disk on [`plane`]: 24 texels (0.75).
pub const RADIUS: f32 = 24.0;

/// Receivers facing down, spread over [`plane`] and over heights of 3 to 17 texels, their disks
/// inside the plane: each sees a differently shaped integrand.
pub fn receivers() -> Vec<Vec3> {
    (0..8)
        .map(|k| {
            let t = k as f32;
            Vec3::new(-1.5 + 0.37 * t, 1.2 - 0.29 * t, 0.1 + 0.06 * t)
        })
        .collect()
}
