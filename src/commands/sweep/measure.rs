//! One sweep point: its frames timed (alternately with the same frame without indirect light),
//! and its errors against the CPU references of its output size.

use super::config::{PointNames, light_map};
use super::grid::Point;
use super::reference;
use super::report::Row;
use super::stats::Spread;
use super::{SweepArgs, describe};
use anyhow::{Context as _, Result, bail};
use bounce::session::{FrameRequest, Session};
use bounce_gpu::{FrameReport, ImageF32, Renderer};
use bounce_graph::ParamValues;
use bounce_reference::{GBuffer, GatherParams, Image4, LightSpace, Rsm, Sampler, is_geometry};
use indicatif::ProgressBar;
use std::collections::HashMap;
use std::collections::hash_map::Entry;

fn image4(image: ImageF32) -> Image4 {
    Image4 {
        width: image.width,
        height: image.height,
        data: image.data,
    }
}

/// What every point at one output size is compared with.
pub struct SizeReference {
    gbuffer: GBuffer,
    pixels: Vec<usize>,
    /// `whole` at the reference RSM resolution, at `pixels`.
    whole: Vec<[f64; 3]>,
    /// The direct light with the reference RSM resolution's shadow map.
    direct: Image4,
    geometry: usize,
}

pub struct Sweep<'a> {
    /// What the points vary and read, by role.
    pub names: &'static PointNames,
    /// The pipeline has `rsm.enabled`: each point is timed against the frame without RSM.
    pub has_rsm_switch: bool,
    pub session: &'a Session,
    pub args: &'a SweepArgs,
    pub base: ParamValues,
    pub has_interp: bool,
    pub indirect_view: String,
    pub recompute_view: Option<String>,
    /// The timed passes, by name.
    pub indirect_passes: Vec<String>,
    pub strength: f32,
    pub clamp_k: f32,
    /// The RSM of each resolution, as the reference reads it (flux in W), and its light space.
    pub maps: HashMap<u32, (Rsm, LightSpace)>,
}

impl Sweep<'_> {
    fn radius(point: &Point) -> f32 {
        (point.radius * f64::from(point.rsm)) as f32
    }

    fn request(&self, point: &Point) -> Result<FrameRequest> {
        let decls = &self.session.graph.loaded.pipeline.parameters;
        let mut params = self.base.clone();
        let n = self.names;
        let mut sets = vec![
            format!("{}={}", n.reference.map_size, point.rsm),
            format!("{}={}", n.sample_count, point.vpl.max(1)),
            format!("{}={}", n.radius, Self::radius(point)),
            format!("{}={}", n.sampler, point.sampler.name()),
        ];
        if self.has_interp {
            sets.push(format!("{}={}", n.interpolation, point.interp));
        }
        for s in &sets {
            params
                .set_assignment(decls, s)
                .with_context(|| format!("sweep point {}: {s}", describe(point)))?;
        }
        Ok(FrameRequest {
            view: None,
            size: point.size,
            params,
            // Every texture stays readable after the frame (the errors need several of them).
            keep_all: true,
        })
    }

    fn read(&self, renderer: &Renderer, name: &str) -> Result<Image4> {
        Ok(image4(renderer.read(&self.session.gpu, name)?))
    }

    /// Reads the RSM of a frame rendered at resolution `res` into the reference's units.
    fn read_maps(&mut self, renderer: &Renderer, request: &FrameRequest, res: u32) -> Result<()> {
        if self.maps.contains_key(&res) {
            return Ok(());
        }
        let inputs = self.session.frame_inputs(request)?;
        let Some(light) = inputs.lights.first().cloned() else {
            bail!("the scene has no directional light: nothing to gather");
        };
        // The RSM stores reflectance only; the reference multiplies the texel flux back
        // (shaders/rsm.wgsl).
        let Some(name) = renderer.graph().lights.first().map(|l| l.name.clone()) else {
            bail!("the scene has no light: nothing to gather");
        };
        let [flux, normal, position] = self.names.reference.light_maps.map(|m| light_map(m, &name));
        let rsm = Rsm {
            flux: self.read(renderer, &flux)?,
            normal: self.read(renderer, &normal)?,
            position: self.read(renderer, &position)?,
        };
        let space = LightSpace {
            view_projection: light.view_proj,
            texel_area: light.texel_area((res, res)),
            texel_flux: light.texel_scale((res, res)),
        };
        self.maps.insert(res, (rsm, space));
        Ok(())
    }

    fn gather_params(&self, sampler: Sampler, radius: f32) -> GatherParams {
        GatherParams {
            sampler,
            vpl_count: 0,
            radius_texels: radius,
            strength: self.strength,
            clamp_k: self.clamp_k,
        }
    }

    /// Renders the reference frame of an output size (the finest RSM) and computes `whole`.
    fn size_reference(&mut self, size: (u32, u32), ref_rsm: u32) -> Result<SizeReference> {
        let point = Point {
            size,
            rsm: ref_rsm,
            radius: 0.01,
            sampler: Sampler::Paper,
            vpl: 1,
            interp: false,
        };
        let request = self.request(&point)?;
        let (renderer, _) = self.session.render(&request)?;
        let [albedo, normal, position] = self.names.reference.gbuffer;
        let gbuffer = GBuffer {
            albedo: self.read(&renderer, albedo)?,
            normal: self.read(&renderer, normal)?,
            position: self.read(&renderer, position)?,
        };
        let direct = self.read(&renderer, self.names.direct)?;
        self.read_maps(&renderer, &request, ref_rsm)?;
        let pixels = reference::choose_pixels(&gbuffer.position, self.args.ref_pixels);
        if pixels.is_empty() {
            bail!("at {}x{} no pixel sees geometry", size.0, size.1);
        }
        let geometry = gbuffer
            .position
            .data
            .iter()
            .filter(|p| is_geometry(p[3]))
            .count();
        let (rsm, light) = &self.maps[&ref_rsm];
        let whole = reference::radiance_at(
            &gbuffer,
            rsm,
            light,
            &self.gather_params(Sampler::Whole, 0.0),
            &pixels,
            None,
        )?;
        Ok(SizeReference {
            gbuffer,
            pixels,
            whole,
            direct,
            geometry,
        })
    }
}

