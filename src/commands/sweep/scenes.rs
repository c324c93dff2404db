//! The frames axis per scene (`--scenes`): how fast the converging pipeline converges on each
//! scene, not only the one it was tuned on. For every scene and output size, the still series
//! with the filter on (the default frame, as `bounce render --frames N` shows it) renders
//! successive frames, every step of each measured; after each listed count its indirect image is
//! compared, over every geometry pixel as `bounce compare` does, with the seed pipeline's
//! whole-map gather of the same scene at the same size and RSM size (scenes_reference.rs).

use super::config::FRAMES;
use super::frames::{FramesSweep, warm_median};
use super::scenes_reference::{Reference, References, rgba};
use crate::commands::compare::compare;
use anyhow::{Context as _, Result, bail};
use bounce::session::Session;
use bounce_gpu::Gpu;
use bounce_scene::Light;
use std::path::{Path, PathBuf};

/// One measurement: a scene at a size after `frames` frames.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneRow {
    /// The scene file's stem.
    pub scene: String,
    /// The denoiser of `--denoisers` (`atrous`, `oidn`, `both`, `neither`), empty without.
    pub denoiser: String,
    pub size: (u32, u32),
    pub rsm: u32,
    pub frames: u32,
    /// Median over the frames so far after the first of the sum of the frame's step times
    /// (timestamps where this device's measure its passes, else each step alone by the wall
    /// clock); NaN where a step went unmeasured.
    pub frame_gpu_ms: f64,
    /// Median wall clock of those frames, submit to completion.
    pub frame_wall_ms: f64,
    /// Wall clock of all the frames so far.
    pub total_wall_ms: f64,
    /// Relative RMSE of the indirect light against the whole-map gather.
    pub err_indirect: f64,
    /// Mean of the indirect light over the reference's mean.
    pub mean_ratio: f64,
    /// The reference's mean over its geometry pixels (never zero: such a scene is skipped).
    pub ref_mean: f64,
}

/// What the axis measured, and the scenes it left out with the reason.
#[derive(Debug, Default)]
pub struct ScenesResults {
    pub rows: Vec<SceneRow>,
    pub skipped: Vec<(String, String)>,
    /// Wall clock of every reference render, ms.
    pub reference_ms: f64,
}

/// What the axis is run with.
pub struct ScenesSweep<'a> {
    pub gpu: &'a Gpu,
    /// The pipeline under test (`--frames-pipeline`) and the reference's (`--reference-pipeline`).
    pub pipeline: PathBuf,
    pub reference_pipeline: PathBuf,
    pub sets: &'a [String],
    pub scenes: Vec<PathBuf>,
    pub sizes: Vec<(u32, u32)>,
    pub rsm: u32,
    pub frames: Vec<u32>,
    /// `--denoisers`: each scene's series once per denoiser; empty: once, as the pipeline is.
    pub denoisers: Vec<Denoiser>,
}

/// A denoiser of converge_oidn.ron's (`--denoisers`): which of the à-trous passes
/// (`denoise.enabled`) and Open Image Denoise (`oidn.enabled`) run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Denoiser {
    Atrous,
    Oidn,
    Both,
    Neither,
}

impl Denoiser {
    pub fn name(self) -> &'static str {
        match self {
            Denoiser::Atrous => "atrous",
            Denoiser::Oidn => "oidn",
            Denoiser::Both => "both",
            Denoiser::Neither => "neither",
        }
    }

    /// (the à-trous passes, OIDN).
    fn switches(self) -> (bool, bool) {
        match self {
            Denoiser::Atrous => (true, false),
            Denoiser::Oidn => (false, true),
            Denoiser::Both => (true, true),
            Denoiser::Neither => (false, false),
        }
    }
}

/// The comma-separated denoisers of `--denoisers`.
pub fn parse_denoisers(list: &str) -> Result<Vec<Denoiser>> {
    let all = [
        Denoiser::Atrous,
        Denoiser::Oidn,
        Denoiser::Both,
        Denoiser::Neither,
    ];
    list.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            all.into_iter().find(|d| d.name() == s).with_context(|| {
                format!("--denoisers: `{s}` is none of atrous, oidn, both, neither")
            })
        })
        .collect()
}

