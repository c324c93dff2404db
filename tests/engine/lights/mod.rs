//! Spot and point lights on the GPU (lavapipe in CI): the Cornell box lit by a spot, a point and
//! all three kinds; point-light seams; a spot-lit plane's indirect irradiance against the CPU's
//! numerical integration (bounce_reference::spot_plane).

pub mod frames;
pub mod maps;
pub mod seams;
pub mod spot_plane;

use crate::common::receiver::{FLOOR_ALBEDO, HALF_SIDE, floor_and_receiver, receiver_irradiance};
use crate::common::{read, request, session};
use bounce::session::Session;
use bounce_gpu::ImageF32;
use bounce_reference::{
    AdaptiveOptions, LambertianPatch, Receiver, SpotSource, spot_plane_irradiance,
};
use bounce_scene::glam::{DVec3, Vec3};
use bounce_scene::{Light, PointLight, Scene, SpotLight, cube_face_uv, spot_falloff};

const PIPELINE: &str = "pipelines/rsm.ron";
const SPOT: &str = "assets/scenes/cornell_box_spot.ron";
const POINT: &str = "assets/scenes/cornell_box_point.ron";
const MIXED: &str = "assets/scenes/cornell_box_mixed.ron";
const SIZE: (u32, u32) = (160, 120);
/// The converged gather of every RSM texel (`whole`), on maps small enough to be quick.
const WHOLE: [&str; 2] = ["rsm.sampler=whole", "rsm.size=32"];

fn spot_of(s: &Session) -> SpotLight {
    s.scene
        .lights
        .iter()
        .find_map(|l| match l {
            Light::Spot(spot) => Some(spot.clone()),
            _ => None,
        })
        .expect("the scene has a spot light")
}

fn point_of(s: &Session) -> PointLight {
    s.scene
        .lights
        .iter()
        .find_map(|l| match l {
            Light::Point(point) => Some(point.clone()),
            _ => None,
        })
        .expect("the scene has a point light")
}

fn rgb(p: [f32; 4]) -> Vec3 {
    Vec3::new(p[0], p[1], p[2])
}

fn xyz(p: [f32; 4]) -> Vec3 {
    Vec3::new(p[0], p[1], p[2])
}

fn sum(p: [f32; 4]) -> f32 {
    p[0] + p[1] + p[2]
}
