//! Shared set-up of the hard-case tests (`tests/hard_*.rs`): scenes changed or built in code, a
//! frame with every resource read back, and the bounds every frame must satisfy.
//!
//! The bounds, each a theorem about the estimator rather than a tuned number:
//! - **finite**: no NaN or Inf in any resource of the frame;
//! - **direct**: `L_dir = rho/pi * E_L * max(0, n.w_L) * V` with `V` in `[0, 1]`, so every pixel
//!   is at most `rho/pi * E_L * max(0, n.w_L)` (recomputed here from the G-buffer);
//! - **indirect**: with unit normals, `num <= d^2`, so one texel gives at most
//!   `Phi_p * d^2 / (pi * max(d^2, c^2)^2) <= Phi_p / (pi c^2)`; with `Phi_p = f * A_t * s` per
//!   channel (`f` the stored reflectance, `s = texel_flux / A_t = E_L` the light's irradiance in
//!   that channel) and `c^2 = k^2 A_t` that is `f * s / (pi k^2)`, whatever the scene's scale. `S` is a
//!   weighted sum of such terms whose weights add up to at most `W` (paper `3 pi r^2`, unbiased
//!   `2 pi r^2`, full the texels of the disk), so, channel by channel,
//!   `S <= W * max f * s / (pi k^2)`: no pixel can blow up while the clamp is on.

#![allow(dead_code)]

pub use crate::common::{repo, request, scratch, session_of};
use bounce::session::{FrameRequest, Session};
use bounce_gpu::{FrameInputs, ImageF32, LightInput, Renderer};
use bounce_reference::{GBuffer, GatherParams, Image4, LightSpace, Rsm, Sampler};
use bounce_scene::glam::Vec3;
use bounce_scene::{Camera, Light, Scene};
use std::collections::BTreeMap;
use std::path::Path;

pub const PIPELINE: &str = "pipelines/rsm.ron";
pub const CORNELL: &str = "assets/scenes/cornell_box.ron";

pub fn cornell() -> Scene {
    crate::common::scene(CORNELL)
}

/// A bare OBJ written to a scratch folder and loaded as a scene (framing camera, default light).
pub fn obj_scene(test: &str, text: &str) -> Scene {
    let dir = scratch(test);
    let path = dir.join(format!("{test}.obj"));
    std::fs::write(&path, text).expect("write the OBJ");
    let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{test}: {e}"));
    let _ = std::fs::remove_dir_all(&dir);
    scene
}

/// A session on the seed pipeline.
pub fn session(scene: Scene) -> Session {
    session_of(PIPELINE, scene)
}

/// One rendered frame with every texture of its plan read back.
pub struct Frame {
    pub case: String,
    pub images: BTreeMap<String, ImageF32>,
    pub inputs: FrameInputs,
    pub request: FrameRequest,
}

/// Renders `sets` at `size` and reads back every texture of the plan. With
/// `BOUNCE_HARD_IMAGES=<dir>` the display output is also written to `<dir>/<case>.png`.
pub fn render(s: &Session, case: &str, size: (u32, u32), sets: &[&str]) -> Frame {
    let req = request(s, size, sets);
    let (renderer, _) = s
        .render(&req)
        .unwrap_or_else(|e| panic!("{case}: the frame renders: {e:#}"));
    let inputs = s.frame_inputs(&req).expect("frame inputs");
    let images = read_all(s, &renderer, case);
    if let Ok(dir) = std::env::var("BOUNCE_HARD_IMAGES") {
        save_for_inspection(Path::new(&dir), case, &images);
    }
    Frame {
        case: case.to_owned(),
        images,
        inputs,
        request: req,
    }
}

