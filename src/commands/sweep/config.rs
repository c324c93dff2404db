//! What the sweep varies, times and reads, by role: the names of parameters, views and textures
//! of the pipeline it sweeps (pipelines/rsm_interpolated.ron and the files it extends). The
//! sweep looks each one up in the loaded pipeline and fails, naming the file, where one is
//! missing; the timed passes are those that write the named textures, whatever they are called.

use anyhow::{Result, bail};
use bounce_graph::Graph;
use std::path::Path;

/// What the CPU references read of both pipelines the sweep renders.
pub struct ReferenceNames {
    /// The light map's side in texels (the RSM resolution).
    pub map_size: &'static str,
    /// The gather's strength and clamp, which the CPU reference repeats (optional: 1).
    pub strength: &'static str,
    pub clamp: &'static str,
    /// The G-buffer's albedo, normal and position.
    pub gbuffer: [&'static str; 3],
    /// The first light's flux, normal and position maps (`{light}`: its name).
    pub light_maps: [&'static str; 3],
}

/// The RSM pipelines' names (pipelines/rsm.ron, which the others extend).
pub const REFERENCE: ReferenceNames = ReferenceNames {
    map_size: "rsm.size",
    strength: "rsm.strength",
    clamp: "rsm.clamp_k",
    gbuffer: ["gbuffer.albedo", "gbuffer.normal", "gbuffer.position"],
    light_maps: [
        "rsm.{light}.flux",
        "rsm.{light}.normal",
        "rsm.{light}.position",
    ],
};

impl ReferenceNames {
    /// The textures the references read in `graph` (its first light's maps).
    fn textures(&self, graph: &Graph) -> Vec<String> {
        let light = graph.lights.first().map(|l| l.name.as_str());
        let maps = light
            .into_iter()
            .flat_map(|l| self.light_maps.map(|m| light_map(m, l)));
        self.gbuffer
            .iter()
            .map(|n| n.to_string())
            .chain(maps)
            .collect()
    }
}

/// The names of the swept pipeline the single-frame points use.
pub struct PointNames {
    pub reference: ReferenceNames,
    /// The number of map texels each pixel gathers (VPLs).
    pub sample_count: &'static str,
    /// The gather radius in texels.
    pub radius: &'static str,
    /// The sampler that picks the texels.
    pub sampler: &'static str,
    /// Optional: the indirect light's switch; each point is timed against the frame with it off.
    pub switch: &'static str,
    /// Optional: screen-space interpolation's switch, needed by interpolated points.
    pub interpolation: &'static str,
    /// Optional: interpolation's grid factor, reported per row.
    pub factor: &'static str,
    /// The view of the indirect light the errors are computed on (its resource, else this name).
    pub indirect_view: &'static str,
    /// Optional: the view of the pixels interpolation recomputed.
    pub recompute_view: &'static str,
    /// The passes that write any of these textures (or, for an accumulation over the lights, a
    /// version `NAME@PASS` of one) are the timed ("indirect") passes; a texture the pipeline
    /// lacks is skipped, but one pass at least must write one.
    pub timed_writes: &'static [&'static str],
    /// The direct light, which the final image's error adds.
    pub direct: &'static str,
}

/// The single-frame points of pipelines/rsm_interpolated.ron (and of rsm.ron, without
/// interpolation).
pub const POINTS: PointNames = PointNames {
    reference: REFERENCE,
    sample_count: "rsm.vpl_count",
    radius: "rsm.radius",
    sampler: "rsm.sampler",
    switch: "rsm.enabled",
    interpolation: "interp.enabled",
    factor: "interp.factor",
    indirect_view: "indirect",
    recompute_view: "recomputed",
    timed_writes: &[
        "indirect",
        "interp.position",
        "indirect.lowres",
        "indirect.interpolated",
        "indirect.final",
    ],
    direct: "direct",
};

/// The names of the converging pipeline the frames axis uses (pipelines/converge.ron).
pub struct FramesNames {
    pub reference: ReferenceNames,
    /// The edge-aware filter's switch.
    pub filter: &'static str,
    /// The temporal accumulation's cap on history, set to the longest accumulation.
    pub max_history: &'static str,
    /// Optional unless the axis runs with visibility: the gather's occlusion switch.
    pub occlusion: &'static str,
    /// Needed by the bounces series: the number of light bounces.
    pub bounces: &'static str,
    /// The view the axis renders.
    pub indirect_view: &'static str,
    /// Optional: the jitter's switch, set off where the pipeline has it. The reference is
    /// sampled at the pixels' centres, and the axis measures how the gather converges to it, not
    /// how far the centres are from the pixels' footprints (docs/antialiasing.md).
    pub jitter: &'static str,
}

pub const FRAMES: FramesNames = FramesNames {
    reference: REFERENCE,
    filter: "denoise.enabled",
    max_history: "temporal.max_history",
    occlusion: "rsm.occlusion",
    bounces: "rsm.bounces",
    indirect_view: "indirect",
    jitter: "taa.enabled",
};

/// The names the scenes axis reads in its reference pipeline (pipelines/rsm.ron): the seed's
/// gather with its whole-map sampler, rendered on the GPU at the axis's RSM size.
pub struct GpuReferenceNames {
    pub map_size: &'static str,
    pub sampler: &'static str,
    /// The sampler's option that sums every texel of every light's map.
    pub whole: &'static str,
    /// The view the reference renders, the converging pipeline's indirect light's twin.
    pub view: &'static str,
    /// The `--set` parameters the reference does not take from the sweep: how the pipeline under
    /// test samples the map, which the whole-map sum replaces (the occlusion ray follows a
    /// sample, so the whole map has none).
    pub sampling: &'static [&'static str],
}

