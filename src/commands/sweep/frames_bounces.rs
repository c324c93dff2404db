//! The frames axis's bounces (`--frames-bounces`): the converging pipeline's still series with
//! its filter on, with `rsm.bounces` 1, 2 and 3, against the exact references of that many
//! bounces: bounce-reference's iteration (`next_bounce`, every texel of the map gathering every
//! other) on the first series' maps, summed into the map the final gather reads, then the whole
//! map at the sweep's reference pixels. With `visibility` the series run with `rsm.occlusion`
//! and every reference gather (the bounces' and the final one) tests each segment against the
//! scene's triangles.

use super::config::{FRAMES, light_map};
use super::frames::{FramesSweep, error_cell, frame_counts};
use super::reference;
use anyhow::{Result, bail};
use bounce_reference::{DirectLight, GBuffer, Image4, LightSpace, Rsm};
use std::fmt::Write as _;

/// One measurement of the bounces series.
#[derive(Debug, Clone, PartialEq)]
pub struct BouncesRow {
    pub bounces: u32,
    pub frames: u32,
    pub total_wall_ms: f64,
    /// Relative RMSE against the whole map with as many exact bounces.
    pub err_indirect_exact: f64,
}

impl FramesSweep<'_> {
    /// The three series, each frame count of `frames`.
    pub fn bounces(&self, progress: impl Fn(&str)) -> Result<Vec<BouncesRow>> {
        let s = self.session;
        // Per bounce count: the reference radiance at the pixels (from the first series' maps).
        let mut references: Option<BounceReferences> = None;
        let mut rows = Vec::new();
        let last = self.frames.iter().copied().max().unwrap_or(0);
        for bounces in 1..=3u32 {
            progress(&format!("frames: still, filter on, {bounces} bounce(s)"));
            let mut request = self.request(true, self.visibility)?;
            request.params.set_assignment(
                &s.graph.loaded.pipeline.parameters,
                &format!("{}={bounces}", FRAMES.bounces),
            )?;
            let renderer = s.renderer(&request)?;
            let inputs = s.frame_inputs(&request)?;
            let read = |name: &str| -> Result<Image4> {
                let i = renderer.read(&s.gpu, name)?;
                Ok(Image4 {
                    width: i.width,
                    height: i.height,
                    data: i.data,
                })
            };
            let mut wall = 0.0;
            for i in 0..last {
                wall += renderer.render_full(&s.gpu, &inputs)?.wall_ms;
                if references.is_none() {
                    references = Some(self.bounce_references(&inputs, &read)?);
                }
                if !self.frames.contains(&(i + 1)) {
                    continue;
                }
                let Some((pixels, exact)) = &references else {
                    continue;
                };
                let view = renderer.plan().view_resource;
                let indirect = read(&renderer.graph().resources[view].name)?;
                let exact = &exact[bounces as usize - 1];
                let at = |k: usize, c: usize| {
                    indirect
                        .data
                        .get(pixels[k])
                        .map_or(f64::NAN, |p| f64::from(p[c]))
                };
                rows.push(BouncesRow {
                    bounces,
                    frames: i + 1,
                    total_wall_ms: wall,
                    err_indirect_exact: reference::relative_rmse(
                        pixels.len(),
                        at,
                        |k, c| exact[k][c],
                        |k, c| exact[k][c],
                    ),
                });
            }
        }
        Ok(rows)
    }

    /// The reference pixels and, for 1, 2 and 3 bounces, the exact radiance at them: the first
    /// light's maps as this frame left them, iterated by `next_bounce` and gathered whole.
    fn bounce_references(
        &self,
        inputs: &bounce_gpu::FrameInputs,
        read: &dyn Fn(&str) -> Result<Image4>,
    ) -> Result<BounceReferences> {
        let params = self.whole_params();
        let (Some(light), Some(scene_light)) =
            (inputs.lights.first(), self.session.scene.lights.first())
        else {
            bail!("the scene has no light: nothing to gather");
        };
        if light.intensity() != glam::Vec3::ZERO {
            bail!("--frames-bounces: the reference covers a directional first light");
        }
        let [flux, normal, position] = FRAMES
            .reference
            .light_maps
            .map(|m| light_map(m, scene_light.name()));
        let rsm = Rsm {
            flux: read(&flux)?,
            normal: read(&normal)?,
            position: read(&position)?,
        };
        let res = (self.rsm, self.rsm);
        let space = LightSpace {
            view_projection: light.view_proj,
            texel_area: light.texel_area(res),
            texel_flux: light.texel_scale(res),
        };
        let direct = DirectLight::Directional {
            irradiance: light.irradiance(),
            to_light: light.direction_to_light,
        };
        let [albedo, normal, position] = FRAMES.reference.gbuffer;
        let gbuffer = GBuffer {
            albedo: read(albedo)?,
            normal: read(normal)?,
            position: read(position)?,
        };
        let pixels = reference::choose_pixels(&gbuffer.position, self.ref_pixels);
        let occluders = if self.visibility {
            Some(self.occluders()?)
        } else {
            None
        };
        let mut references = Vec::new();
        let mut total = rsm.clone();
        let mut previous = rsm.clone();
        for k in 1..=3 {
            if k > 1 {
                let next = bounce_reference::next_bounce(
                    &rsm,
                    &previous,
                    &space,
                    &params,
                    occluders.as_ref(),
                    |x, n| direct.at(x, n),
                )?;
                total.flux.add_rgb(&next);
                previous.flux = next;
            }
            references.push(reference::radiance_at(
                &gbuffer,
                &total,
                &space,
                &params,
                &pixels,
                occluders.as_ref(),
            )?);
        }
        Ok((pixels, references))
    }
}