/// Every texture of the renderer's plan, read back after its last frame, by name.
pub fn read_all(s: &Session, renderer: &Renderer, case: &str) -> BTreeMap<String, ImageF32> {
    let mut images = BTreeMap::new();
    for t in &renderer.plan().textures {
        let name = s.graph.resources[t.resource].name.clone();
        let image = renderer
            .read(&s.gpu, &name)
            .unwrap_or_else(|e| panic!("{case}: read back {name}: {e}"));
        images.insert(name, image);
    }
    // A texture that a disabled pass forwards (a sum passed through) is read as what its
    // readers get.
    let plan = renderer.plan();
    for (id, resource) in s.graph.resources.enumerate() {
        let target = &s.graph.resources[plan.alias[id]].name;
        if plan.alias[id] != id
            && !images.contains_key(&resource.name)
            && let Some(image) = images.get(target).cloned()
        {
            images.insert(resource.name.clone(), image);
        }
    }
    images
}

/// The display output, and direct and indirect each scaled to its own maximum, side by side and
/// enlarged, for a person to look at.
fn save_for_inspection(dir: &Path, case: &str, images: &BTreeMap<String, ImageF32>) {
    std::fs::create_dir_all(dir).expect("image folder");
    let output = &images["output"];
    let (w, h) = (output.width.min(256), output.height.min(256));
    let zoom = (320 / w.max(h)).max(1);
    let mut sheet = image::RgbImage::new(3 * w * zoom, h * zoom);
    for (panel, name) in ["output", "direct", "indirect"].iter().enumerate() {
        let Some(image) = images.get(*name) else {
            continue;
        };
        let peak = if *name == "output" {
            1.0
        } else {
            image
                .data
                .iter()
                .flat_map(|p| p[..3].iter().copied())
                .filter(|c| c.is_finite())
                .fold(0.0f32, f32::max)
                .max(f32::MIN_POSITIVE)
        };
        for y in 0..h * zoom {
            for x in 0..w * zoom {
                let p = image.data[((y / zoom) * image.width + x / zoom) as usize];
                let encode = |c: f32| {
                    let v = (c / peak).clamp(0.0, 1.0);
                    let v = if *name == "output" { v } else { v.sqrt() };
                    (v * 255.0).round() as u8
                };
                sheet.put_pixel(
                    panel as u32 * w * zoom + x,
                    y,
                    image::Rgb([encode(p[0]), encode(p[1]), encode(p[2])]),
                );
            }
        }
    }
    sheet
        .save(dir.join(format!("{case}.png")))
        .expect("write the inspection sheet");
}

impl Frame {
    pub fn image(&self, name: &str) -> &ImageF32 {
        self.images
            .get(name)
            .unwrap_or_else(|| panic!("{}: `{name}` is not in the frame", self.case))
    }

    pub fn image4(&self, name: &str) -> Image4 {
        let i = self.image(name);
        Image4 {
            width: i.width,
            height: i.height,
            data: i.data.clone(),
        }
    }

    pub fn light(&self) -> &LightInput {
        self.inputs
            .lights
            .first()
            .unwrap_or_else(|| panic!("{}: the frame has no light", self.case))
    }

    pub fn pixels(&self) -> usize {
        self.image("gbuffer.position").data.len()
    }

    /// Whether G-buffer pixel `i` holds geometry.
    pub fn is_geometry(&self, i: usize) -> bool {
        self.image("gbuffer.position").data[i][3] > 0.5
    }

    pub fn geometry_count(&self) -> usize {
        (0..self.pixels()).filter(|&i| self.is_geometry(i)).count()
    }

    pub fn int(&self, name: &str) -> i64 {
        self.request.params.int(name).expect("an int parameter")
    }

    pub fn float(&self, name: &str) -> f32 {
        self.request.params.float(name).expect("a float parameter") as f32
    }

    pub fn rsm_size(&self) -> (u32, u32) {
        let p = self.image("rsm.sun.position");
        (p.width, p.height)
    }

    /// `A_t`, as the renderer computes it for the Light block.
    pub fn texel_area(&self) -> f32 {
        self.light().texel_area(self.rsm_size())
    }

    /// `E_L * A_t` per channel, as the renderer computes it for the Light block.
    pub fn texel_flux(&self) -> Vec3 {
        self.light().texel_scale(self.rsm_size())
    }

    pub fn sampler(&self) -> Sampler {
        let name = self
            .request
            .params
            .enum_value("rsm.sampler")
            .expect("sampler");
        Sampler::from_name(name).expect("a known sampler")
    }