pub const GPU_REFERENCE: GpuReferenceNames = GpuReferenceNames {
    map_size: "rsm.size",
    sampler: "rsm.sampler",
    whole: "whole",
    view: "indirect",
    sampling: &[
        "rsm.sampler",
        "rsm.vpl_count",
        "rsm.radius",
        "rsm.occlusion",
    ],
};

impl GpuReferenceNames {
    /// Checks that the reference pipeline at `path` has what the scenes axis sets and renders.
    pub fn check(&self, path: &Path, graph: &Graph) -> Result<()> {
        let pipeline = &graph.loaded.pipeline;
        for name in [self.map_size, self.sampler] {
            if !pipeline.parameters.contains_key(name) {
                bail!(
                    "{}: the scenes axis's reference needs the parameter `{name}`",
                    path.display()
                );
            }
        }
        if graph.view(self.view).is_none() {
            bail!(
                "{}: the scenes axis's reference renders the view `{}`, which the pipeline lacks",
                path.display(),
                self.view
            );
        }
        Ok(())
    }
}

/// A light map's texture name for the light `light`.
pub fn light_map(pattern: &str, light: &str) -> String {
    pattern.replace("{light}", light)
}

/// `POINTS` looked up in a loaded pipeline.
#[derive(Debug)]
pub struct Swept {
    /// The pipeline has the indirect light's switch.
    pub has_switch: bool,
    /// The pipeline has interpolation's switch.
    pub has_interpolation: bool,
    /// The resource of the indirect view.
    pub indirect_view: String,
    /// The resource of the recompute view, if the pipeline has it.
    pub recompute_view: Option<String>,
    /// The names of the passes that write a timed texture, in declaration order.
    pub timed_passes: Vec<String>,
}

impl PointNames {
    /// Looks the names up in `graph` (loaded from `path`): the parameters the points vary, the
    /// textures the references read, and the passes to time. `interpolated`: some point needs
    /// interpolation.
    pub fn resolve(&self, path: &Path, graph: &Graph, interpolated: bool) -> Result<Swept> {
        let pipeline = &graph.loaded.pipeline;
        let map_size = self.reference.map_size;
        for name in [map_size, self.sample_count, self.radius, self.sampler] {
            if !pipeline.parameters.contains_key(name) {
                bail!("{}: the pipeline has no parameter `{name}`", path.display());
            }
        }
        let has_interpolation = pipeline.parameters.contains_key(self.interpolation);
        if !has_interpolation && interpolated {
            bail!(
                "{}: interpolated points need the parameter `{}` (pipelines/rsm_interpolated.ron has it)",
                path.display(),
                self.interpolation
            );
        }
        let view_resource = |view: &str| pipeline.views.get(view).map(|v| v.resource.clone());
        let indirect_view =
            view_resource(self.indirect_view).unwrap_or_else(|| self.indirect_view.to_owned());
        let mut read = self.reference.textures(graph);
        read.extend([self.direct.to_owned(), indirect_view.clone()]);
        require_textures(path, graph, &read)?;
        Ok(Swept {
            has_switch: pipeline.parameters.contains_key(self.switch),
            has_interpolation,
            recompute_view: view_resource(self.recompute_view),
            indirect_view,
            timed_passes: writers(path, graph, self.timed_writes)?,
        })
    }
}

impl FramesNames {
    /// Checks that the converging pipeline at `path` has what the axis sets and reads.
    pub fn check(&self, path: &Path, graph: &Graph, visibility: bool, bounces: bool) -> Result<()> {
        let pipeline = &graph.loaded.pipeline;
        let mut needed = vec![self.reference.map_size, self.filter, self.max_history];
        if visibility {
            needed.push(self.occlusion);
        }
        if bounces {
            needed.push(self.bounces);
        }
        for name in needed {
            if !pipeline.parameters.contains_key(name) {
                bail!(
                    "{}: the frames axis needs the parameter `{name}`",
                    path.display()
                );
            }
        }
        if graph.view(self.indirect_view).is_none() {
            bail!(
                "{}: the frames axis renders the view `{}`, which the pipeline lacks",
                path.display(),
                self.indirect_view
            );
        }
        require_textures(path, graph, &self.reference.textures(graph))
    }
}

