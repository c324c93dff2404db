//! The sweep's frames axis: what accumulating frames buys. The converging pipeline
//! (pipelines/converge.ron) renders successive frames of one view, still or orbiting, with its
//! edge-aware filter on and off; after 1, 2, 4, ... frames its indirect image is compared with
//! the whole-map CPU reference at that frame's camera (the same pixels, maps and estimator as
//! the single-frame points' "vs whole"), beside the time per frame and the time accumulated.

use super::reference;
use anyhow::{Context as _, Result, bail};
use bounce::session::{FrameRequest, Session};
use bounce_gpu::ImageF32;
use bounce_graph::ParamValues;
use bounce_reference::{GBuffer, GatherParams, Image4, LightSpace, Rsm, Sampler};
use std::fmt::Write as _;

/// One measurement of the frames axis.
#[derive(Debug, Clone, PartialEq)]
pub struct FramesRow {
    pub orbit: bool,
    pub filter: bool,
    /// Frames accumulated.
    pub frames: u32,
    /// Median wall clock of a frame after the first, submit to completion.
    pub frame_wall_ms: f64,
    /// Wall clock of all the frames so far.
    pub total_wall_ms: f64,
    /// Relative RMSE of the indirect image against the whole-map reference.
    pub err_indirect_whole: f64,
}

/// What the axis is run with.
pub struct FramesSweep<'a> {
    pub session: &'a Session,
    pub base: ParamValues,
    pub size: (u32, u32),
    pub rsm: u32,
    pub frames: Vec<u32>,
    pub orbit_step: f32,
    pub ref_pixels: usize,
}

fn image4(image: ImageF32) -> Image4 {
    Image4 {
        width: image.width,
        height: image.height,
        data: image.data,
    }
}

impl FramesSweep<'_> {
    fn request(&self, filter: bool) -> Result<FrameRequest> {
        let decls = &self.session.graph.loaded.pipeline.parameters;
        let mut params = self.base.clone();
        let last = self.frames.iter().copied().max().unwrap_or(1);
        for s in [
            format!("rsm.size={}", self.rsm),
            format!("denoise.enabled={filter}"),
            // The cap is at least the longest accumulation: every frame counts 1/n.
            format!("temporal.max_history={}", last.max(1)),
        ] {
            params
                .set_assignment(decls, &s)
                .with_context(|| format!("the frames axis: {s}"))?;
        }
        Ok(FrameRequest {
            view: Some("indirect".to_owned()),
            size: self.size,
            params,
            keep_all: true,
        })
    }

    /// The four series (still and orbiting, filter on and off), each frame count of `frames`.
    pub fn run(&self, progress: impl Fn(&str)) -> Result<Vec<FramesRow>> {
        let mut rows = Vec::new();
        for orbit in [false, true] {
            for filter in [true, false] {
                progress(&format!(
                    "frames: {}, filter {}",
                    if orbit { "orbit" } else { "still" },
                    if filter { "on" } else { "off" }
                ));
                rows.extend(self.series(orbit, filter)?);
            }
        }
        Ok(rows)
    }

    fn series(&self, orbit: bool, filter: bool) -> Result<Vec<FramesRow>> {
        let s = self.session;
        let request = self.request(filter)?;
        let renderer = s.renderer(&request)?;
        let last = self.frames.iter().copied().max().unwrap_or(0);
        let Some(light) = renderer.graph().lights.first().map(|l| l.name.clone()) else {
            bail!("the scene has no light: nothing to gather");
        };
        let read = |name: &str| -> Result<Image4> { Ok(image4(renderer.read(&s.gpu, name)?)) };
        let mut walls = Vec::new();
        let mut maps: Option<(Rsm, LightSpace)> = None;
        // A still camera's reference is the same at every count.
        let mut still_reference: Option<(Vec<usize>, Vec<[f64; 3]>)> = None;
        let mut rows = Vec::new();
        for i in 0..last {
            let camera = if orbit {
                s.scene.camera.orbited(i as f32 * self.orbit_step)
            } else {
                s.scene.camera
            };
            let inputs = s.frame_inputs_with_camera(&request, &camera)?;
            // Every step runs: the frame's whole cost, whatever the history decided.
            walls.push(renderer.render_full(&s.gpu, &inputs)?.wall_ms);
            if !self.frames.contains(&(i + 1)) {
                continue;
            }
            if maps.is_none() {
                let Some(l) = inputs.lights.first() else {
                    bail!("the scene has no light: nothing to gather");
                };
                let res = (self.rsm, self.rsm);
                maps = Some((
                    Rsm {
                        flux: read(&format!("rsm.{light}.flux"))?,
                        normal: read(&format!("rsm.{light}.normal"))?,
                        position: read(&format!("rsm.{light}.position"))?,
                    },
                    LightSpace {
                        view_projection: l.view_proj,
                        texel_area: l.texel_area(res),
                        texel_flux: l.texel_flux(res),
                    },
                ));
            }
            let Some((rsm, space)) = &maps else { continue };
            let gbuffer = GBuffer {
                albedo: read("gbuffer.albedo")?,
                normal: read("gbuffer.normal")?,
                position: read("gbuffer.position")?,
            };
            let (pixels, whole) = match (&still_reference, orbit) {
                (Some(r), false) => r.clone(),
                _ => {
                    let pixels = reference::choose_pixels(&gbuffer.position, self.ref_pixels);
                    let params = GatherParams {
                        sampler: Sampler::Whole,
                        vpl_count: 0,
                        radius_texels: 0.0,
                        strength: self.base.float("rsm.strength").unwrap_or(1.0) as f32,
                        clamp_k: self.base.float("rsm.clamp_k").unwrap_or(1.0) as f32,
                    };
                    let whole = reference::radiance_at(&gbuffer, rsm, space, &params, &pixels)?;
                    if !orbit {
                        still_reference = Some((pixels.clone(), whole.clone()));
                    }
                    (pixels, whole)
                }
            };
            let view = renderer.plan().view_resource;
            let indirect = read(&renderer.graph().resources[view].name)?;
            let at = |k: usize, c: usize| {
                indirect
                    .data
                    .get(pixels[k])
                    .map_or(f64::NAN, |p| f64::from(p[c]))
            };
            let err =
                reference::relative_rmse(pixels.len(), at, |k, c| whole[k][c], |k, c| whole[k][c]);
            let mut warm: Vec<f64> = walls.iter().skip(1).copied().collect();
            if warm.is_empty() {
                warm = walls.clone();
            }
            warm.sort_by(f64::total_cmp);
            rows.push(FramesRow {
                orbit,
                filter,
                frames: i + 1,
                frame_wall_ms: warm[warm.len() / 2],
                total_wall_ms: walls.iter().sum(),
                err_indirect_whole: err,
            });
        }
        Ok(rows)
    }
}

