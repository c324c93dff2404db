//! `bounce plan`: print the compiled plan.

use crate::load::{CheckedPipeline, compile_options, load_pipeline, parse_lights, parse_size};
use anyhow::{Context, Result};
use bounce::session::scene_lights;
use bounce_graph::{LightKind, Plan, SceneLight};
use bounce_scene::Scene;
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

pub fn run(args: PlanArgs) -> Result<ExitCode> {
    let (checked, plan) = args.compile()?;
    print!("{}", plan.dump(&checked.graph));
    Ok(ExitCode::SUCCESS)
}
