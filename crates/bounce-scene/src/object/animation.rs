//! How an object moves over time: the motion an animation gives at time `t` (seconds), applied
//! on top of the object's own transform with [`Transform::then`].
//!
//! Evaluation is in f64 where time is reduced (a phase, a loop), so that it stays finite and
//! periodic for every finite `t`, however large: `degrees_per_second * t` alone would overflow
//! f32 long before `t` does.

use glam::{Quat, Vec3};

use super::transform::Transform;

/// One pose of a [`Animation::Keyframes`] animation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Keyframe {
    /// Seconds; strictly increasing along the keys.
    pub time: f32,
    /// The motion at this time (an offset from the object's transform, see [`Transform::then`]);
    /// its scale is positive on every axis.
    pub motion: Transform,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Animation {
    /// Poses at given times: translation and scale interpolated linearly, rotation by slerp
    /// (the shorter way round, so consecutive keys should be under 180 degrees apart). Before
    /// the first key and, without `looping`, after the last, the nearest key holds; with
    /// `looping` the span from the first key to the last repeats (the last key should then
    /// equal the first for a seamless loop).
    Keyframes {
        /// At least one, times strictly increasing.
        keys: Vec<Keyframe>,
        looping: bool,
    },
    /// A turntable: rotation about `axis` (unit, world axes through the object's origin) at a
    /// constant rate; the motion at `t = 0` is none.
    Spin { axis: Vec3, degrees_per_second: f32 },
    /// Around a closed polygon at constant speed, one lap every `seconds_per_loop`, starting at
    /// the first point. The points are offsets from the object's translation, so a path whose
    /// first point is the origin starts where the object stands.
    Path {
        /// At least two.
        points: Vec<Vec3>,
        /// Positive.
        seconds_per_loop: f32,
    },
}

impl Animation {
    /// The motion at `t` seconds; a non-finite `t` is read as 0. Finite for every `t` when the
    /// animation's own numbers are (which the scene loader checks).
    pub fn motion_at(&self, t: f32) -> Transform {
        let t = if t.is_finite() { f64::from(t) } else { 0.0 };
        match self {
            Animation::Keyframes { keys, looping } => keyframes_at(keys, *looping, t),
            Animation::Spin {
                axis,
                degrees_per_second,
            } => {
                let degrees = (f64::from(*degrees_per_second) * t).rem_euclid(360.0);
                Transform {
                    rotation: Quat::from_axis_angle(*axis, (degrees as f32).to_radians()),
                    ..Transform::IDENTITY
                }
            }
            Animation::Path {
                points,
                seconds_per_loop,
            } => {
                let phase = (t / f64::from(*seconds_per_loop)).rem_euclid(1.0);
                Transform {
                    translation: along_closed_path(points, phase),
                    ..Transform::IDENTITY
                }
            }
        }
    }
}

fn keyframes_at(keys: &[Keyframe], looping: bool, t: f64) -> Transform {
    let (Some(first), Some(last)) = (keys.first(), keys.last()) else {
        return Transform::IDENTITY;
    };
    let (start, end) = (f64::from(first.time), f64::from(last.time));
    let span = end - start;
    let t = if looping && span > 0.0 {
        start + (t - start).rem_euclid(span)
    } else {
        t
    };
    if t <= start {
        return first.motion;
    }
    if t >= end {
        return last.motion;
    }
    // The first key after t; there is one, and one before it, since start < t < end.
    let next = keys.partition_point(|k| f64::from(k.time) <= t);
    let (Some(a), Some(b)) = (keys.get(next.wrapping_sub(1)), keys.get(next)) else {
        return last.motion;
    };
    let s = ((t - f64::from(a.time)) / (f64::from(b.time) - f64::from(a.time))).clamp(0.0, 1.0);
    let s = s as f32;
    Transform {
        translation: a.motion.translation.lerp(b.motion.translation, s),
        rotation: a.motion.rotation.slerp(b.motion.rotation, s).normalize(),
        scale: a.motion.scale.lerp(b.motion.scale, s),
    }
}

