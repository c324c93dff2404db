//! The sweep's frames axis: what accumulating frames buys. The converging pipeline
//! (pipelines/converge.ron) renders successive frames of one view, still or orbiting, with its
//! edge-aware filter on and off; after 1, 2, 4, ... frames its indirect image is compared with
//! the whole-map CPU reference at that frame's camera (the same pixels, maps and estimator as
//! the single-frame points' "vs whole"), beside the time per frame and the time accumulated.
//! With `visibility`, still series with `rsm.occlusion` on join them, and every still series is
//! also compared with the whole map with exact visibility (bounce-reference, the scene's
//! triangles in a BVH).

use super::config::{FRAMES, light_map};
use super::reference;
use anyhow::{Context as _, Result, bail};
use bounce::session::{FrameRequest, Session};
use bounce_gpu::ImageF32;
use bounce_graph::ParamValues;
use bounce_reference::{
    Bvh, GBuffer, GatherParams, Image4, LightSpace, Rsm, Sampler, indexed_triangles,
};
use glam::Vec3;
use std::fmt::Write as _;

/// One measurement of the frames axis.
#[derive(Debug, Clone, PartialEq)]
pub struct FramesRow {
    pub orbit: bool,
    pub filter: bool,
    /// `rsm.occlusion` (set only by a sweep with `visibility`).
    pub occlusion: bool,
    /// Frames accumulated.
    pub frames: u32,
    /// Median wall clock of a frame after the first, submit to completion.
    pub frame_wall_ms: f64,
    /// Wall clock of all the frames so far.
    pub total_wall_ms: f64,
    /// Relative RMSE of the indirect image against the whole-map reference.
    pub err_indirect_whole: f64,
    /// ... and against the whole map with exact visibility (still series of a sweep with
    /// `visibility`).
    pub err_indirect_visible: Option<f64>,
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
    /// Adds the `rsm.occlusion` series and the exact-visibility reference.
    pub visibility: bool,
}

/// The still reference: its pixels, the whole map, and the whole map with visibility.
type StillReference = (Vec<usize>, Vec<[f64; 3]>, Option<Vec<[f64; 3]>>);

fn image4(image: ImageF32) -> Image4 {
    Image4 {
        width: image.width,
        height: image.height,
        data: image.data,
    }
}

