//! The file's first animation as bounce's keyframe animations, one per node it moves (directly
//! or through an ancestor).
//!
//! bounce interpolates keyframes as glTF's LINEAR does (translation and scale linearly,
//! rotation by slerp), so a node moved only by its own LINEAR channels becomes keys at its
//! channels' times, exactly. What bounce's keys cannot say is sampled: a STEP key holds until
//! [`STEP_SECONDS`] before the next one, and a CUBICSPLINE channel, or a node moved by an
//! animated ancestor (whose world motion is a product of matrices, not a lerp), gets keys every
//! 1/[`SAMPLES_PER_SECOND`] s between its channels' first and last times.

use ::gltf::accessor::{DataType, Dimensions};
use ::gltf::animation::{Interpolation, Property};
use glam::{Mat4, Quat, Vec3, Vec4};

use super::Fail;
use super::accessor::{Want, read_floats};
use super::nodes::{Placed, local_matrix};
use crate::object::{Animation, Keyframe, Transform};

/// How long before the next key a STEP channel's value changes.
pub const STEP_SECONDS: f32 = 1e-3;
/// How densely what bounce's keys cannot interpolate is sampled.
pub const SAMPLES_PER_SECOND: f32 = 30.0;
/// No node gets more keys than this (a hostile file's span of a billion seconds stays small).
const MAX_KEYS: usize = 20_000;
/// A scale of zero (a node hidden by scaling it to nothing) is kept just above it: bounce's
/// keyframes scale by positive factors.
const MIN_SCALE: f32 = 1e-6;

const TIMES: Want = Want {
    dimensions: Dimensions::Scalar,
    normalised: &[],
    integers: &[],
    what: "an animation sampler's input",
};
const VEC3: Want = Want {
    dimensions: Dimensions::Vec3,
    normalised: &[],
    integers: &[],
    what: "a translation or scale output",
};
const ROTATION: Want = Want {
    dimensions: Dimensions::Vec4,
    normalised: &[DataType::I8, DataType::U8, DataType::I16, DataType::U16],
    integers: &[],
    what: "a rotation output",
};

/// One channel, read: for CUBICSPLINE three values per key (in-tangent, value, out-tangent).
struct Channel {
    node: usize,
    property: Property,
    interpolation: Interpolation,
    times: Vec<f32>,
    values: Vec<Vec4>,
}

/// The animation's channels, or none. Morph-target weight channels are left out (the caller
/// says morph targets are not drawn).
pub struct Animations {
    channels: Vec<Channel>,
    rest: Vec<(Vec3, Quat, Vec3)>,
}

pub fn read(document: &::gltf::Document, buffers: &[Vec<u8>]) -> Result<Animations, Fail> {
    let rest = document
        .nodes()
        .map(|n| {
            let (s, r, t) = local_matrix(&n).to_scale_rotation_translation();
            (t, r, s)
        })
        .collect();
    let mut channels = Vec::new();
    if let Some(animation) = document.animations().next() {
        for channel in animation.channels() {
            let property = channel.target().property();
            if property == Property::MorphTargetWeights {
                continue;
            }
            let sampler = channel.sampler();
            let at = format!(
                "/animations/{}/samplers/{}",
                animation.index(),
                sampler.index()
            );
            let times: Vec<[f32; 1]> = read_floats(&sampler.input(), &TIMES, buffers)?;
            let times: Vec<f32> = times.into_iter().map(|[t]| t).collect();
            if !times.iter().all(|t| t.is_finite()) || times.windows(2).any(|w| w[0] >= w[1]) {
                return Err(Fail::at(
                    format!("{at}/input"),
                    "key times must be finite and strictly increasing".into(),
                ));
            }
            let values: Vec<Vec4> = match property {
                Property::Rotation => read_floats::<4>(&sampler.output(), &ROTATION, buffers)?
                    .into_iter()
                    .map(Vec4::from)
                    .collect(),
                _ => read_floats::<3>(&sampler.output(), &VEC3, buffers)?
                    .into_iter()
                    .map(|v| Vec3::from(v).extend(0.0))
                    .collect(),
            };
            let per_key = if sampler.interpolation() == Interpolation::CubicSpline {
                3
            } else {
                1
            };
            if values.len() != times.len() * per_key || !values.iter().all(|v| v.is_finite()) {
                return Err(Fail::at(
                    format!("{at}/output"),
                    format!(
                        "has {} finite values for {} keys; {:?} needs {} per key, all finite",
                        values.len(),
                        times.len(),
                        sampler.interpolation(),
                        per_key
                    ),
                ));
            }
            channels.push(Channel {
                node: channel.target().node().index(),
                property,
                interpolation: sampler.interpolation(),
                times,
                values,
            });
        }
    }
    Ok(Animations { channels, rest })
}

