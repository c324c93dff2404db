//! The light sweep (`--light-sweep`): how the default frame follows a moving light. Each scene's
//! animated lights play at `--light-time-step` seconds a frame (frame i shows time i * step,
//! as `bounce render --time-step` does) for `--light-frames` frames on one renderer, still
//! camera; after each frame its indirect image is compared with the seed pipeline's whole-map
//! gather of the scene at that frame's time (scenes_reference.rs's reference, rendered per
//! frame). Three series per scene: the temporal gradients (the default, shaders/gradient.wgsl),
//! `temporal.gradients=false`, a light change dropping every history (the global reset), and
//! the gradients with the default's jittered frames and colour history.

use super::frames::FramesSweep;
use super::scenes::SceneRow;
use super::scenes_reference::{References, rgba};
use crate::commands::compare::compare;
use anyhow::{Context as _, Result, bail};
use bounce::session::Session;
use bounce_gpu::Gpu;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One frame of a series.
#[derive(Debug, Clone)]
pub struct LightRow {
    pub scene: String,
    /// `gradients`, `reset` or `jittered`.
    pub mode: &'static str,
    pub size: (u32, u32),
    /// 1-based.
    pub frame: u32,
    /// The scene's time at the frame, seconds.
    pub time: f32,
    pub err_indirect: f64,
    pub mean_ratio: f64,
}

/// What the sweep is run with.
pub struct LightSweep<'a> {
    pub gpu: &'a Gpu,
    pub pipeline: PathBuf,
    pub reference_pipeline: PathBuf,
    pub sets: &'a [String],
    pub scenes: Vec<PathBuf>,
    pub sizes: Vec<(u32, u32)>,
    pub rsm: u32,
    pub frames: u32,
    pub step: f32,
    /// Compare every this many frames (and the first): a reference costs a whole-map gather.
    pub every: u32,
}

/// The series' modes: the name and the sets they add to the sweep's (after the frames axis's,
/// which turn the jitter off: the reference samples the pixels' centres). `jittered` is the
/// default frame as it is shown, jitter and colour history on, its indirect view anti-aliased.
const MODES: [(&str, &[&str]); 3] = [
    ("gradients", &["temporal.gradients=true"]),
    ("reset", &["temporal.gradients=false"]),
    ("jittered", &["temporal.gradients=true", "taa.enabled=true"]),
];

impl LightSweep<'_> {
    pub fn run(&self, progress: impl Fn(&str)) -> Result<Vec<LightRow>> {
        let references = References::new(self.gpu, self.reference_pipeline.clone(), self.sets);
        let mut rows = Vec::new();
        for path in &self.scenes {
            let name = path.file_stem().map_or_else(
                || path.display().to_string(),
                |s| s.to_string_lossy().into(),
            );
            let scene = bounce_scene::Scene::load(path)?;
            if !scene.is_animated() {
                bail!("--light-sweep: {} has no animation", path.display());
            }
            for &size in &self.sizes {
                let mut images = Vec::new();
                for i in 0..self.frames {
                    if !self.measured(i + 1) {
                        images.push(None);
                        continue;
                    }
                    progress(&format!(
                        "light sweep: {name} at {}x{}, reference for frame {}/{}",
                        size.0,
                        size.1,
                        i + 1,
                        self.frames
                    ));
                    let mut placed = scene.clone();
                    placed.place_at(i as f32 * self.step)?;
                    images.push(Some(references.render_scene(placed, size, self.rsm)?.image));
                }
                for (mode, sets) in MODES {
                    progress(&format!(
                        "light sweep: {name} at {}x{}, {mode}",
                        size.0, size.1
                    ));
                    let series = self
                        .series(path, &name, size, (mode, sets), &images)
                        .with_context(|| format!("{}: {mode}", path.display()))?;
                    rows.extend(series);
                }
            }
        }
        Ok(rows)
    }

    fn measured(&self, frame: u32) -> bool {
        frame == 1 || frame.is_multiple_of(self.every.max(1))
    }

    fn series(
        &self,
        path: &Path,
        name: &str,
        size: (u32, u32),
        (mode, extra): (&'static str, &[&str]),
        references: &[Option<image::Rgba32FImage>],
    ) -> Result<Vec<LightRow>> {
        let scene = bounce_scene::Scene::load(path)?;
        let mut session = Session::with_gpu(self.gpu.clone(), &self.pipeline, scene)?;
        let axis = FramesSweep {
            session: &session,
            base: bounce_session::sets::parse_sets(&session.graph, self.sets)?,
            size,
            rsm: self.rsm,
            frames: vec![self.frames],
            orbit_step: 0.0,
            ref_pixels: 0,
            visibility: false,
        };
        let mut request = axis.request(true, false)?;
        request.keep_all = false;
        let decls = &session.graph.loaded.pipeline.parameters;
        for set in extra {
            request
                .params
                .set_assignment(decls, set)
                .with_context(|| format!("the light sweep's {mode}: {set}"))?;
        }
        let renderer = session.renderer(&request)?;
        let view = session.graph.resources[renderer.plan().view_resource]
            .name
            .clone();
        let mut rows = Vec::new();
        for (i, reference) in references.iter().enumerate() {
            let time = i as f32 * self.step;
            session.scene.place_at(time)?;
            renderer.set_transforms(&session.scene.object_transforms())?;
            let inputs = session.frame_inputs(&request)?;
            renderer.render(&session.gpu, &inputs)?;
            let Some(reference) = reference else {
                continue;
            };
            let image = rgba(renderer.read(&session.gpu, &view)?)?;
            let c = compare(&image, reference)?;
            rows.push(LightRow {
                scene: name.to_owned(),
                mode,
                size,
                frame: i as u32 + 1,
                time,
                err_indirect: c.relative_rmse,
                mean_ratio: c.mean_ratio,
            });
        }
        Ok(rows)
    }
}

