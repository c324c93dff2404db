//! The scene file (RON): which mesh, seen from where, lit by what.
//!
//! ```ron
//! Scene(
//!     mesh: "../cornell_box_open.obj",   // relative to the scene file
//!     camera: (position: (278.0, 273.0, -800.0), target: (278.0, 273.0, 0.0), fov_y_degrees: 39.3),
//!     lights: [
//!         Directional(name: "sun", direction: (0.3, -1.0, -0.06), irradiance: (1.0, 1.0, 1.0)),
//!         Spot(position: (278.0, 540.0, 280.0), direction: (0.3, -1.0, 0.0),
//!              intensity: (250000.0, 250000.0, 250000.0),
//!              outer_angle_degrees: 55.0, inner_angle_degrees: 35.0),
//!         Point(name: "bulb", position: (278.0, 450.0, 280.0),
//!               intensity: (250000.0, 250000.0, 250000.0), indirect: false),
//!     ],
//! )
//! ```
//! Instead of (or besides) `mesh`, a scene may place meshes as `objects`, each with a name, a
//! transform and optionally an animation; see `object/file.rs` for that syntax.
//! `camera` may be left out (the geometry is then framed, as for a bare OBJ), `up` defaults to +Y,
//! `lights` to none (an empty list is a scene without light), a light's `name` to its kind and
//! index within its kind (`spot0`; see `assign_light_names`) and its `indirect` to `true`.
//! Unknown fields are errors, so a typo does not silently fall back to a default.

use std::fs;
use std::path::{Path, PathBuf};

use ron::extensions::Extensions;
use serde::{Deserialize, Serialize};

use crate::EffectsSetting;
use crate::camera::Camera;
use crate::error::SceneError;
use crate::light::LightFile;
use crate::object::file::ObjectFile;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Scene", deny_unknown_fields)]
pub struct SceneFile {
    /// Relative paths are relative to the scene file's folder. Becomes an object named `mesh`
    /// with no transform; a scene needs this, `objects`, or both.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<PathBuf>,
    /// Placed meshes, each with a name, a transform and optionally an animation (the syntax is
    /// in `object/file.rs` and in the README).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub objects: Vec<ObjectFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camera: Option<Camera>,
    /// Each light as a [`Light`] is written, optionally with an `animation:` (the animations
    /// objects take; `light/motion.rs` says how each moves a light).
    #[serde(default)]
    pub lights: Vec<LightFile>,
    /// How the optional effects are chosen: `Auto(budget_x: 2.5)` (crate::EffectsSetting).
    #[serde(default, skip_serializing_if = "is_manual")]
    pub effects: EffectsSetting,
}

