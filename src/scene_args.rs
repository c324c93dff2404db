//! The scene of `render` and `view`: the staging flags of a bare OBJ, and loading the scene with
//! them (the two commands share this, so they show a mesh the same way).

use anyhow::{Result, bail};
use bounce_scene::{Scene, Stage, Staging, UpAxis};
use clap::{Args, ValueEnum};
use std::path::Path;

#[derive(Args, Debug, Clone, Default)]
pub struct StageArgs {
    /// Bare .obj, or a glTF without lights: what is built under the model: a floor (default),
    /// a floor with a back and a red right wall (`box`), or nothing.
    #[arg(long, value_enum, value_name = "STAGE")]
    stage: Option<StageArg>,
    /// Bare .obj only: the model's up axis (default y); a z-up model is turned to stand on the
    /// floor.
    #[arg(long, value_enum, value_name = "AXIS")]
    up: Option<UpArg>,
    /// Also say what of the scene's files is read past by design (a glTF's metallic,
    /// roughness, normal and emissive maps, its lights' ranges, ...).
    #[arg(long)]
    verbose: bool,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
enum StageArg {
    None,
    Floor,
    Box,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
enum UpArg {
    Y,
    Z,
}

impl StageArgs {
    fn staging(&self) -> Staging {
        Staging {
            stage: match self.stage {
                None => Stage::default(),
                Some(StageArg::None) => Stage::None,
                Some(StageArg::Floor) => Stage::Floor,
                Some(StageArg::Box) => Stage::Box,
            },
            up: match self.up {
                None => UpAxis::default(),
                Some(UpArg::Y) => UpAxis::Y,
                Some(UpArg::Z) => UpAxis::Z,
            },
        }
    }
}

/// Loads `path`, staging a bare OBJ as `stage` says. The flags are refused with a scene file
/// (which says what it wants) rather than silently ignored. A scene with no triangles renders
/// the background; that is allowed but said, since it is rarely what was meant.
pub fn load_scene(path: &Path, stage: &StageArgs) -> Result<Scene> {
    if Scene::is_gltf(path) && stage.up.is_some() {
        bail!(
            "{}: --up applies to a bare .obj; glTF is y-up by definition",
            path.display()
        );
    }
    if !Scene::is_bare_obj(path)
        && !Scene::is_gltf(path)
        && (stage.stage.is_some() || stage.up.is_some())
    {
        bail!(
            "{}: --stage and --up apply to a bare .obj (--stage to a glTF without lights too); \
             a scene file places its own camera, lights and geometry",
            path.display()
        );
    }
    let scene = Scene::load_staged(path, stage.staging())?;
    for warning in &scene.stats.warnings {
        eprintln!("warning: {warning}");
    }
    if stage.verbose {
        for note in &scene.stats.notes {
            eprintln!("note: {note}");
        }
    }
    if scene.mesh.triangle_count() == 0 {
        eprintln!(
            "warning: {}: the scene has no triangles; only the background is rendered",
            scene.source.display()
        );
    }
    Ok(scene)
}