pub fn csv(device: &str, rows: &[LightRow]) -> String {
    let mut out = format!(
        "# device: {device}\nscene,mode,width,height,frame,time_s,err_indirect,mean_ratio\n"
    );
    for r in rows {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{:.6},{:.6},{:.6}",
            r.scene, r.mode, r.size.0, r.size.1, r.frame, r.time, r.err_indirect, r.mean_ratio
        );
    }
    out
}

/// The Markdown section: per scene and size, each frame's error in both modes, and what the
/// issue asks (every frame from the 4th within 8%).
pub fn markdown(rows: &[LightRow], step: f32, plot: &str) -> String {
    let mut text = format!(
        "\n## Light sweep\n\nThe scenes' lights animated at {step} s a frame, one renderer, still \
         camera; each frame's indirect light against the whole-map gather at that frame's time. \
         `gradients`: the temporal gradients (default), centre-sampled frames as the \
         reference's; `reset`: `temporal.gradients=false`, every history dropped when a light \
         changes; `jittered`: the gradients with the default's jitter and colour history \
         (`taa.enabled=true`, the anti-aliased indirect view).\n\n"
    );
    let mut keys: Vec<(&str, (u32, u32))> = Vec::new();
    for r in rows {
        if !keys.contains(&(r.scene.as_str(), r.size)) {
            keys.push((r.scene.as_str(), r.size));
        }
    }
    for (scene, size) in keys {
        let _ = writeln!(
            text,
            "### {scene} at {}x{}\n\n| frame | time (s) | gradients | mean ratio | reset | mean ratio | jittered |\n|---:|---:|---:|---:|---:|---:|---:|",
            size.0, size.1
        );
        let of = |mode: &str| -> Vec<&LightRow> {
            rows.iter()
                .filter(|r| r.scene == scene && r.size == size && r.mode == mode)
                .collect()
        };
        let (g, z, j) = (of("gradients"), of("reset"), of("jittered"));
        for (i, (a, b)) in g.iter().zip(&z).enumerate() {
            let jittered = j.get(i).map_or("-".to_owned(), |r| {
                format!("{:.1}%", 100.0 * r.err_indirect)
            });
            let _ = writeln!(
                text,
                "| {} | {:.3} | {:.1}% | {:.3} | {:.1}% | {:.3} | {jittered} |",
                a.frame,
                a.time,
                100.0 * a.err_indirect,
                a.mean_ratio,
                100.0 * b.err_indirect,
                b.mean_ratio
            );
        }
        let worst = |v: &[&LightRow]| {
            v.iter()
                .filter(|r| r.frame >= 4)
                .map(|r| r.err_indirect)
                .fold(0.0, f64::max)
        };
        let _ = writeln!(
            text,
            "\nWorst from the 4th frame on: gradients {:.1}%, reset {:.1}%, jittered {:.1}%.\n",
            100.0 * worst(&g),
            100.0 * worst(&z),
            100.0 * worst(&j)
        );
    }
    let _ = writeln!(
        text,
        "![indirect error per frame of the light sweep]({plot})"
    );
    text
}

/// The rows as the scenes plot draws them: one line per scene, mode and size.
pub fn plot_rows(rows: &[LightRow]) -> Vec<SceneRow> {
    rows.iter()
        .map(|r| SceneRow {
            scene: format!("{} {}", r.scene, r.mode),
            denoiser: String::new(),
            size: r.size,
            rsm: 0,
            frames: r.frame,
            frame_gpu_ms: f64::NAN,
            frame_wall_ms: f64::NAN,
            total_wall_ms: f64::NAN,
            err_indirect: r.err_indirect,
            mean_ratio: r.mean_ratio,
            ref_mean: f64::NAN,
        })
        .collect()
}