/// The frames axis as CSV.
pub fn csv(device: &str, rows: &[FramesRow]) -> String {
    let mut out = String::from(
        "device,motion,filter,frames,frame_wall_ms,total_wall_ms,err_indirect_whole\n",
    );
    for r in rows {
        let _ = writeln!(
            out,
            "\"{}\",{},{},{},{:.3},{:.3},{:.5}",
            device.replace('"', "'"),
            if r.orbit { "orbit" } else { "still" },
            if r.filter { "on" } else { "off" },
            r.frames,
            r.frame_wall_ms,
            r.total_wall_ms,
            r.err_indirect_whole
        );
    }
    out
}

/// The frames axis as a Markdown table: one row per frame count, a column per series.
pub fn markdown(rows: &[FramesRow], orbit_step: f32) -> String {
    let mut frames: Vec<u32> = rows.iter().map(|r| r.frames).collect();
    frames.sort_unstable();
    frames.dedup();
    let cell = |orbit: bool, filter: bool, n: u32| {
        rows.iter()
            .find(|r| r.orbit == orbit && r.filter == filter && r.frames == n)
            .map_or("-".to_owned(), |r| {
                format!(
                    "{:.1}% ({:.0} ms)",
                    100.0 * r.err_indirect_whole,
                    r.total_wall_ms
                )
            })
    };
    let mut out = format!(
        "\n## Accumulated frames (pipelines/converge.ron)\n\n\
         Indirect error against the whole-map reference at the last frame's camera (relative \
         RMSE), and in brackets the wall clock of all the frames so far; orbit: the camera \
         turns {orbit_step} degrees about +y per frame.\n\n\
         | frames | still, filter on | still, filter off | orbit, filter on | orbit, filter off |\n\
         |---:|---:|---:|---:|---:|\n"
    );
    for n in frames {
        let _ = writeln!(
            out,
            "| {n} | {} | {} | {} | {} |",
            cell(false, true, n),
            cell(false, false, n),
            cell(true, true, n),
            cell(true, false, n)
        );
    }
    if let Some(r) = rows.iter().find(|r| r.frames > 1) {
        let _ = writeln!(
            out,
            "\nA frame of the converging pipeline takes {:.1} ms (median wall clock).",
            r.frame_wall_ms
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(orbit: bool, filter: bool, frames: u32, err: f64) -> FramesRow {
        FramesRow {
            orbit,
            filter,
            frames,
            frame_wall_ms: 10.0,
            total_wall_ms: 10.0 * f64::from(frames),
            err_indirect_whole: err,
        }
    }

    #[test]
    fn the_table_has_a_row_per_frame_count_and_a_column_per_series() {
        let rows = vec![
            row(false, true, 1, 0.3),
            row(false, true, 4, 0.1),
            row(true, false, 4, 0.2),
        ];
        let md = markdown(&rows, 0.5);
        assert!(md.contains("| 1 | 30.0% (10 ms) | - | - | - |"), "{md}");
        assert!(
            md.contains("| 4 | 10.0% (40 ms) | - | - | 20.0% (40 ms) |"),
            "{md}"
        );
        let csv = csv("dev", &rows);
        assert_eq!(csv.lines().count(), 4);
        assert!(
            csv.contains("\"dev\",orbit,off,4,10.000,40.000,0.20000"),
            "{csv}"
        );
    }
}