    pub fn gather_params(&self) -> GatherParams {
        GatherParams {
            sampler: self.sampler(),
            vpl_count: self.int("rsm.vpl_count") as u32,
            radius_texels: self.float("rsm.radius"),
            strength: self.float("rsm.strength"),
            clamp_k: self.float("rsm.clamp_k"),
        }
    }

    pub fn gbuffer(&self) -> GBuffer {
        GBuffer {
            albedo: self.image4("gbuffer.albedo"),
            normal: self.image4("gbuffer.normal"),
            position: self.image4("gbuffer.position"),
        }
    }

    /// The RSM as stored (reflectance; the light space carries the texel flux).
    pub fn rsm(&self) -> Rsm {
        Rsm {
            flux: self.image4("rsm.sun.flux"),
            normal: self.image4("rsm.sun.normal"),
            position: self.image4("rsm.sun.position"),
        }
    }

    pub fn light_space(&self) -> LightSpace {
        LightSpace {
            view_projection: self.light().view_proj,
            texel_area: self.texel_area(),
            texel_flux: self.texel_flux(),
        }
    }

    /// The CPU reference gather on this frame's own read-back textures.
    pub fn cpu_indirect(&self, params: &GatherParams) -> Image4 {
        bounce_reference::gather(&self.gbuffer(), &self.rsm(), &self.light_space(), params)
            .unwrap_or_else(|e| panic!("{}: reference gather: {e}", self.case))
    }

    /// No NaN, no Inf in any resource of the frame.
    pub fn assert_finite(&self) {
        for (name, image) in &self.images {
            assert_eq!(
                image.first_non_finite(),
                None,
                "{}: `{name}` holds a NaN or Inf at that pixel",
                self.case
            );
        }
    }

    /// Every direct pixel within `rho/pi * E_L * max(0, n.w_L)` (V <= 1); returns how many
    /// geometry pixels are fully lit (`V = 1` to 1e-4) and how many face the light.
    pub fn assert_direct_bounded(&self) -> (usize, usize) {
        let direct = self.image("direct");
        let albedo = self.image("gbuffer.albedo");
        let normal = self.image("gbuffer.normal");
        let light = self.light();
        let (mut lit, mut facing) = (0, 0);
        for i in 0..self.pixels() {
            if !self.is_geometry(i) {
                assert_eq!(
                    direct.data[i][..3],
                    [0.0; 3],
                    "{}: background lit",
                    self.case
                );
                continue;
            }
            let n = Vec3::from_slice(&normal.data[i][..3]).normalize();
            let cos = n.dot(light.direction_to_light).max(0.0);
            let mut full = cos > 0.0;
            facing += usize::from(full);
            for c in 0..3 {
                let bound = f64::from(albedo.data[i][c]) / std::f64::consts::PI
                    * f64::from(light.irradiance()[c])
                    * f64::from(cos);
                let value = f64::from(direct.data[i][c]);
                assert!(
                    value >= 0.0 && value <= bound * (1.0 + 1e-4) + f64::MIN_POSITIVE,
                    "{}: direct pixel {i} channel {c} is {value:e}, above rho/pi E cos = {bound:e}",
                    self.case
                );
                if bound > 0.0 && value < bound * (1.0 - 1e-4) {
                    full = false;
                }
            }
            lit += usize::from(full);
        }
        (lit, facing)
    }