impl Animations {
    /// The keyframes that move `node` (placed with its chain), or `None` when nothing does.
    /// Its base transform carries the world matrix's mirroring; the keys carry the rest.
    pub fn of(&self, node: &Placed, parent: Mat4) -> Option<(Transform, Animation)> {
        let relevant: Vec<&Channel> = self
            .channels
            .iter()
            .filter(|c| node.chain.contains(&c.node))
            .collect();
        if relevant.is_empty() {
            return None;
        }
        let times = sample_times(&relevant, node.node);
        let mirror = if Mat4::determinant(&self.world_at(node, parent, 0.0)) < 0.0 {
            Vec3::new(-1.0, 1.0, 1.0)
        } else {
            Vec3::ONE
        };
        let keys = times
            .into_iter()
            .map(|time| {
                let (scale, rotation, translation) = self
                    .world_at(node, parent, time)
                    .to_scale_rotation_translation();
                let scale = (scale * mirror).abs().max(Vec3::splat(MIN_SCALE));
                Keyframe {
                    time,
                    motion: Transform {
                        translation,
                        rotation: rotation.normalize(),
                        scale,
                    },
                }
            })
            .filter(|k| k.motion.is_finite())
            .collect::<Vec<_>>();
        if keys.is_empty() {
            return None;
        }
        let base = Transform {
            scale: mirror,
            ..Transform::IDENTITY
        };
        Some((
            base,
            Animation::Keyframes {
                keys,
                looping: true,
            },
        ))
    }

    /// The node's world matrix at `t`: `parent` times its chain's local transforms, animated.
    fn world_at(&self, node: &Placed, parent: Mat4, t: f32) -> Mat4 {
        node.chain.iter().fold(parent, |world, &n| {
            let Some(&(mut translation, mut rotation, mut scale)) = self.rest.get(n) else {
                return world;
            };
            for channel in self.channels.iter().filter(|c| c.node == n) {
                let value = channel.value_at(t);
                match channel.property {
                    Property::Translation => translation = value.truncate(),
                    Property::Rotation => {
                        rotation = Quat::from_vec4(value).normalize();
                    }
                    Property::Scale => scale = value.truncate(),
                    Property::MorphTargetWeights => {}
                }
            }
            world * Mat4::from_scale_rotation_translation(scale, rotation, translation)
        })
    }
}

/// The key times of the channels, the STEP holds, and dense samples where bounce's
/// interpolation would differ (cubic channels, ancestors' channels), sorted and distinct.
fn sample_times(channels: &[&Channel], node: usize) -> Vec<f32> {
    let mut times: Vec<f32> = Vec::new();
    for channel in channels {
        times.extend(&channel.times);
        if channel.interpolation == Interpolation::Step {
            times.extend(
                channel
                    .times
                    .windows(2)
                    .map(|w| w[1] - STEP_SECONDS.min((w[1] - w[0]) / 2.0)),
            );
        }
        let dense = channel.interpolation == Interpolation::CubicSpline || channel.node != node;
        if let (true, Some(&first), Some(&last)) =
            (dense, channel.times.first(), channel.times.last())
        {
            let span = last - first;
            let n = ((span * SAMPLES_PER_SECOND).ceil() as usize).min(MAX_KEYS);
            times.extend((1..n).map(|i| first + span * i as f32 / n as f32));
        }
    }
    times.retain(|t| t.is_finite());
    times.sort_by(f32::total_cmp);
    times.dedup_by(|b, a| *b - *a <= f32::EPSILON * a.abs().max(1.0));
    if times.len() > MAX_KEYS {
        let step = times.len().div_ceil(MAX_KEYS);
        times = times.into_iter().step_by(step).collect();
    }
    times
}