impl FramesSweep<'_> {
    /// The references' estimator: every texel of the map, with the sweep's strength and clamp.
    pub(super) fn whole_params(&self) -> GatherParams {
        GatherParams {
            sampler: Sampler::Whole,
            vpl_count: 0,
            radius_texels: 0.0,
            strength: self.base.float(FRAMES.reference.strength).unwrap_or(1.0) as f32,
            clamp_k: self.base.float(FRAMES.reference.clamp).unwrap_or(1.0) as f32,
        }
    }

    pub(super) fn request(&self, filter: bool, occlusion: bool) -> Result<FrameRequest> {
        let decls = &self.session.graph.loaded.pipeline.parameters;
        let mut params = self.base.clone();
        let last = self.frames.iter().copied().max().unwrap_or(1);
        let mut sets = vec![
            format!("{}={}", FRAMES.reference.map_size, self.rsm),
            format!("{}={filter}", FRAMES.filter),
            // The cap is at least the longest accumulation: every frame counts 1/n.
            format!("{}={}", FRAMES.max_history, last.max(1)),
        ];
        if self.visibility {
            sets.push(format!("{}={occlusion}", FRAMES.occlusion));
        }
        if decls.contains_key(FRAMES.jitter) {
            sets.push(format!("{}=false", FRAMES.jitter));
        }
        for s in sets {
            params
                .set_assignment(decls, &s)
                .with_context(|| format!("the frames axis: {s}"))?;
        }
        Ok(FrameRequest {
            view: Some(FRAMES.indirect_view.to_owned()),
            size: self.size,
            params,
            keep_all: true,
        })
    }

    /// The four series (still and orbiting, filter on and off), each frame count of `frames`,
    /// and with `visibility` the two still ones with `rsm.occlusion` on.
    pub fn run(&self, progress: impl Fn(&str)) -> Result<Vec<FramesRow>> {
        let mut rows = Vec::new();
        let mut still_reference = None;
        let mut series = Vec::new();
        for orbit in [false, true] {
            for filter in [true, false] {
                series.push((orbit, filter, false));
            }
        }
        if self.visibility {
            series.extend([(false, true, true), (false, false, true)]);
        }
        for (orbit, filter, occlusion) in series {
            progress(&format!(
                "frames: {}, filter {}{}",
                if orbit { "orbit" } else { "still" },
                if filter { "on" } else { "off" },
                if occlusion { ", occlusion on" } else { "" }
            ));
            rows.extend(self.series(orbit, filter, occlusion, &mut still_reference)?);
        }
        Ok(rows)
    }

    /// The scene's triangles, for the exact-visibility reference.
    pub(super) fn occluders(&self) -> Result<Bvh> {
        let mesh = &self.session.scene.mesh;
        let positions: Vec<Vec3> = mesh
            .positions
            .iter()
            .map(|&p| Vec3::from_array(p))
            .collect();
        Ok(Bvh::build(&indexed_triangles(&positions, &mesh.indices)?))
    }

    /// The reference pixels and the whole map's radiance at them (with exact visibility too,
    /// for a still series of a sweep with `visibility`; each orbit frame would need its own).
    fn reference(
        &self,
        gbuffer: &GBuffer,
        rsm: &Rsm,
        space: &LightSpace,
        orbit: bool,
    ) -> Result<StillReference> {
        let pixels = reference::choose_pixels(&gbuffer.position, self.ref_pixels);
        let params = self.whole_params();
        let radiance = |occluders: Option<&Bvh>| {
            reference::radiance_at(gbuffer, rsm, space, &params, &pixels, occluders)
        };
        let whole = radiance(None)?;
        let visible = match (self.visibility, orbit) {
            (true, false) => Some(radiance(Some(&self.occluders()?))?),
            _ => None,
        };
        Ok((pixels, whole, visible))
    }

    // Whole: one series' frames in order, each rendered, then compared at the counts asked for.
    fn series(
        &self,
        orbit: bool,
        filter: bool,
        occlusion: bool,
        still_reference: &mut Option<StillReference>,
    ) -> Result<Vec<FramesRow>> {
        let s = self.session;
        let request = self.request(filter, occlusion)?;
        let renderer = s.renderer(&request)?;
        let last = self.frames.iter().copied().max().unwrap_or(0);
        let Some(light) = renderer.graph().lights.first().map(|l| l.name.clone()) else {
            bail!("the scene has no light: nothing to gather");
        };
        let read = |name: &str| -> Result<Image4> { Ok(image4(renderer.read(&s.gpu, name)?)) };
        let mut walls = Vec::new();
        let mut maps: Option<(Rsm, LightSpace)> = None;
        // A still camera's reference is the same at every count and in every still series.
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
                let [flux, normal, position] =
                    FRAMES.reference.light_maps.map(|m| light_map(m, &light));
                maps = Some((
                    Rsm {
                        flux: read(&flux)?,
                        normal: read(&normal)?,
                        position: read(&position)?,
                    },
                    LightSpace {
                        view_projection: l.view_proj,
                        texel_area: l.texel_area(res),
                        texel_flux: l.texel_scale(res),
                    },
                ));
            }
            let Some((rsm, space)) = &maps else { continue };
            let [albedo, normal, position] = FRAMES.reference.gbuffer;
            let gbuffer = GBuffer {
                albedo: read(albedo)?,
                normal: read(normal)?,
                position: read(position)?,
            };
            let (pixels, whole, visible) = match (&*still_reference, orbit) {
                (Some(r), false) => r.clone(),
                _ => {
                    let r = self.reference(&gbuffer, rsm, space, orbit)?;
                    if !orbit {
                        *still_reference = Some(r.clone());
                    }
                    r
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
            let err_visible = visible.as_ref().map(|v| {
                reference::relative_rmse(pixels.len(), at, |k, c| v[k][c], |k, c| v[k][c])
            });
            rows.push(FramesRow {
                orbit,
                filter,
                occlusion,
                frames: i + 1,
                frame_wall_ms: warm_median(&walls),
                total_wall_ms: walls.iter().sum(),
                err_indirect_whole: err,
                err_indirect_visible: err_visible,
            });
        }
        Ok(rows)
    }
}

/// The median wall clock of the frames after the first (of all of them when there is one).
pub(super) fn warm_median(walls: &[f64]) -> f64 {
    let mut warm: Vec<f64> = walls.iter().skip(1).copied().collect();
    if warm.is_empty() {
        warm = walls.to_vec();
    }
    warm.sort_by(f64::total_cmp);
    warm[warm.len() / 2]
}