/// The point a fraction `phase` (in [0, 1)) of the way round the closed polygon, by length.
fn along_closed_path(points: &[Vec3], phase: f64) -> Vec3 {
    let Some(&first) = points.first() else {
        return Vec3::ZERO;
    };
    let segment = |i: usize| (points[i], points[(i + 1) % points.len()]);
    let lengths: Vec<f64> = (0..points.len())
        .map(|i| {
            let (a, b) = segment(i);
            f64::from(a.distance(b))
        })
        .collect();
    let total: f64 = lengths.iter().sum();
    if total.is_nan() || total <= 0.0 {
        return first;
    }
    let mut remaining = phase * total;
    for (i, &length) in lengths.iter().enumerate() {
        if remaining < length {
            let (a, b) = segment(i);
            return a.lerp(b, (remaining / length) as f32);
        }
        remaining -= length;
    }
    first
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    fn key(time: f32, translation: Vec3, degrees_y: f32, scale: f32) -> Keyframe {
        Keyframe {
            time,
            motion: Transform {
                translation,
                rotation: Quat::from_rotation_y(degrees_y.to_radians()),
                scale: Vec3::splat(scale),
            },
        }
    }

    fn two_keys(looping: bool) -> Animation {
        Animation::Keyframes {
            keys: vec![
                key(1.0, Vec3::ZERO, 0.0, 1.0),
                key(3.0, Vec3::new(100.0, 0.0, 0.0), 90.0, 2.0),
            ],
            looping,
        }
    }

    #[test]
    fn keyframes_hit_their_keys_and_interpolate_between() {
        let animation = two_keys(false);
        let at = |t| animation.motion_at(t);
        assert_eq!(at(1.0).translation, Vec3::ZERO);
        assert_eq!(at(3.0).translation, Vec3::new(100.0, 0.0, 0.0));
        assert_eq!(at(3.0).scale, Vec3::splat(2.0));
        let middle = at(2.0);
        assert!(
            middle
                .translation
                .abs_diff_eq(Vec3::new(50.0, 0.0, 0.0), 1e-4)
        );
        assert!(middle.scale.abs_diff_eq(Vec3::splat(1.5), 1e-6));
        // Slerp: halfway in angle, 45 degrees.
        let expected = Quat::from_rotation_y(45f32.to_radians());
        assert!(middle.rotation.abs_diff_eq(expected, 1e-6), "{middle:?}");
        // Held before the first key and after the last without a loop.
        assert_eq!(at(-10.0), at(1.0));
        assert_eq!(at(1e9), at(3.0));
    }

    #[test]
    fn looping_keyframes_repeat_from_the_first_key() {
        let animation = two_keys(true);
        let at = |t| animation.motion_at(t);
        for t in [1.5f32, 2.0, 2.75] {
            for laps in [1.0f32, 2.0, 7.0, -3.0] {
                let a = at(t);
                let b = at(t + 2.0 * laps);
                assert!(
                    a.translation.abs_diff_eq(b.translation, 1e-3)
                        && a.rotation.abs_diff_eq(b.rotation, 1e-5),
                    "t {t}, laps {laps}: {a:?} vs {b:?}"
                );
            }
        }
        // At the end of a lap it starts again.
        assert_eq!(at(5.0).translation, Vec3::ZERO);
    }

    #[test]
    fn one_key_holds_still_looping_or_not() {
        for looping in [false, true] {
            let animation = Animation::Keyframes {
                keys: vec![key(2.0, Vec3::X, 10.0, 3.0)],
                looping,
            };
            assert_eq!(animation.motion_at(0.0), animation.motion_at(100.0));
        }
    }

    #[test]
    fn spin_turns_once_per_period() {
        let spin = Animation::Spin {
            axis: Vec3::Y,
            degrees_per_second: 90.0,
        };
        let at = |t: f32| spin.motion_at(t).rotation;
        assert!(at(0.0).abs_diff_eq(Quat::IDENTITY, 1e-6));
        assert!(at(1.0).abs_diff_eq(Quat::from_rotation_y(90f32.to_radians()), 1e-6));
        // One turn takes 4 s: the same rotation (up to the quaternion's sign).
        for t in [0.3f32, 1.7, 123.0] {
            assert!(at(t).dot(at(t + 4.0)).abs() > 1.0 - 1e-5, "t {t}");
        }
        assert_eq!(spin.motion_at(10.0).translation, Vec3::ZERO);
    }

    #[test]
    fn path_goes_round_at_constant_speed() {
        // A 100 x 100 square: 400 long, one lap in 4 s, so 100 per second.
        let path = Animation::Path {
            points: vec![
                Vec3::ZERO,
                Vec3::new(100.0, 0.0, 0.0),
                Vec3::new(100.0, 0.0, 100.0),
                Vec3::new(0.0, 0.0, 100.0),
            ],
            seconds_per_loop: 4.0,
        };
        let at = |t| path.motion_at(t).translation;
        assert_eq!(at(0.0), Vec3::ZERO);
        assert!(at(0.5).abs_diff_eq(Vec3::new(50.0, 0.0, 0.0), 1e-3));
        assert!(at(1.5).abs_diff_eq(Vec3::new(100.0, 0.0, 50.0), 1e-3));
        assert!(at(3.5).abs_diff_eq(Vec3::new(0.0, 0.0, 50.0), 1e-3));
        assert!(at(4.0).abs_diff_eq(Vec3::ZERO, 1e-3));
        assert!(at(-1.0).abs_diff_eq(at(3.0), 1e-3));
    }

    fn finite_vec(range: f32) -> impl Strategy<Value = Vec3> {
        (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    fn animation() -> impl Strategy<Value = Animation> {
        let keys = prop::collection::vec(
            (
                0.01f32..10.0,
                finite_vec(1e6),
                -720f32..720.0,
                finite_vec(1e3),
                1e-3f32..1e3,
            ),
            1..6,
        );
        prop_oneof![
            (keys, any::<bool>()).prop_map(|(keys, looping)| {
                let mut time = -5.0;
                let keys = keys
                    .into_iter()
                    .map(|(dt, translation, degrees, axis, scale)| {
                        time += dt;
                        Keyframe {
                            time,
                            motion: Transform {
                                translation,
                                rotation: Quat::from_axis_angle(
                                    axis.try_normalize().unwrap_or(Vec3::Y),
                                    degrees.to_radians(),
                                ),
                                scale: Vec3::splat(scale),
                            },
                        }
                    })
                    .collect();
                Animation::Keyframes { keys, looping }
            }),
            (finite_vec(1.0), -1e6f32..1e6).prop_map(|(axis, rate)| Animation::Spin {
                axis: axis.try_normalize().unwrap_or(Vec3::Y),
                degrees_per_second: rate,
            }),
            (prop::collection::vec(finite_vec(1e6), 2..6), 1e-3f32..1e4).prop_map(
                |(points, seconds)| Animation::Path {
                    points,
                    seconds_per_loop: seconds,
                }
            ),
        ]
    }

    proptest! {
        /// Any finite time, however far from 0, gives a finite motion with a unit rotation,
        /// and evaluating twice gives the same bits.
        #[test]
        fn finite_and_deterministic_for_every_finite_time(
            animation in animation(),
            t in prop::num::f32::NORMAL | prop::num::f32::ZERO | prop::num::f32::SUBNORMAL,
        ) {
            let motion = animation.motion_at(t);
            prop_assert!(motion.is_finite(), "{:?} at {}: {:?}", animation, t, motion);
            prop_assert!((motion.rotation.length() - 1.0).abs() < 1e-4);
            prop_assert_eq!(motion, animation.motion_at(t));
        }
    }
}