impl Channel {
    /// The channel's value at `t`: held before its first key and after its last.
    fn value_at(&self, t: f32) -> Vec4 {
        let per_key = if self.interpolation == Interpolation::CubicSpline {
            3
        } else {
            1
        };
        let value = |k: usize| {
            self.values
                .get(k * per_key + per_key / 2)
                .copied()
                .unwrap_or(Vec4::ZERO)
        };
        let (Some(&first), Some(&last)) = (self.times.first(), self.times.last()) else {
            return Vec4::ZERO;
        };
        if t <= first {
            return value(0);
        }
        if t >= last {
            return value(self.times.len() - 1);
        }
        let next = self.times.partition_point(|&k| k <= t);
        let k = next - 1;
        let (t0, t1) = (self.times[k], self.times[next]);
        let dt = t1 - t0;
        let s = ((t - t0) / dt).clamp(0.0, 1.0);
        let rotation = self.property == Property::Rotation;
        match self.interpolation {
            Interpolation::Step => value(k),
            Interpolation::Linear if rotation => {
                let a = Quat::from_vec4(value(k)).normalize();
                let b = Quat::from_vec4(value(next)).normalize();
                Vec4::from(a.slerp(b, s))
            }
            Interpolation::Linear => value(k).lerp(value(next), s),
            Interpolation::CubicSpline => {
                let v = |i: usize| self.values.get(i).copied().unwrap_or(Vec4::ZERO);
                let (p0, m0) = (v(3 * k + 1), v(3 * k + 2) * dt);
                let (p1, m1) = (v(3 * next + 1), v(3 * next) * dt);
                let (s2, s3) = (s * s, s * s * s);
                let h = p0 * (2.0 * s3 - 3.0 * s2 + 1.0)
                    + m0 * (s3 - 2.0 * s2 + s)
                    + p1 * (-2.0 * s3 + 3.0 * s2)
                    + m1 * (s3 - s2);
                if rotation { h.normalize_or_zero() } else { h }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channel(interpolation: Interpolation, times: Vec<f32>, values: Vec<f32>) -> Channel {
        Channel {
            node: 0,
            property: Property::Translation,
            interpolation,
            times,
            values: values
                .into_iter()
                .map(|x| Vec4::new(x, 0.0, 0.0, 0.0))
                .collect(),
        }
    }

    #[test]
    fn linear_step_and_cubic_channels_hit_their_keys() {
        let linear = channel(Interpolation::Linear, vec![0.0, 2.0], vec![0.0, 10.0]);
        assert_eq!(linear.value_at(1.0).x, 5.0);
        assert_eq!(linear.value_at(-1.0).x, 0.0);
        assert_eq!(linear.value_at(3.0).x, 10.0);
        let step = channel(Interpolation::Step, vec![0.0, 2.0], vec![0.0, 10.0]);
        assert_eq!(step.value_at(1.999).x, 0.0);
        assert_eq!(step.value_at(2.0).x, 10.0);
        // Zero tangents: a smoothstep between the keys, through the midpoint.
        let cubic = channel(
            Interpolation::CubicSpline,
            vec![0.0, 2.0],
            vec![0.0, 0.0, 0.0, 0.0, 10.0, 0.0],
        );
        assert!((cubic.value_at(1.0).x - 5.0).abs() < 1e-5);
        assert!(cubic.value_at(0.5).x < 2.5);
    }
}