/// The reference pixels, and per bounce count the exact radiance at each.
type BounceReferences = (Vec<usize>, Vec<Vec<[f64; 3]>>);

/// The bounces series as CSV.
pub fn csv(device: &str, rows: &[BouncesRow]) -> String {
    let mut out = String::from("device,bounces,frames,total_wall_ms,err_indirect_exact\n");
    for r in rows {
        let _ = writeln!(
            out,
            "\"{}\",{},{},{:.3},{:.5}",
            device.replace('"', "'"),
            r.bounces,
            r.frames,
            r.total_wall_ms,
            r.err_indirect_exact
        );
    }
    out
}

/// The bounces series as a Markdown table: a row per frame count, a column per bounce count.
pub fn markdown(rows: &[BouncesRow], visibility: bool) -> String {
    let frames = frame_counts(rows.iter().map(|r| r.frames));
    let mut out = format!(
        "\nStill, filter on{}, against the whole map with as many exact bounces (bounce-reference's \
         iteration, every texel of the map gathering every other{}):\n\n\
         | frames | 1 bounce | 2 bounces | 3 bounces |\n|---:|---:|---:|---:|\n",
        if visibility {
            ", `rsm.occlusion` on"
        } else {
            ""
        },
        if visibility {
            ", every segment tested against the scene's triangles"
        } else {
            ""
        }
    );
    for n in frames {
        let cell = |b: u32| {
            rows.iter()
                .find(|r| r.bounces == b && r.frames == n)
                .map_or("-".to_owned(), |r| {
                    error_cell(r.err_indirect_exact, r.total_wall_ms)
                })
        };
        let _ = writeln!(out, "| {n} | {} | {} | {} |", cell(1), cell(2), cell(3));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_row_per_frame_count_and_a_column_per_bounce_count() {
        let row = |bounces, frames, err| BouncesRow {
            bounces,
            frames,
            total_wall_ms: 10.0 * f64::from(frames),
            err_indirect_exact: err,
        };
        let rows = [row(1, 4, 0.2), row(3, 4, 0.05)];
        let md = markdown(&rows, false);
        assert!(
            md.contains("| 4 | 20.0% (40 ms) | - | 5.0% (40 ms) |"),
            "{md}"
        );
        assert!(csv("dev", &rows).contains("\"dev\",3,4,40.000,0.05000\n"));
    }
}