fn is_manual(e: &EffectsSetting) -> bool {
    *e == EffectsSetting::Manual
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
    use crate::light::{DirectionalLight, Light, PointLight, SpotLight};
    use crate::object::file::AnimationFile;

    fn still(light: Light) -> LightFile {
        LightFile {
            light,
            animation: None,
        }
    }

    const TEXT: &str = r#"
        Scene(
            mesh: "box.obj",
            camera: (position: (0.0, 1.0, -5), target: (0.0, 1.0, 0.0), fov_y_degrees: 40.0),
            lights: [Directional(direction: (0.0, -1.0, 0.0), irradiance: (2.0, 2.0, 2.0))],
        )
    "#;

    #[test]
    fn reads_an_effects_setting_and_refuses_a_bad_one() {
        let file = SceneFile::parse(TEXT, Path::new("s.ron")).unwrap();
        assert_eq!(file.effects, EffectsSetting::Manual, "the default");
        let auto = TEXT.replace("lights:", "effects: Auto(budget_x: 2.5), lights:");
        let file = SceneFile::parse(&auto, Path::new("s.ron")).unwrap();
        let expected = EffectsSetting::Auto {
            budget_x: Some(2.5),
            budget_ms: None,
        };
        assert_eq!(file.effects, expected);
        assert_eq!(file.effects.validate(), Ok(()));
        let both = TEXT.replace(
            "lights:",
            "effects: Auto(budget_x: 2.5, budget_ms: 9), lights:",
        );
        let file = SceneFile::parse(&both, Path::new("s.ron")).unwrap();
        assert!(file.effects.validate().is_err());
        let typo = TEXT.replace("lights:", "effects: Auto(budget: 2.5), lights:");
        assert!(SceneFile::parse(&typo, Path::new("s.ron")).is_err());
        let negative = EffectsSetting::Auto {
            budget_x: None,
            budget_ms: Some(-1.0),
        };
        assert!(negative.validate().is_err());
    }

    #[test]
    fn reads_the_documented_shape() {
        let file = SceneFile::parse(TEXT, Path::new("s.ron")).unwrap();
        assert_eq!(file.mesh, Some(PathBuf::from("box.obj")));
        let camera = file.camera.unwrap();
        assert_eq!(camera.up, Vec3::Y, "up defaults to +Y");
        assert_eq!(
            camera.position,
            Vec3::new(0.0, 1.0, -5.0),
            "integers are fine"
        );
        let Light::Directional(light) = &file.lights[0].light else {
            panic!("{:?}", file.lights[0]);
        };
        assert!(light.indirect, "indirect defaults to true");
        assert_eq!(
            light.name, None,
            "names are assigned by the scene, not the file"
        );
        assert_eq!(light.irradiance, Vec3::splat(2.0));
    }

    #[test]
    fn round_trips() {
        let file = SceneFile {
            mesh: Some("m.obj".into()),
            objects: Vec::new(),
            camera: None,
            lights: vec![still(Light::Directional(DirectionalLight::default_light()))],
            effects: EffectsSetting::Auto {
                budget_x: None,
                budget_ms: Some(400.0),
            },
        };
        let text = file.to_ron().unwrap();
        assert!(text.contains("Directional("), "{text}");
        assert_eq!(SceneFile::parse(&text, Path::new("s.ron")).unwrap(), file);
    }

    #[test]
    fn every_kind_round_trips_with_and_without_a_name_and_an_animation() {
        let spot = SpotLight {
            name: Some("lamp".into()),
            position: Vec3::new(1.0, 2.0, 3.0),
            direction: Vec3::NEG_Y,
            intensity: Vec3::splat(5.0),
            outer_angle_degrees: 40.0,
            inner_angle_degrees: 20.0,
            indirect: true,
        };
        let point = PointLight {
            name: None,
            position: Vec3::ONE,
            intensity: Vec3::new(1.0, 2.0, 3.0),
            indirect: false,
        };
        let file = SceneFile {
            mesh: Some("m.obj".into()),
            objects: Vec::new(),
            camera: None,
            lights: vec![
                still(Light::Spot(spot)),
                LightFile {
                    light: Light::Point(point),
                    animation: Some(AnimationFile::Path {
                        points: vec![Vec3::ZERO, Vec3::X],
                        seconds_per_loop: 2.0,
                    }),
                },
                LightFile {
                    light: Light::Directional(DirectionalLight {
                        name: Some("sun".into()),
                        ..DirectionalLight::default_light()
                    }),
                    animation: Some(AnimationFile::Spin {
                        axis: Vec3::Y,
                        degrees_per_second: 10.0,
                    }),
                },
            ],
            effects: EffectsSetting::Manual,
        };
        let text = file.to_ron().unwrap();
        assert!(text.contains("Spot(") && text.contains("Point("), "{text}");
        assert!(text.contains("name: \"lamp\""), "{text}");
        assert!(text.contains("Spin(") && text.contains("Path("), "{text}");
        assert_eq!(SceneFile::parse(&text, Path::new("s.ron")).unwrap(), file);
    }

    #[test]
    fn spot_and_point_read_as_written_by_hand() {
        let text = r#"Scene(mesh: "m.obj", lights: [
            Spot(name: "lamp", position: (0, 1, 0), direction: (0, -2, 0), intensity: (1, 1, 1),
                 outer_angle_degrees: 30, inner_angle_degrees: 10),
            Point(position: (0, 1, 0), intensity: (2, 2, 2), indirect: false),
        ])"#;
        let file = SceneFile::parse(text, Path::new("s.ron")).unwrap();
        let Light::Spot(spot) = &file.lights[0].light else {
            panic!("{:?}", file.lights[0]);
        };
        assert_eq!(spot.name.as_deref(), Some("lamp"));
        assert_eq!(spot.outer_angle_degrees, 30.0);
        assert!(spot.indirect);
        assert!(!file.lights[1].light.indirect());
        // A spot without its inner angle is an error, not a silent hard edge.
        let missing = text.replace(", inner_angle_degrees: 10", "");
        let err = SceneFile::parse(&missing, Path::new("s.ron")).unwrap_err();
        assert!(err.to_string().contains("inner_angle_degrees"), "{err}");
    }

    #[test]
    fn objects_round_trip_in_every_form() {
        use crate::object::file::{AnimationFile, KeyframeFile, ScaleFile, TransformFile};
        let object = |name: &str, scale, animation| ObjectFile {
            name: name.into(),
            mesh: "m.obj".into(),
            transform: TransformFile {
                translation: Vec3::new(1.0, 2.0, 3.0),
                rotation_degrees: Vec3::new(0.0, 90.0, 0.0),
                scale,
            },
            animation,
        };
        let file = SceneFile {
            mesh: None,
            objects: vec![
                object("a", ScaleFile::Uniform(2.0), None),
                object(
                    "b",
                    ScaleFile::PerAxis(Vec3::new(1.0, 2.0, 3.0)),
                    Some(AnimationFile::Spin {
                        axis: Vec3::Y,
                        degrees_per_second: 45.0,
                    }),
                ),
                object(
                    "c",
                    ScaleFile::Uniform(1.0),
                    Some(AnimationFile::Keyframes {
                        looping: true,
                        keys: vec![KeyframeFile {
                            time: 0.5,
                            translation: Vec3::X,
                            rotation_degrees: Vec3::ZERO,
                            scale: ScaleFile::Uniform(3.0),
                        }],
                    }),
                ),
                object(
                    "d",
                    ScaleFile::Uniform(1.0),
                    Some(AnimationFile::Path {
                        points: vec![Vec3::ZERO, Vec3::X],
                        seconds_per_loop: 2.0,
                    }),
                ),
            ],
            camera: None,
            lights: Vec::new(),
            effects: EffectsSetting::Manual,
        };
        let text = file.to_ron().unwrap();
        assert!(
            text.contains("loop: true") && text.contains("Spin("),
            "{text}"
        );
        assert!(!text.contains("mesh: None"), "{text}");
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