    /// The clamp's bound on `S` (module docs) for every geometry pixel; returns the largest
    /// `S / (rho_max E_L)` seen, the pixel's irradiance relative to a white hemisphere of the light.
    pub fn assert_indirect_bounded(&self) -> f64 {
        let indirect = self.image("indirect");
        let albedo = self.image("gbuffer.albedo");
        let flux = self.image("rsm.sun.flux");
        let p = self.gather_params();
        let r = f64::from(p.radius_texels);
        let (w, h) = self.rsm_size();
        let pi = std::f64::consts::PI;
        let weight = match p.sampler {
            Sampler::Paper => 3.0 * pi * r * r,
            Sampler::Full => (pi * (r + 0.71) * (r + 0.71)).min(f64::from(w) * f64::from(h)),
            Sampler::Whole => f64::from(w) * f64::from(h),
            // Unbiased and its per-pixel variants: weights 2 pi r^2 xi1 with xi1 < 1.
            _ => 2.0 * pi * r * r,
        };
        let k = f64::from(p.clamp_k);
        let strength = f64::from(p.strength);
        let irradiance = self.light().irradiance();
        let mut worst: f64 = 0.0;
        for c in 0..3 {
            let max_f = flux
                .data
                .iter()
                .map(|t| f64::from(t[c]))
                .fold(0.0, f64::max);
            // Phi_p = f * texel_flux = f * A_t * E_L in channel c (to f32 rounding): s = E_L[c].
            let s = f64::from(irradiance[c]);
            // Normals read back from 16-bit floats are unit to 1e-3: 1.01 covers |n_p||n|.
            let bound = weight * max_f * s / (pi * k * k) * 1.01;
            for i in 0..self.pixels() {
                if !self.is_geometry(i) {
                    assert_eq!(indirect.data[i][c], 0.0, "{}: background", self.case);
                    continue;
                }
                let rho = f64::from(albedo.data[i][c]);
                let value = f64::from(indirect.data[i][c]);
                assert!(value >= 0.0, "{}: negative indirect at {i}", self.case);
                if rho <= 0.0 {
                    continue;
                }
                let irr = value * pi / (strength * rho);
                if k > 0.0 {
                    assert!(
                        irr <= bound,
                        "{}: pixel {i} channel {c}: S = {irr:e} above the clamp's bound {bound:e}",
                        self.case
                    );
                }
                let white = f64::from(irradiance[c]) * max_f;
                if white > 0.0 {
                    worst = worst.max(irr / white);
                }
            }
        }
        worst
    }

    /// GPU indirect against the CPU reference on the same textures: relative RMSE over the
    /// geometry below 1e-3 and the largest error below 5% of the brightest reference pixel
    /// (a sample within an ulp of a texel edge may land in the neighbouring texel on one side,
    /// see bounce-reference's precision notes). Returns the RMSE.
    pub fn assert_matches_reference(&self, params: &GatherParams) -> f64 {
        let cpu = self.cpu_indirect(params);
        let gpu = self.image4("indirect");
        let mask = bounce_reference::geometry_mask(&self.gbuffer());
        let peak = cpu
            .data
            .iter()
            .flat_map(|p| p[..3].iter().copied())
            .fold(0.0f32, f32::max);
        if peak == 0.0 {
            assert!(
                gpu.data.iter().all(|p| p[..3] == [0.0; 3]),
                "{}: the reference is black but the GPU is not",
                self.case
            );
            return 0.0;
        }
        let rmse = bounce_reference::relative_rmse(&gpu, &cpu, &mask).expect("same sizes");
        let max = bounce_reference::max_relative_error(&gpu, &cpu, &mask, 1e-3 * f64::from(peak))
            .expect("same sizes");
        assert!(
            rmse < 1e-3,
            "{}: relative RMSE {rmse:e} against the CPU reference",
            self.case
        );
        assert!(max < 0.05, "{}: max relative error {max:e}", self.case);
        rmse
    }

    /// Mean of the rgb channels of `name` over the geometry pixels.
    pub fn mean(&self, name: &str) -> f64 {
        let image = self.image(name);
        let (mut sum, mut n) = (0.0, 0usize);
        for i in 0..self.pixels() {
            if self.is_geometry(i) {
                sum += image.data[i][..3]
                    .iter()
                    .map(|c| f64::from(*c))
                    .sum::<f64>()
                    / 3.0;
                n += 1;
            }
        }
        if n == 0 { 0.0 } else { sum / n as f64 }
    }
}

/// The scene's directional light, replaced (direction normalised as the loader does).
pub fn with_light(mut scene: Scene, direction: Vec3, irradiance: Vec3) -> Scene {
    let Some(Light::Directional(light)) = scene.lights.first_mut() else {
        panic!("the scene has a directional light");
    };
    light.direction = direction.normalize();
    light.irradiance = irradiance;
    light.validate().expect("a valid light");
    scene
}