/// The parameter that turns Open Image Denoise on (pipelines/converge_oidn.ron).
const OIDN: &str = "oidn.enabled";

/// The shipped scenes (`shipped`: every assets/scenes/*.ron, sorted) or the comma-separated
/// files of `list`.
pub fn parse_scenes(list: &str) -> Result<Vec<PathBuf>> {
    if list.trim() == "shipped" {
        let dir = crate::load::existing(Path::new("assets/scenes"));
        let mut scenes: Vec<PathBuf> = std::fs::read_dir(&dir)
            .with_context(|| format!("{}: cannot list the shipped scenes", dir.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "ron"))
            .collect();
        scenes.sort();
        return Ok(scenes);
    }
    let scenes: Vec<PathBuf> = list
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| crate::load::existing(Path::new(s)))
        .collect();
    if scenes.is_empty() {
        bail!("--scenes: expected `shipped` or scene files, comma-separated");
    }
    if let Some(missing) = scenes.iter().find(|p| !p.is_file()) {
        bail!("--scenes: {}: no such scene file", missing.display());
    }
    Ok(scenes)
}

/// Under this fraction of [`light_scale`], a whole-map gather is float noise rather than light:
/// three orders of magnitude above the closed box's (whose sun cannot enter: 7e-10 at 320x180
/// with a 256² map, 2e-14 at 64x36 with 32²) and below the dimmest shipped scene's
/// (skylight_interior, 8e-4; the open box 1.4e-2).
const BLACK: f64 = 1e-6;

/// The irradiance the scene's lights with indirect light deliver, in its radiance's units: a
/// directional light's irradiance, a spot's or a point light's intensity over the square of the
/// scene's diagonal (the brightest channel of the brightest light). Relative to it the threshold
/// of black does not depend on the scene's units or scale.
fn light_scale(scene: &bounce_scene::Scene) -> f64 {
    let diagonal = scene
        .bounds
        .map_or(1.0, |b| f64::from(b.diagonal()).max(1e-30));
    scene
        .lights
        .iter()
        .filter(|l| l.indirect())
        .map(|l| match l {
            Light::Directional(d) => f64::from(d.irradiance.max_element()),
            Light::Spot(s) => f64::from(s.intensity.max_element()) / (diagonal * diagonal),
            Light::Point(p) => f64::from(p.intensity.max_element()) / (diagonal * diagonal),
        })
        .fold(0.0, f64::max)
}

/// A scene's name in the tables: its file's stem.
fn scene_name(path: &Path) -> String {
    path.file_stem().map_or_else(
        || path.display().to_string(),
        |s| s.to_string_lossy().into(),
    )
}