/// Fails, naming the file, where the pipeline lacks one of `names`' textures.
fn require_textures(path: &Path, graph: &Graph, names: &[String]) -> Result<()> {
    for name in names {
        if !graph.resources.iter().any(|r| is_version_of(&r.name, name)) {
            bail!(
                "{}: the sweep reads the texture `{name}`, which the pipeline lacks",
                path.display()
            );
        }
    }
    Ok(())
}

/// `resource` is the texture `name` or one of its versions: an accumulation over the lights
/// writes `NAME@PASS` once per light before `NAME`.
fn is_version_of(resource: &str, name: &str) -> bool {
    resource
        .strip_prefix(name)
        .is_some_and(|rest| rest.is_empty() || rest.starts_with('@'))
}

/// The passes that write any of `textures` (or a version of one), in declaration order.
fn writers(path: &Path, graph: &Graph, textures: &[&str]) -> Result<Vec<String>> {
    let ids: Vec<_> = graph
        .resources
        .enumerate()
        .filter(|(_, r)| textures.iter().any(|t| is_version_of(&r.name, t)))
        .map(|(id, _)| id)
        .collect();
    let passes: Vec<String> = graph
        .passes
        .iter()
        .filter(|p| p.writes.iter().any(|w| ids.contains(w)))
        .map(|p| p.name.clone())
        .collect();
    if passes.is_empty() {
        bail!(
            "{}: no pass writes any of {} (the sweep times the passes that do)",
            path.display(),
            textures.join(", ")
        );
    }
    Ok(passes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use bounce_graph::{LightKind, SceneLight};

    fn load(name: &str) -> (std::path::PathBuf, Graph) {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("pipelines")
            .join(name);
        let lights = [SceneLight::new(
            "sun",
            LightKind::Directional,
            &["indirect"],
        )];
        let graph = bounce_graph::load_graph(&path, &lights).expect("the pipeline loads");
        (path, graph)
    }

    #[test]
    fn the_timed_passes_are_those_that_write_the_indirect_light() {
        let (path, graph) = load("rsm_interpolated.ron");
        let swept = POINTS
            .resolve(&path, &graph, true)
            .expect("the names resolve");
        for pass in [
            "interp_gbuffer",
            "indirect_lowres.sun",
            "interpolate",
            "indirect.sun",
            "interp_merge",
        ] {
            assert!(
                swept.timed_passes.iter().any(|p| p == pass),
                "{pass}: {swept:?}"
            );
        }
        for pass in [
            "gbuffer",
            "rsm.sun",
            "shadow.sun",
            "direct.sun",
            "composite",
        ] {
            assert!(
                !swept.timed_passes.iter().any(|p| p == pass),
                "{pass}: {swept:?}"
            );
        }
        assert!(swept.has_switch && swept.has_interpolation);
        assert_eq!(swept.indirect_view, "indirect.final");
        assert_eq!(swept.recompute_view.as_deref(), Some("interp.recompute"));
    }

    #[test]
    fn a_missing_name_is_an_error_naming_the_file() {
        let (path, graph) = load("direct_only.ron");
        let err = POINTS
            .resolve(&path, &graph, false)
            .expect_err("direct_only has no RSM parameters")
            .to_string();
        assert!(
            err.contains("direct_only.ron") && err.contains("`rsm.size`"),
            "{err}"
        );
        let (path, graph) = load("rsm.ron");
        let err = POINTS
            .resolve(&path, &graph, true)
            .expect_err("rsm.ron does not interpolate")
            .to_string();
        assert!(
            err.contains("rsm.ron") && err.contains("`interp.enabled`"),
            "{err}"
        );
        assert!(POINTS.resolve(&path, &graph, false).is_ok());
    }

    #[test]
    fn the_frames_axis_finds_its_names_in_the_converging_pipeline() {
        let (path, graph) = load("converge.ron");
        FRAMES
            .check(&path, &graph, true, true)
            .expect("converge.ron has them");
        let (path, graph) = load("direct_only.ron");
        let err = FRAMES
            .check(&path, &graph, false, false)
            .expect_err("it has none");
        assert!(err.to_string().contains("direct_only.ron"), "{err}");
    }

    #[test]
    fn the_scenes_reference_finds_its_names_in_the_seed_pipeline() {
        let (path, graph) = load("rsm.ron");
        GPU_REFERENCE
            .check(&path, &graph)
            .expect("rsm.ron has them");
        let (path, graph) = load("direct_only.ron");
        let err = GPU_REFERENCE
            .check(&path, &graph)
            .expect_err("it has no gather");
        assert!(err.to_string().contains("direct_only.ron"), "{err}");
    }

    #[test]
    fn versions_of_a_texture_are_its_accumulations() {
        assert!(is_version_of("indirect", "indirect"));
        assert!(is_version_of("indirect@indirect.sun", "indirect"));
        assert!(!is_version_of("indirect.lowres", "indirect"));
        assert!(!is_version_of("indirect_lowres", "indirect"));
    }
}
