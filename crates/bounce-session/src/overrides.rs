//! Camera and light overrides from the command line, applied to a loaded scene.

use anyhow::{Context, Result, bail};
use bounce_scene::{Light, Scene, glam::Vec3};

#[derive(Debug, Clone, Default)]
pub struct SceneOverrides {
    pub camera_pos: Option<String>,
    pub camera_target: Option<String>,
    pub fov: Option<f32>,
    pub light_dir: Option<String>,
    pub light_irradiance: Option<String>,
}

pub fn parse_vec3(flag: &str, text: &str) -> Result<Vec3> {
    let parts: Vec<f32> = text
        .split(',')
        .map(|s| s.trim().parse::<f32>())
        .collect::<Result<_, _>>()
        .with_context(|| format!("{flag} {text}: expected three numbers x,y,z"))?;
    match parts[..] {
        [x, y, z] if parts.iter().all(|v| v.is_finite()) => Ok(Vec3::new(x, y, z)),
        _ => bail!("{flag} {text}: expected three finite numbers x,y,z"),
    }
}

impl SceneOverrides {
    pub fn apply(&self, scene: &mut Scene) -> Result<()> {
        if let Some(p) = &self.camera_pos {
            scene.camera.position = parse_vec3("--camera-pos", p)?;
        }
        if let Some(t) = &self.camera_target {
            scene.camera.target = parse_vec3("--camera-target", t)?;
        }
        if let Some(fov) = self.fov {
            if !(fov > 0.0 && fov < 180.0) {
                bail!("--fov {fov}: the vertical field of view must be between 0 and 180 degrees");
            }
            scene.camera.fov_y_degrees = fov;
        }
        // Name the flags that made the camera invalid, if any did.
        let camera_flags: Vec<&str> = [
            ("--camera-pos", self.camera_pos.is_some()),
            ("--camera-target", self.camera_target.is_some()),
            ("--fov", self.fov.is_some()),
        ]
        .into_iter()
        .filter_map(|(flag, given)| given.then_some(flag))
        .collect();
        scene
            .camera
            .validate()
            .map_err(|e| match camera_flags[..] {
                [] => anyhow::anyhow!(e),
                _ => anyhow::anyhow!("{}: {e}", camera_flags.join(", ")),
            })?;
        if self.light_dir.is_some() || self.light_irradiance.is_some() {
            let Some(Light::Directional(light)) = scene.lights.first_mut() else {
                bail!("the scene has no directional light to override");
            };
            if let Some(d) = &self.light_dir {
                light.direction = parse_vec3("--light-dir", d)?;
                light
                    .validate()
                    .with_context(|| format!("--light-dir {d}"))?;
            }
            if let Some(e) = &self.light_irradiance {
                light.irradiance = parse_vec3("--light-irradiance", e)?;
                light
                    .validate()
                    .with_context(|| format!("--light-irradiance {e}"))?;
            }
            scene.rest_light_where_it_stands(0);
        }
        Ok(())
    }
}