impl ScenesSweep<'_> {
    /// Every scene at every size; a scene without indirect light (no light with it, or a black
    /// whole-map gather: its light reaches nothing the camera sees by a bounce) is skipped.
    pub fn run(&self, progress: impl Fn(&str)) -> Result<ScenesResults> {
        let mut references = References::new(self.gpu, self.reference_pipeline.clone(), self.sets);
        let mut results = ScenesResults::default();
        for path in &self.scenes {
            let name = scene_name(path);
            let scene = bounce_scene::Scene::load(path)?;
            if !scene.light_instances().iter().any(|l| l.indirect) {
                results
                    .skipped
                    .push((name, "no light with indirect light".to_owned()));
                continue;
            }
            let scale = light_scale(&scene);
            let session = Session::with_gpu(self.gpu.clone(), &self.pipeline, scene)?;
            FRAMES.check(&self.pipeline, &session.graph, false, false)?;
            for &size in &self.sizes {
                progress(&format!(
                    "scenes: {name} at {}x{}, the whole-map reference",
                    size.0, size.1
                ));
                let reference = references.get(path, size, self.rsm)?;
                results.reference_ms += reference.wall_ms;
                // A NaN mean is no reference either.
                let lit = reference.mean.partial_cmp(&(BLACK * scale));
                if lit != Some(std::cmp::Ordering::Greater) {
                    results.skipped.push((
                        format!("{name} at {}x{}", size.0, size.1),
                        format!(
                            "the whole-map gather is black ({:.1e} of the light's irradiance): \
                             no indirect light to compare",
                            reference.mean / scale
                        ),
                    ));
                    continue;
                }
                let denoisers: Vec<Option<Denoiser>> = match self.denoisers.is_empty() {
                    true => vec![None],
                    false => self.denoisers.iter().copied().map(Some).collect(),
                };
                for denoiser in denoisers {
                    let with = denoiser.map_or(String::new(), |d| format!(", {}", d.name()));
                    progress(&format!("scenes: {name} at {}x{}{with}", size.0, size.1));
                    let rows = self
                        .series(&session, &name, size, reference, denoiser)
                        .with_context(|| format!("{}", path.display()))?;
                    results.rows.extend(rows);
                }
            }
        }
        Ok(results)
    }

    /// One scene's still series at `size`, filter on (or as `denoiser` says), measured at the
    /// listed frame counts.
    fn series(
        &self,
        session: &Session,
        name: &str,
        size: (u32, u32),
        reference: &Reference,
        denoiser: Option<Denoiser>,
    ) -> Result<Vec<SceneRow>> {
        let axis = FramesSweep {
            session,
            base: bounce_session::sets::parse_sets(&session.graph, self.sets)?,
            size,
            rsm: self.rsm,
            frames: self.frames.clone(),
            orbit_step: 0.0,
            ref_pixels: 0,
            visibility: false,
        };
        let (atrous, oidn) = denoiser.map_or((true, false), Denoiser::switches);
        let mut request = axis.request(atrous, false)?;
        if let Some(d) = denoiser {
            let decls = &session.graph.loaded.pipeline.parameters;
            request
                .params
                .set_assignment(decls, &format!("{OIDN}={oidn}"))
                .with_context(|| {
                    format!(
                        "--denoisers {}: the pipeline needs `{OIDN}` (--frames-pipeline \
                         pipelines/converge_oidn.ron)",
                        d.name()
                    )
                })?;
        }
        // Only the view is read: the frame pools its textures as `bounce render`'s does.
        request.keep_all = false;
        let renderer = session.renderer(&request)?;
        let mut inputs = session.frame_inputs(&request)?;
        let view = session.graph.resources[renderer.plan().view_resource]
            .name
            .clone();
        let last = self.frames.iter().copied().max().unwrap_or(0);
        let (mut walls, mut gpus, mut rows) = (Vec::new(), Vec::new(), Vec::new());
        for i in 0..last {
            // Every step runs and is measured: the frame's whole cost, whatever the history
            // decided.
            renderer.invalidate();
            // A measured frame is shown as `bounce render --frames N` shows its last: the view
            // settles there, so a denoiser that waits for that (OIDN's `once_settled`) runs.
            inputs.last = self.frames.contains(&(i + 1));
            let report = renderer.render_measured(&session.gpu, &inputs)?;
            walls.push(report.wall_ms);
            gpus.push(report.times.and_then(|t| t.total()).unwrap_or(f64::NAN));
            if !self.frames.contains(&(i + 1)) {
                continue;
            }
            let image = rgba(renderer.read(&session.gpu, &view)?)?;
            let c = compare(&image, &reference.image)?;
            rows.push(SceneRow {
                scene: name.to_owned(),
                denoiser: denoiser.map_or(String::new(), |d| d.name().to_owned()),
                size,
                rsm: self.rsm,
                frames: i + 1,
                frame_gpu_ms: warm_median(&gpus),
                frame_wall_ms: warm_median(&walls),
                total_wall_ms: walls.iter().sum(),
                err_indirect: c.relative_rmse,
                mean_ratio: c.mean_ratio,
                ref_mean: reference.mean,
            });
        }
        Ok(rows)
    }
}

