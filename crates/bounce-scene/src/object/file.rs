//! Objects as the scene file writes them, and the checks that turn them into [`Object`]s.
//!
//! ```ron
//! objects: [
//!     (name: "box", mesh: "../cornell_box_open.obj"),
//!     (
//!         name: "bunny",
//!         mesh: "../models/stanford-bunny.obj",
//!         transform: (
//!             translation: (420.0, -33.0, 85.0),
//!             rotation_degrees: (0.0, 30.0, 0.0), // about x, then y, then z (world axes)
//!             scale: 1000.0,                      // or per axis: (1000.0, 1000.0, 800.0)
//!         ),
//!         animation: Spin(axis: (0.0, 1.0, 0.0), degrees_per_second: 45.0),
//!     ),
//! ]
//! ```
//! `transform` and each of its fields may be left out (no translation, no rotation, scale 1);
//! `animation` is optional and one of
//! - `Spin(axis: (x, y, z), degrees_per_second: d)`: a turntable about the object's origin;
//! - `Path(points: [(x, y, z), ..], seconds_per_loop: s)`: round a closed polygon (two or more
//!   offsets from the object's translation) at constant speed;
//! - `Keyframes(loop: true, keys: [(time: 0.0, translation: .., rotation_degrees: .., scale: ..),
//!   ..])`: poses at times in seconds (strictly increasing), translation and scale linear,
//!   rotation slerped; `loop` defaults to `false` (the last pose holds).
//!
//! An animation's poses are offsets from the object's transform (see [`Transform::then`]).

use std::path::PathBuf;

use glam::{EulerRot, Quat, Vec3};
use serde::{Deserialize, Serialize};

use super::{Animation, Keyframe, Transform};

/// Scales (and their inverses, in the normal matrix) stay far from f32's limits inside this
/// range; outside it positions or normals overflow or lose all their precision.
const SCALE_RANGE: (f32, f32) = (1e-6, 1e6);
/// Translations and path points: beyond this an f32 position has no precision left for a mesh
/// (its spacing there is about a unit), and sums of them cannot overflow.
const MAX_COORDINATE: f32 = 1e12;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectFile {
    pub name: String,
    /// Relative paths are relative to the scene file's folder. Objects naming the same file
    /// share one loaded mesh.
    pub mesh: PathBuf,
    #[serde(default, skip_serializing_if = "TransformFile::is_default")]
    pub transform: TransformFile,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub animation: Option<AnimationFile>,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransformFile {
    #[serde(default)]
    pub translation: Vec3,
    /// Degrees about the world x axis, then y, then z. Euler angles because that is what a
    /// person can write and read; animations interpolate the resulting rotation, not these.
    #[serde(default)]
    pub rotation_degrees: Vec3,
    #[serde(default)]
    pub scale: ScaleFile,
}

/// `scale: 2.0` or `scale: (1.0, 2.0, 1.0)`. Read and written by hand rather than as an
/// untagged enum: serde's untagged error says only that no variant matched, and a `Vec3` would
/// be written as `Vec3(..)`, which the untagged form does not read back.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ScaleFile {
    Uniform(f32),
    PerAxis(Vec3),
}

impl Serialize for ScaleFile {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeTuple;
        match self {
            ScaleFile::Uniform(s) => serializer.serialize_f32(*s),
            ScaleFile::PerAxis(v) => {
                let mut tuple = serializer.serialize_tuple(3)?;
                for c in v.to_array() {
                    tuple.serialize_element(&c)?;
                }
                tuple.end()
            }
        }
    }
}

impl<'de> Deserialize<'de> for ScaleFile {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(ScaleVisitor)
    }
}

struct ScaleVisitor;