pub fn with_camera(mut scene: Scene, camera: Camera) -> Scene {
    camera.validate().expect("a valid camera");
    scene.camera = camera;
    scene
}

/// The same scene with every length multiplied by `factor` (meshes, where the objects stand,
/// camera).
pub fn scaled(mut scene: Scene, factor: f32) -> Scene {
    for m in &mut scene.meshes {
        for p in &mut m.mesh.positions {
            for c in p.iter_mut() {
                *c *= factor;
            }
        }
        m.bounds = m.bounds.map(|b| b.scaled(factor));
    }
    for o in &mut scene.objects {
        o.transform.translation *= factor;
    }
    scene.place_at(scene.time).expect("the scaled scene places");
    scene.camera.position *= factor;
    scene.camera.target *= factor;
    scene
}

/// `(x, y)` of pixel index `i` in an image `width` wide.
pub fn xy(i: usize, width: u32) -> (u32, u32) {
    (i as u32 % width, i as u32 / width)
}

/// The converging pipeline, which the hard cases run as well as the seed's: its histories and
/// the grid's reservoirs must stay finite wherever the seed's single frame does.
pub const CONVERGE: &str = "pipelines/converge.ron";

/// How the hard cases run the converging pipeline: its default sampler, and with ReSTIR's reuse
/// of the grid's reservoirs (`reuse.enabled`, off by default), whose pass must then run.
pub const CONVERGING: [(&str, &[&str]); 2] = [("map", &[]), ("reuse", &["reuse.enabled=true"])];

/// Frames each configuration accumulates: the reused reservoirs are read back as the next
/// frame's history three times.
pub const CONVERGING_FRAMES: u32 = 4;

/// `scene` through pipelines/converge.ron in each configuration of [`CONVERGING`] (with `sets`),
/// [`CONVERGING_FRAMES`] frames at `size` from its own camera: after every frame no texture of
/// the plan (histories, reservoirs, the reused ones) holds a NaN or an Inf, and the indirect light
/// shown is nowhere negative. Returns each configuration's last frame.
pub fn converging(scene: &Scene, case: &str, size: (u32, u32), sets: &[&str]) -> Vec<Frame> {
    let s = session_of(CONVERGE, scene.clone());
    let mut frames = Vec::new();
    for (name, config) in CONVERGING {
        let case = format!("{case}_converge_{name}");
        let mut all = sets.to_vec();
        all.extend_from_slice(config);
        let req = request(&s, size, &all);
        let renderer = s
            .renderer(&req)
            .unwrap_or_else(|e| panic!("{case}: the renderer: {e:#}"));
        let inputs = s.frame_inputs(&req).expect("frame inputs");
        let reuse = all.contains(&"reuse.enabled=true");
        let mut images = BTreeMap::new();
        for i in 0..CONVERGING_FRAMES {
            let report = renderer
                .render(&s.gpu, &inputs)
                .unwrap_or_else(|e| panic!("{case}: frame {i} renders: {e:#}"));
            assert_eq!(
                report.steps.iter().any(|n| n == "reuse"),
                reuse,
                "{case}: frame {i} runs the reuse pass exactly when it is enabled: {:?}",
                report.steps
            );
            images = read_all(&s, &renderer, &case);
            for (texture, image) in &images {
                assert_eq!(
                    image.first_non_finite(),
                    None,
                    "{case}: frame {i}: `{texture}` holds a NaN or Inf at that pixel"
                );
            }
        }
        let reservoirs: &[&str] = if reuse {
            &["reused.reservoir", "reused.vpl"]
        } else {
            &[]
        };
        for texture in ["temporal.lighting", "indirect.denoised", "taa.final"]
            .iter()
            .chain(reservoirs)
        {
            assert!(
                images.contains_key(*texture),
                "{case}: `{texture}` was checked"
            );
        }
        let negative = images["indirect.denoised"]
            .data
            .iter()
            .position(|p| p[..3].iter().any(|&c| c < 0.0));
        assert_eq!(
            negative, None,
            "{case}: negative indirect light at that pixel"
        );
        frames.push(Frame {
            case,
            images,
            inputs,
            request: req,
        });
    }
    frames
}