/// The frames axis per scene (`--scenes`), at every output size.
pub(super) fn run_axis(
    session: &Session,
    args: &super::SweepArgs,
    scenes: Vec<PathBuf>,
    axes: &super::grid::Axes,
    ref_rsm: u32,
    frame_counts: Vec<u32>,
) -> Result<ScenesResults> {
    let axis = ScenesSweep {
        gpu: &session.gpu,
        pipeline: crate::load::existing(&args.frames_pipeline),
        reference_pipeline: crate::load::existing(&args.reference_pipeline),
        sets: &args.sets,
        scenes,
        sizes: axes.size.clone(),
        rsm: ref_rsm,
        frames: frame_counts,
        denoisers: match &args.denoisers {
            Some(list) => parse_denoisers(list)?,
            None => Vec::new(),
        },
    };
    let results = axis.run(|what| eprintln!("{what}"))?;
    for r in &results.rows {
        eprintln!(
            "{:<28} {:<7} {}x{} {:>3} frames  GPU {:>8.2} ms/frame  total {:>9.1} ms  error vs whole {:>6.2}%  mean ratio {:.3}",
            r.scene,
            r.denoiser,
            r.size.0,
            r.size.1,
            r.frames,
            r.frame_gpu_ms,
            r.total_wall_ms,
            100.0 * r.err_indirect,
            r.mean_ratio
        );
    }
    for (scene, why) in &results.skipped {
        eprintln!("{scene}: skipped, {why}");
    }
    Ok(results)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_lists_every_scene_file_and_a_list_names_existing_ones() {
        let shipped = parse_scenes("shipped").expect("the shipped scenes");
        assert!(shipped.len() >= 13, "{shipped:?}");
        assert!(
            shipped.windows(2).all(|w| w[0] < w[1]),
            "sorted: {shipped:?}"
        );
        assert!(
            shipped
                .iter()
                .all(|p| p.extension().is_some_and(|e| e == "ron"))
        );
        let two = parse_scenes("assets/scenes/cornell_box.ron, assets/scenes/long_room_spot.ron")
            .expect("two files");
        assert_eq!(two.len(), 2);
        assert_eq!(scene_name(&two[1]), "long_room_spot");
        let err = parse_scenes("assets/scenes/nowhere.ron").expect_err("no such file");
        assert!(err.to_string().contains("nowhere.ron"), "{err}");
        assert!(parse_scenes(" , ").is_err());
    }

    #[test]
    fn the_light_scale_is_the_irradiance_a_light_delivers_across_the_scene() {
        let load = |name: &str| {
            let path = crate::load::existing(&Path::new("assets/scenes").join(name));
            bounce_scene::Scene::load(&path).expect("a shipped scene")
        };
        // The sun's irradiance (1 W/m²).
        assert_eq!(light_scale(&load("cornell_box.ron")), 1.0);
        // 2e5 W/sr over the box's diagonal squared (in the scene's millimetres).
        let point = load("cornell_box_point.ron");
        let diagonal = f64::from(point.bounds.expect("bounds").diagonal());
        let expected = 2e5 / (diagonal * diagonal);
        assert!((light_scale(&point) / expected - 1.0).abs() < 1e-6);
        assert_eq!(light_scale(&load("no_light.ron")), 0.0);
    }

    #[test]
    fn the_denoisers_are_named_and_a_wrong_name_is_refused() {
        let all = parse_denoisers("atrous, oidn,both,neither").expect("the four");
        assert_eq!(
            all,
            [
                Denoiser::Atrous,
                Denoiser::Oidn,
                Denoiser::Both,
                Denoiser::Neither
            ]
        );
        assert_eq!(Denoiser::Oidn.switches(), (false, true));
        assert_eq!(Denoiser::Neither.switches(), (false, false));
        let e = parse_denoisers("atrous,svgf").expect_err("no svgf");
        assert!(e.to_string().contains("`svgf`"), "{e}");
    }
}
