//! The scene file (RON): which mesh, seen from where, lit by what.
//!
//! ```ron
//! Scene(
//!     mesh: "../cornell_box_open.obj",   // relative to the scene file
//!     camera: (position: (278.0, 273.0, -800.0), target: (278.0, 273.0, 0.0), fov_y_degrees: 39.3),
//!     lights: [
//!         Directional(direction: (0.3, -1.0, -0.06), irradiance: (1.0, 1.0, 1.0)),
//!     ],
//! )
//! ```
//! `camera` may be left out (the mesh is then framed, as for a bare OBJ), `up` defaults to +Y,
//! `lights` to none and a light's `indirect` to `true`. Unknown fields are errors, so a typo
//! does not silently fall back to a default.

use std::fs;
use std::path::{Path, PathBuf};

use ron::extensions::Extensions;
use serde::{Deserialize, Serialize};

use crate::camera::Camera;
use crate::error::SceneError;
use crate::light::Light;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Scene", deny_unknown_fields)]
pub struct SceneFile {
    /// Relative paths are relative to the scene file's folder.
    pub mesh: PathBuf,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camera: Option<Camera>,
    #[serde(default)]
    pub lights: Vec<Light>,
}

/// `camera: (..)` as well as `camera: Some((..))`: the form a person would write.
fn options() -> ron::Options {
    ron::Options::default().with_default_extension(Extensions::IMPLICIT_SOME)
}

impl SceneFile {
    pub fn read(path: &Path) -> Result<Self, SceneError> {
        let text = fs::read_to_string(path).map_err(|error| SceneError::Io {
            path: path.to_path_buf(),
            error,
        })?;
        Self::parse(&text, path)
    }

    /// `path` is only used to name the file in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Self, SceneError> {
        options()
            .from_str(text)
            .map_err(|e: ron::error::SpannedError| SceneError::SceneSyntax {
                path: path.to_path_buf(),
                line: e.span.start.line,
                col: e.span.start.col,
                reason: e.code.to_string(),
            })
    }

    /// The file's text in the same shape `parse` reads.
    pub fn to_ron(&self) -> Result<String, ron::Error> {
        let pretty = ron::ser::PrettyConfig::new()
            .struct_names(true)
            .extensions(Extensions::IMPLICIT_SOME);
        options().to_string_pretty(self, pretty)
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::light::DirectionalLight;

    const TEXT: &str = r#"
        Scene(
            mesh: "box.obj",
            camera: (position: (0.0, 1.0, -5), target: (0.0, 1.0, 0.0), fov_y_degrees: 40.0),
            lights: [Directional(direction: (0.0, -1.0, 0.0), irradiance: (2.0, 2.0, 2.0))],
        )
    "#;

    #[test]
    fn reads_the_documented_shape() {
        let file = SceneFile::parse(TEXT, Path::new("s.ron")).unwrap();
        assert_eq!(file.mesh, PathBuf::from("box.obj"));
        let camera = file.camera.unwrap();
        assert_eq!(camera.up, Vec3::Y, "up defaults to +Y");
        assert_eq!(
            camera.position,
            Vec3::new(0.0, 1.0, -5.0),
            "integers are fine"
        );
        let Light::Directional(light) = file.lights[0];
        assert!(light.indirect, "indirect defaults to true");
        assert_eq!(light.irradiance, Vec3::splat(2.0));
    }

    #[test]
    fn round_trips() {
        let file = SceneFile {
            mesh: "m.obj".into(),
            camera: None,
            lights: vec![Light::Directional(DirectionalLight::default_light())],
        };
        let text = file.to_ron().unwrap();
        assert!(text.contains("Directional("), "{text}");
        assert_eq!(SceneFile::parse(&text, Path::new("s.ron")).unwrap(), file);
    }

    #[test]
    fn errors_carry_file_line_and_column() {
        let text = "Scene(\n    mesh: \"a.obj\",\n    lihgts: [],\n)";
        let err = SceneFile::parse(text, Path::new("dir/s.ron")).unwrap_err();
        let message = err.to_string();
        assert!(message.starts_with("dir/s.ron:3:"), "{message}");
        assert!(message.contains("lihgts"), "{message}");
    }
}