/// The frames axis as CSV.
pub fn csv(device: &str, rows: &[FramesRow]) -> String {
    let mut out = String::from(
        "device,motion,filter,frames,frame_wall_ms,total_wall_ms,err_indirect_whole,occlusion,err_indirect_visible\n",
    );
    for r in rows {
        let _ = writeln!(
            out,
            "\"{}\",{},{},{},{:.3},{:.3},{:.5},{},{}",
            device.replace('"', "'"),
            if r.orbit { "orbit" } else { "still" },
            if r.filter { "on" } else { "off" },
            r.frames,
            r.frame_wall_ms,
            r.total_wall_ms,
            r.err_indirect_whole,
            if r.occlusion { "on" } else { "off" },
            r.err_indirect_visible
                .map_or(String::new(), |e| format!("{e:.5}"))
        );
    }
    out
}

/// The frame counts of a table's rows, in order, each once.
pub(super) fn frame_counts(counts: impl Iterator<Item = u32>) -> Vec<u32> {
    let mut frames: Vec<u32> = counts.collect();
    frames.sort_unstable();
    frames.dedup();
    frames
}

/// A table cell: the error, and in brackets the wall clock of the frames so far.
pub(super) fn error_cell(err: f64, total_wall_ms: f64) -> String {
    format!("{:.1}% ({total_wall_ms:.0} ms)", 100.0 * err)
}

/// The frames axis as a Markdown table: one row per frame count, a column per series.
pub fn markdown(rows: &[FramesRow], orbit_step: f32) -> String {
    let frames = frame_counts(rows.iter().map(|r| r.frames));
    let cell = |orbit: bool, filter: bool, n: u32| {
        rows.iter()
            .find(|r| r.orbit == orbit && r.filter == filter && !r.occlusion && r.frames == n)
            .map_or("-".to_owned(), |r| {
                error_cell(r.err_indirect_whole, r.total_wall_ms)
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
    for &n in &frames {
        let _ = writeln!(
            out,
            "| {n} | {} | {} | {} | {} |",
            cell(false, true, n),
            cell(false, false, n),
            cell(true, true, n),
            cell(true, false, n)
        );
    }
    if rows.iter().any(|r| r.occlusion) {
        out.push_str(&visibility_table(rows, &frames));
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

/// The still series against the whole map with exact visibility, `rsm.occlusion` off and on.
fn visibility_table(rows: &[FramesRow], frames: &[u32]) -> String {
    let cell = |filter: bool, occlusion: bool, n: u32| {
        rows.iter()
            .find(|r| !r.orbit && r.filter == filter && r.occlusion == occlusion && r.frames == n)
            .and_then(|r| {
                r.err_indirect_visible
                    .map(|e| error_cell(e, r.total_wall_ms))
            })
            .unwrap_or_else(|| "-".to_owned())
    };
    let mut out = String::from(
        "\nStill, against the whole map with exact visibility (every VPL-receiver segment \
         tested against the scene's triangles), `rsm.occlusion` off (the seed's gather) and on \
         (one shadow ray per grid pixel and frame):\n\n\
         | frames | filter on, occlusion off | filter on, occlusion on | filter off, occlusion off | filter off, occlusion on |\n\
         |---:|---:|---:|---:|---:|\n",
    );
    for &n in frames {
        let _ = writeln!(
            out,
            "| {n} | {} | {} | {} | {} |",
            cell(true, false, n),
            cell(true, true, n),
            cell(false, false, n),
            cell(false, true, n)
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
            occlusion: false,
            frames,
            frame_wall_ms: 10.0,
            total_wall_ms: 10.0 * f64::from(frames),
            err_indirect_whole: err,
            err_indirect_visible: None,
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
            csv.contains("\"dev\",orbit,off,4,10.000,40.000,0.20000,off,\n"),
            "{csv}"
        );
        assert!(!md.contains("exact visibility"), "{md}");
    }

    #[test]
    fn occlusion_series_get_a_table_against_exact_visibility() {
        let mut off = row(false, true, 4, 0.1);
        off.err_indirect_visible = Some(0.2);
        let mut on = row(false, true, 4, 0.15);
        on.occlusion = true;
        on.err_indirect_visible = Some(0.03);
        let rows = vec![off, on];
        let md = markdown(&rows, 0.5);
        // The main table keeps the seed's gather; the second one both, against exact visibility.
        assert!(md.contains("| 4 | 10.0% (40 ms) | - | - | - |"), "{md}");
        assert!(
            md.contains("| 4 | 20.0% (40 ms) | 3.0% (40 ms) | - | - |"),
            "{md}"
        );
        let csv = csv("dev", &rows);
        assert!(csv.contains(",on,0.03000\n"), "{csv}");
    }
}
