//! `bounce plan`: print the compiled plan.

use crate::load::{CheckedPipeline, compile_options, load_pipeline, parse_lights, parse_size};
use anyhow::{Context, Result, bail};
use bounce::effects::BudgetSpec;
use bounce::session::{Session, scene_lights};
use bounce_gpu::GpuOptions;
use bounce_graph::{LightKind, Plan, SceneLight};
use bounce_scene::{EffectsSetting, Scene};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct PlanArgs {
    pub pipeline: PathBuf,
    /// The view to compile for (default: the pipeline's first view).
    #[arg(long)]
    pub view: Option<String>,
    /// Override a parameter: --set rsm.enabled=false
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub sets: Vec<String>,
    /// Output size the plan is compiled for.
    #[arg(long, default_value = "1280x720")]
    pub size: String,
    /// Scene features to assume besides the lights' kinds: textured_materials, ...
    #[arg(long = "feature")]
    pub features: Vec<String>,
    /// A light to compile for, KIND[:NAME][:noindirect] (repeatable; default: one directional
    /// light `sun`): `--light spot:lamp --light point:bulb:noindirect`.
    #[arg(
        long = "light",
        value_name = "KIND[:NAME][:noindirect]",
        conflicts_with = "scene"
    )]
    pub lights: Vec<String>,
    /// Take the lights and features from a scene file instead.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Compile without texture pooling (to compare memory).
    #[arg(long)]
    pub no_pooling: bool,
    /// Plan for an executor that runs every step every frame: pool persistent textures too.
    #[arg(long)]
    pub no_change_driven: bool,
    #[command(flatten)]
    pub effects: super::effects::EffectsArgs,
    /// With `--effects auto`: print, per effect, its estimated share of the light, its cost on
    /// this device, on or off and why, instead of the plan.
    #[arg(long)]
    pub explain: bool,
    /// With `--effects auto`: write the choice, its estimates and the measured frames as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub report: Option<PathBuf>,
}

impl PlanArgs {
    /// The lights and features the plan is for: from `--scene`, else from `--light`/`--feature`.
    pub fn scene_inputs(&self) -> Result<(Vec<SceneLight>, Vec<String>)> {
        let mut features = self.features.clone();
        let lights = match &self.scene {
            Some(path) => {
                let path = crate::load::existing(path);
                let scene = Scene::load(&path)
                    .with_context(|| format!("loading the scene {}", path.display()))?;
                features.extend(scene.features().into_iter().map(str::to_owned));
                scene_lights(&scene)
            }
            None if self.lights.is_empty() => {
                vec![SceneLight::new(
                    "sun",
                    LightKind::Directional,
                    &["indirect"],
                )]
            }
            None => parse_lights(&self.lights)?,
        };
        Ok((lights, features))
    }

    /// The pipeline checked and compiled for these arguments.
    pub fn compile(&self) -> Result<(CheckedPipeline, Plan)> {
        let (lights, features) = self.scene_inputs()?;
        let checked = load_pipeline(&self.pipeline, &lights)?;
        let size = parse_size(&self.size)?;
        let mut options = compile_options(
            &checked.graph,
            self.view.as_deref(),
            &self.sets,
            size,
            &features,
        )?;
        options.pooling = !self.no_pooling;
        options.change_driven = !self.no_change_driven;
        let plan = bounce_graph::compile(&checked.graph, &options)?;
        Ok((checked, plan))
    }
}

pub fn run(mut args: PlanArgs) -> Result<ExitCode> {
    let scene = match &args.scene {
        Some(path) => Some(
            Scene::load(&crate::load::existing(path))
                .with_context(|| format!("loading the scene {}", path.display()))?,
        ),
        None => None,
    };
    // Without a scene there is nothing to estimate on: the pipeline's own setting waits for one.
    let (setting, pipeline) = match &scene {
        Some(s) => (
            s.effects,
            super::effects::pipeline_setting(&crate::load::existing(&args.pipeline))?,
        ),
        None => (EffectsSetting::Manual, EffectsSetting::Manual),
    };
    let budget = args.effects.resolve(setting, pipeline)?;
    if (args.explain || args.report.is_some()) && budget.is_none() {
        bail!("--explain and --report need --effects auto");
    }
    if let Some(budget) = budget {
        let Some(scene) = scene else {
            bail!("--effects auto estimates on a scene: give --scene");
        };
        let sets = choose_effects(&args, scene, budget)?;
        if args.explain {
            return Ok(ExitCode::SUCCESS);
        }
        args.sets = sets;
    }
    let (checked, plan) = args.compile()?;
    print!("{}", plan.dump(&checked.graph));
    Ok(ExitCode::SUCCESS)
}

/// The choice for the scene on this device, explained or reported as asked; returns the `--set`
/// values the plan is compiled with (the user's last, so they win).
fn choose_effects(args: &PlanArgs, scene: Scene, budget: BudgetSpec) -> Result<Vec<String>> {
    let pipeline = crate::load::existing(&args.pipeline);
    let session = Session::new(&pipeline, scene, &GpuOptions::default())?;
    let device = session.gpu.description();
    let size = parse_size(&args.size)?;
    let auto = args.effects.choose(&session, size, &args.sets, budget)?;
    let lines = super::effects::explain(&auto, &device);
    if args.explain {
        println!("{}", lines.join("\n"));
    } else {
        eprintln!("{}", lines.join("\n"));
    }
    if let Some(path) = &args.report {
        let text = serde_json::to_string_pretty(&super::effects::record(&auto, &device))?;
        std::fs::write(path, text + "\n")
            .with_context(|| format!("{}: cannot write", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(super::effects::sets_with(&auto, &args.sets))
}