type FullKey = ((u32, u32), u32, u64);

/// The frame without indirect light of an (output size, RSM resolution), ready to render.
type Baseline = (((u32, u32), u32), Renderer, bounce_gpu::FrameInputs);

/// What later points reuse: each output size's references, `full` per (size, RSM, radius), and
/// the frame without indirect light of the last (size, RSM).
#[derive(Default)]
pub struct Memo {
    sizes: HashMap<(u32, u32), SizeReference>,
    fulls: HashMap<FullKey, Vec<[f64; 3]>>,
    baseline: Option<Baseline>,
}

impl Sweep<'_> {
    /// Renders, times and compares one point.
    pub fn point(
        &mut self,
        point: &Point,
        memo: &mut Memo,
        ref_rsm: u32,
        progress: &ProgressBar,
    ) -> Result<Row> {
        let session = self.session;
        if let Entry::Vacant(slot) = memo.sizes.entry(point.size) {
            progress.set_message(format!(
                "reference at {}x{} (whole, RSM {ref_rsm}²)",
                point.size.0, point.size.1
            ));
            slot.insert(self.size_reference(point.size, ref_rsm)?);
            progress.set_message(describe(point));
        }
        self.baseline(point, memo)?;
        let request = self.request(point)?;
        let (renderer, _) = session.render(&request)?;
        let timed = self.time_frames(&renderer, &request, memo)?;
        let gpu = self.gpu_times(&timed.reports);
        let frame_wall_ms =
            Spread::of(&timed.reports.iter().map(|r| r.wall_ms).collect::<Vec<_>>());

        let indirect = self.read(&renderer, &self.indirect_view)?;
        let direct = self.read(&renderer, self.names.direct)?;
        self.read_maps(&renderer, &request, point.rsm)?;
        let radius = Sweep::radius(point);
        let key = self.full_reference(point, memo)?;
        let sref = &memo.sizes[&point.size];
        let recomputed = match (&self.recompute_view, point.interp) {
            (Some(view), true) => {
                let mask = self.read(&renderer, view)?;
                let count = mask.data.iter().filter(|p| is_geometry(p[3])).count();
                Some(count as f64 / sref.geometry.max(1) as f64)
            }
            _ => None,
        };
        let errors = reference::errors(
            &sref.pixels,
            &indirect,
            &direct,
            &memo.fulls[&key],
            &sref.whole,
            &sref.direct,
        );
        let row = Row {
            point: point.clone(),
            radius_texels: radius,
            factor: self.base.int(self.names.factor).unwrap_or(1).max(1) as u32,
            warmup: self.args.warmup,
            reps: self.args.reps,
            indirect_ms: gpu.indirect_ms,
            frame_gpu_ms: gpu.frame_gpu_ms,
            indirect_wall_ms: Spread::of(&timed.diffs).median,
            baseline_wall_ms: Spread::of(&timed.base_ms).median,
            frame_wall_ms,
            recomputed,
            err_indirect_full: errors.indirect_full,
            err_final_full: errors.final_full,
            err_indirect_whole: errors.indirect_whole,
            err_final_whole: errors.final_whole,
            ref_pixels: sref.pixels.len(),
            pareto_indirect: false,
            pareto_final: false,
            steps: gpu.steps,
        };
        Ok(row)
    }

    /// The same frame without indirect light (no RSM pass, no gather), rendered in turn with the
    /// point's frames: each repetition's wall-clock difference is measured under the same load on
    /// the machine, and their median is the wall-clock cost of the indirect light. Kept in `memo`
    /// while the (size, RSM resolution) stays the same.
    fn baseline(&self, point: &Point, memo: &mut Memo) -> Result<()> {
        let session = self.session;
        let key = (point.size, point.rsm);
        if !self.has_rsm_switch || memo.baseline.as_ref().is_some_and(|(k, _, _)| *k == key) {
            return Ok(());
        }
        let mut request = self.request(point)?;
        request.keep_all = false;
        request.params.set_assignment(
            &session.graph.loaded.pipeline.parameters,
            &format!("{}=false", self.names.switch),
        )?;
        let (renderer, _) = session.render(&request)?;
        let inputs = session.frame_inputs(&request)?;
        memo.baseline = Some((key, renderer, inputs));
        Ok(())
    }

    /// The point's frames after the warm-up, each with the baseline frame's time after it.
    fn time_frames(
        &self,
        renderer: &Renderer,
        request: &FrameRequest,
        memo: &Memo,
    ) -> Result<TimedFrames> {
        let session = self.session;
        let inputs = session.frame_inputs(request)?;
        let mut timed = TimedFrames::default();
        // Full frames (the sweep times whole frames, which change-driven execution would skip
        // for an unchanged scene), every step measured (bounce_gpu::timer_check).
        let full_frame = |r: &Renderer, i: &bounce_gpu::FrameInputs| {
            r.invalidate();
            r.render_measured(&session.gpu, i)
        };
        for rep in 0..(self.args.warmup + self.args.reps) {
            let report = full_frame(renderer, &inputs)?;
            let base = match &memo.baseline {
                Some((_, r, i)) => full_frame(r, i)?.wall_ms,
                None => f64::NAN,
            };
            if rep >= self.args.warmup {
                timed.base_ms.push(base);
                timed.diffs.push(report.wall_ms - base);
                timed.reports.push(report);
            }
        }
        Ok(timed)
    }

    /// The indirect passes' GPU time per frame, the frame's, and each indirect pass's median.
    fn gpu_times(&self, timed: &[FrameReport]) -> GpuTimes {
        let names = &timed[0].steps;
        // A step no timer measured counts as NaN: the sum is then no number rather than a
        // wrong one.
        let gpu: Vec<Vec<f64>> = timed
            .iter()
            .filter_map(|r| r.times.as_ref())
            .map(|t| t.ms.iter().map(|ms| ms.unwrap_or(f64::NAN)).collect())
            .collect();
        let sum_of = |keep: &dyn Fn(&str) -> bool| -> Vec<f64> {
            gpu.iter()
                .map(|t| {
                    names
                        .iter()
                        .zip(t.iter())
                        .filter(|(n, _)| keep(n))
                        .map(|(_, ms)| ms)
                        .sum()
                })
                .collect()
        };
        let is_indirect = |n: &str| self.is_indirect_pass(n);
        let steps = names
            .iter()
            .enumerate()
            .filter(|(_, n)| is_indirect(n))
            .map(|(i, n)| {
                let per: Vec<f64> = gpu.iter().filter_map(|t| t.get(i).copied()).collect();
                (n.clone(), Spread::of(&per).median)
            })
            .collect();
        GpuTimes {
            indirect_ms: Spread::of(&sum_of(&is_indirect)),
            frame_gpu_ms: Spread::of(&sum_of(&|_| true)).median,
            steps,
        }
    }

    fn is_indirect_pass(&self, n: &str) -> bool {
        self.indirect_passes.iter().any(|p| p == n)
    }

    /// The `full` reference of the point's (size, RSM, radius), computed once; returns its key.
    fn full_reference(&self, point: &Point, memo: &mut Memo) -> Result<FullKey> {
        let key = (point.size, point.rsm, point.radius.to_bits());
        if let Entry::Vacant(slot) = memo.fulls.entry(key) {
            let sref = &memo.sizes[&point.size];
            let (rsm, light) = &self.maps[&point.rsm];
            slot.insert(reference::radiance_at(
                &sref.gbuffer,
                rsm,
                light,
                &self.gather_params(Sampler::Full, Sweep::radius(point)),
                &sref.pixels,
                None,
            )?);
        }
        Ok(key)
    }
}

/// A point's timed frames, the baseline's wall-clock time after each, and their differences.
#[derive(Default)]
struct TimedFrames {
    reports: Vec<FrameReport>,
    base_ms: Vec<f64>,
    diffs: Vec<f64>,
}

/// What the timestamps measured of a point's frames.
struct GpuTimes {
    indirect_ms: Spread,
    frame_gpu_ms: f64,
    steps: Vec<(String, f64)>,
}
