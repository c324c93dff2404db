//! The calibration scene of the GPU-against-closed-form tests: a lit square floor and, above its
//! centre, a small receiver facing down at it, seen from below and to the side.

use super::{read, repo, request, session_of};
use bounce_scene::glam::Vec3;
use bounce_scene::{Bounds, Camera, Draw, Light, Material, Mesh, Scene};

/// The receiver's albedo: 1, so its indirect radiance times pi is the irradiance it gets.
pub const RECEIVER_ALBEDO: f32 = 1.0;

/// The floor's half side: a square of side 2.
pub const HALF_SIDE: f32 = 1.0;
pub const FLOOR_ALBEDO: f32 = 0.5;
/// Half the side of the receiver: small, so the patch of the floor it hides from the light is
/// negligible against the tests' bounds (under the sun it is straight below it; under a spot lamp
/// the ray from the lamp through the receiver meets the floor 0.3 to 0.5 away, the patch's
/// half-side about 0.015); large enough for the camera's 100+ pixels.
pub const RECEIVER: f32 = 0.01;

/// Two horizontal squares: the floor ([`HALF_SIDE`], [`FLOOR_ALBEDO`], facing up) and the
/// receiver (half side [`RECEIVER`], at `height`, facing down), lit by `light`, with a camera at
/// `camera_x` on the x axis looking up at the receiver's face.
pub fn floor_and_receiver(height: f32, camera_x: f32, light: Light, source: &str) -> Scene {
    let (half_side, floor_albedo, receiver) = (HALF_SIDE, FLOOR_ALBEDO, RECEIVER);
    let (mut positions, mut normals) = (Vec::new(), Vec::new());
    quad(&mut positions, &mut normals, 0.0, half_side, 1.0);
    quad(&mut positions, &mut normals, height, receiver, -1.0);
    let count = positions.len() as u32;
    let mesh = Mesh {
        uvs: vec![[0.0, 0.0]; positions.len()],
        indices: (0..count).collect(),
        draws: vec![
            Draw {
                first_index: 0,
                index_count: 6,
                material: 0,
            },
            Draw {
                first_index: 6,
                index_count: 6,
                material: 1,
            },
        ],
        positions,
        normals,
    };
    let material = |name: &str, rho: f32| Material {
        name: name.to_owned(),
        albedo: [rho; 3],
        albedo_texture: None,
        alpha_cutoff: None,
        sampling: Default::default(),
    };
    let mut scene = Scene::from_mesh(
        repo(source),
        mesh,
        vec![
            material("floor", floor_albedo),
            material("receiver", RECEIVER_ALBEDO),
        ],
        // From below the receiver and to the side, looking up at its downward face.
        Camera {
            position: Vec3::new(camera_x, 0.3 * height, 0.0),
            target: Vec3::new(0.0, height, 0.0),
            up: Vec3::Y,
            fov_y_degrees: 2.0,
        },
        vec![light],
    )
    .expect("two squares make a scene");
    // The light is fitted to the whole floor and the receiver's height, whatever their sizes.
    scene.bounds = Some(Bounds::new(
        Vec3::new(-half_side, 0.0, -half_side),
        Vec3::new(half_side, height, half_side),
    ));
    scene
}

fn quad(positions: &mut Vec<[f32; 3]>, normals: &mut Vec<[f32; 3]>, y: f32, half: f32, n: f32) {
    for (x, z) in [
        (-half, -half),
        (half, -half),
        (half, half),
        (-half, -half),
        (half, half),
        (-half, half),
    ] {
        positions.push([x, y, z]);
        normals.push([0.0, n, 0.0]);
    }
}

/// The mean indirect irradiance on the receiver's face, on `pipelines/rsm.ron` with `sets`
/// applied at 48x48: its indirect radiance times pi (rho = 1, strength 1).
pub fn receiver_irradiance(scene: Scene, sets: &[&str]) -> f64 {
    let session = session_of("pipelines/rsm.ron", scene);
    let (renderer, _) = session
        .render(&request(&session, (48, 48), sets))
        .expect("frame renders");
    let normal = read(&session, &renderer, "gbuffer.normal");
    let position = read(&session, &renderer, "gbuffer.position");
    let indirect = read(&session, &renderer, "indirect");
    let receiver: Vec<usize> = (0..normal.data.len())
        .filter(|&i| position.data[i][3] > 0.5 && normal.data[i][1] < -0.9)
        .collect();
    assert!(
        receiver.len() > 20,
        "the camera sees only {} receiver pixels",
        receiver.len()
    );
    // L = rho / pi * E with the receiver's rho = 1 and strength 1.
    let sum: f64 = receiver
        .iter()
        .map(|&i| f64::from(indirect.data[i][0]) * std::f64::consts::PI)
        .sum();
    sum / receiver.len() as f64
}