impl<'de> serde::de::Visitor<'de> for ScaleVisitor {
    type Value = ScaleFile;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a scale: one number, or three as (x, y, z)")
    }

    // The casts are what RON's own f32 fields do with these literals (1e39 becomes inf, which
    // the transform's check then refuses by name).
    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<ScaleFile, E> {
        Ok(ScaleFile::Uniform(v as f32))
    }

    fn visit_f32<E: serde::de::Error>(self, v: f32) -> Result<ScaleFile, E> {
        Ok(ScaleFile::Uniform(v))
    }

    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<ScaleFile, E> {
        Ok(ScaleFile::Uniform(v as f32))
    }

    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<ScaleFile, E> {
        Ok(ScaleFile::Uniform(v as f32))
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<ScaleFile, A::Error> {
        let mut axes = [0.0f32; 3];
        for (i, axis) in axes.iter_mut().enumerate() {
            *axis = seq
                .next_element()?
                .ok_or_else(|| serde::de::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<f32>()?.is_some() {
            return Err(serde::de::Error::invalid_length(4, &self));
        }
        Ok(ScaleFile::PerAxis(Vec3::from(axes)))
    }
}

impl Default for ScaleFile {
    fn default() -> Self {
        ScaleFile::Uniform(1.0)
    }
}

impl ScaleFile {
    fn per_axis(self) -> Vec3 {
        match self {
            ScaleFile::Uniform(s) => Vec3::splat(s),
            ScaleFile::PerAxis(s) => s,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum AnimationFile {
    Keyframes {
        #[serde(rename = "loop", default)]
        looping: bool,
        keys: Vec<KeyframeFile>,
    },
    Spin {
        axis: Vec3,
        degrees_per_second: f32,
    },
    Path {
        points: Vec<Vec3>,
        seconds_per_loop: f32,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KeyframeFile {
    pub time: f32,
    #[serde(default)]
    pub translation: Vec3,
    #[serde(default)]
    pub rotation_degrees: Vec3,
    #[serde(default)]
    pub scale: ScaleFile,
}

impl TransformFile {
    fn is_default(&self) -> bool {
        *self == TransformFile::default()
    }

    /// The transform, or why it is unusable (the reason names the field).
    pub fn validate(&self) -> Result<Transform, String> {
        transform(
            "transform",
            self.translation,
            self.rotation_degrees,
            self.scale,
        )
    }
}

impl AnimationFile {
    // Whole: one case per animation kind, each checking its own fields.
    pub fn validate(&self) -> Result<Animation, String> {
        match self {
            AnimationFile::Keyframes { looping, keys } => {
                if keys.is_empty() {
                    return Err("animation: Keyframes needs at least one key".into());
                }
                let mut previous: Option<f32> = None;
                let mut out = Vec::with_capacity(keys.len());
                for (i, key) in keys.iter().enumerate() {
                    let field = format!("animation: keys[{i}]");
                    if !key.time.is_finite() {
                        return Err(format!("{field}: time {} is not finite", key.time));
                    }
                    if let Some(p) = previous
                        && key.time <= p
                    {
                        return Err(format!(
                            "{field}: time {} is not after the previous key's ({p}): \
                             key times must increase",
                            key.time
                        ));
                    }
                    previous = Some(key.time);
                    let motion =
                        transform(&field, key.translation, key.rotation_degrees, key.scale)?;
                    // Interpolating between a positive and a negative scale passes through
                    // zero, where the mesh is flat and its normals undefined.
                    if motion.scale.min_element() <= 0.0 {
                        return Err(format!(
                            "{field}: scale {} must be positive on every axis in an \
                             animation (mirror the object with its transform instead)",
                            motion.scale
                        ));
                    }
                    out.push(Keyframe {
                        time: key.time,
                        motion,
                    });
                }
                Ok(Animation::Keyframes {
                    keys: out,
                    looping: *looping,
                })
            }
            AnimationFile::Spin {
                axis,
                degrees_per_second,
            } => {
                let Some(unit) = axis.is_finite().then(|| axis.try_normalize()).flatten() else {
                    return Err(format!(
                        "animation: Spin axis {axis} must be finite and not zero"
                    ));
                };
                if !degrees_per_second.is_finite() {
                    return Err(format!(
                        "animation: Spin degrees_per_second {degrees_per_second} is not finite"
                    ));
                }
                Ok(Animation::Spin {
                    axis: unit,
                    degrees_per_second: *degrees_per_second,
                })
            }
            AnimationFile::Path {
                points,
                seconds_per_loop,
            } => {
                if points.len() < 2 {
                    return Err(format!(
                        "animation: Path needs at least two points, it has {}",
                        points.len()
                    ));
                }
                for (i, p) in points.iter().enumerate() {
                    coordinate(&format!("animation: points[{i}]"), *p)?;
                }
                if !(seconds_per_loop.is_finite() && *seconds_per_loop > 0.0) {
                    return Err(format!(
                        "animation: Path seconds_per_loop {seconds_per_loop} must be positive \
                         and finite"
                    ));
                }
                Ok(Animation::Path {
                    points: points.clone(),
                    seconds_per_loop: *seconds_per_loop,
                })
            }
        }
    }
}

fn coordinate(field: &str, v: Vec3) -> Result<(), String> {
    if !v.is_finite() {
        return Err(format!("{field} {v} is not finite"));
    }
    if v.abs().max_element() > MAX_COORDINATE {
        return Err(format!(
            "{field} {v} is too far out (beyond {MAX_COORDINATE:e}, f32 positions have no \
             precision left)"
        ));
    }
    Ok(())
}

fn transform(
    field: &str,
    translation: Vec3,
    rotation_degrees: Vec3,
    scale: ScaleFile,
) -> Result<Transform, String> {
    coordinate(&format!("{field}: translation"), translation)?;
    if !rotation_degrees.is_finite() {
        return Err(format!(
            "{field}: rotation_degrees {rotation_degrees} is not finite"
        ));
    }
    let scale = scale.per_axis();
    for (axis, s) in ["x", "y", "z"].into_iter().zip(scale.to_array()) {
        if !s.is_finite() {
            return Err(format!("{field}: scale {axis} = {s} is not finite"));
        }
        // Zero (either sign) flattens the mesh: its normals would be undefined.
        if s == 0.0 {
            return Err(format!(
                "{field}: scale {axis} is zero, which flattens the mesh"
            ));
        }
        let magnitude = s.abs();
        if magnitude < SCALE_RANGE.0 || magnitude > SCALE_RANGE.1 {
            return Err(format!(
                "{field}: scale {axis} = {s} is outside {:e}..{:e} in magnitude",
                SCALE_RANGE.0, SCALE_RANGE.1
            ));
        }
    }
    let radians = rotation_degrees * (std::f32::consts::PI / 180.0);
    // EulerRot::ZYX with (z, y, x) is R = Rz · Ry · Rx: x applied first, in world axes.
    let rotation = Quat::from_euler(EulerRot::ZYX, radians.z, radians.y, radians.x).normalize();
    Ok(Transform {
        translation,
        rotation,
        scale,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_degrees_are_x_then_y_then_z() {
        let t = TransformFile {
            rotation_degrees: Vec3::new(90.0, 90.0, 0.0),
            ..TransformFile::default()
        }
        .validate()
        .unwrap();
        // x first: +y goes to +z; then y: +z goes to +x.
        let v = t.rotation * Vec3::Y;
        assert!(v.abs_diff_eq(Vec3::X, 1e-6), "{v}");
    }

    #[test]
    fn zero_negative_zero_and_non_finite_scales_are_refused() {
        for s in [0.0f32, -0.0, f32::NAN, f32::INFINITY, 1e-9, 1e9] {
            let file = TransformFile {
                scale: ScaleFile::PerAxis(Vec3::new(1.0, s, 1.0)),
                ..TransformFile::default()
            };
            let err = file.validate().unwrap_err();
            assert!(err.contains("scale y"), "{s}: {err}");
        }
        let mirror = TransformFile {
            scale: ScaleFile::Uniform(-2.0),
            ..TransformFile::default()
        };
        assert!(mirror.validate().unwrap().mirrors());
    }

    #[test]
    fn a_scale_is_one_number_or_three() {
        let read = |text: &str| ron::from_str::<TransformFile>(text);
        assert_eq!(read("(scale: 2)").unwrap().scale, ScaleFile::Uniform(2.0));
        assert_eq!(
            read("(scale: -0.5)").unwrap().scale,
            ScaleFile::Uniform(-0.5)
        );
        assert_eq!(
            read("(scale: (1, 2.5, 3))").unwrap().scale,
            ScaleFile::PerAxis(Vec3::new(1.0, 2.5, 3.0))
        );
        for bad in [
            "(scale: (1, 2))",
            "(scale: (1, 2, 3, 4))",
            "(scale: \"big\")",
        ] {
            let err = read(bad).unwrap_err().to_string();
            assert!(
                err.contains("a scale: one number, or three"),
                "{bad}: {err}"
            );
        }
    }
}
