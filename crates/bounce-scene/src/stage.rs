//! Staging a bare OBJ: a ground (a floor, or a floor with two walls) under the model, a camera in
//! front of it at a three-quarter view, and a light from the camera's side.
//!
//! A model alone in black has nothing to bounce its light onto, and one-bounce GI is invisible
//! on it: the floor is what receives the model's colour and its shadow, and what lights the
//! model's underside in turn. Scene files are never staged (they say what they want).
//!
//! Conventions: up is +Y; a z-up model is turned to y-up first, by the proper rotation
//! (x, y, z) -> (x, z, -y) (a z-up model's -Y front, as Blender writes it, becomes +Z). OBJ has
//! no "front": glTF and most exporters face +Z, the Stanford bunny faces -X. The camera stands
//! half-way between the two, so both are seen at three quarters from the front.

use glam::Vec3;

use crate::bounds::Bounds;
use crate::camera::Camera;
use crate::light::DirectionalLight;
use crate::material::Material;
use crate::mesh::{Draw, Mesh};
use crate::obj::LoadedObj;

/// What is built under and around the model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Stage {
    /// The model alone (still framed and lit as staged).
    None,
    /// A square floor under the model's bounds.
    #[default]
    Floor,
    /// The floor and two walls, at the back and on the right (seen from the camera): an open
    /// corner that the light reaches, so the walls' colours bleed onto the model.
    Box,
}

/// Which axis of the model's file is up.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum UpAxis {
    #[default]
    Y,
    Z,
}

/// How a bare OBJ is staged.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Staging {
    pub stage: Stage,
    pub up: UpAxis,
}

/// The camera's azimuth from +Z towards +X, and its elevation: 45 degrees from a +Z front and
/// from a -X front, a three-quarter view of either, a little from above so the floor around the
/// model shows.
pub const CAMERA_AZIMUTH_DEGREES: f32 = -45.0;
pub const CAMERA_ELEVATION_DEGREES: f32 = 20.0;
/// The direction towards the light: on the camera's side of the model, 30 degrees further
/// round than the camera so the shadow falls beside the model (not hidden behind it), and high
/// enough that the shadow stays short and on the floor.
pub const LIGHT_AZIMUTH_DEGREES: f32 = -75.0;
pub const LIGHT_ELEVATION_DEGREES: f32 = 50.0;
/// The vertical field of view (that of the Cornell box camera, as a bare OBJ had before).
pub const FOV_Y_DEGREES: f32 = 39.3;

/// Half the floor's side in radii of the model's bounding sphere: the shadow of a model of
/// height at most 2 radii, cast at 50 degrees of elevation, is at most 1.7 radii long, so it
/// stays on a floor reaching 2.2 radii from the centre. A larger floor would only spread the
/// light's maps over more area (coarser RSM and shadow texels on the model).
const FLOOR_HALF_SIDE_RADII: f32 = 2.2;
/// The walls' height in radii above the floor: above a model's top (at most 2 radii).
const WALL_HEIGHT_RADII: f32 = 2.2;
/// The camera's distance leaves this margin around the bounding sphere.
const FRAMING_MARGIN: f32 = 1.1;

/// A light grey floor and back wall (bright enough to carry a visible bounce, not white so
/// that they are told apart from a white model) and the Cornell box's red for the right wall.
pub const FLOOR_ALBEDO: [f32; 3] = [0.75, 0.75, 0.75];
pub const BACK_WALL_ALBEDO: [f32; 3] = [0.75, 0.75, 0.75];
pub const SIDE_WALL_ALBEDO: [f32; 3] = [0.63, 0.065, 0.05];

/// What staging gives a bare OBJ besides its geometry.
#[derive(Clone, Debug, PartialEq)]
pub struct Staged {
    pub camera: Camera,
    pub light: DirectionalLight,
}

/// A unit vector at `azimuth` from +Z towards +X and `elevation` above the XZ plane.
fn spherical(azimuth_degrees: f32, elevation_degrees: f32) -> Vec3 {
    let (sa, ca) = azimuth_degrees.to_radians().sin_cos();
    let (se, ce) = elevation_degrees.to_radians().sin_cos();
    Vec3::new(ce * sa, se, ce * ca)
}

/// Turns `obj` y-up (if it is z-up), adds the stage's geometry and materials, and returns the
/// camera and the light. An OBJ without triangles gets no stage (there is nothing to put it
/// under) and a valid camera and light.
pub fn stage(obj: &mut LoadedObj, staging: Staging) -> Staged {
    if staging.up == UpAxis::Z {
        turn_z_up_to_y_up(&mut obj.mesh);
        obj.bounds = mesh_bounds(&obj.mesh);
    }
    let light = DirectionalLight {
        name: Some("sun".to_owned()),
        direction: -spherical(LIGHT_AZIMUTH_DEGREES, LIGHT_ELEVATION_DEGREES),
        ..DirectionalLight::default_light()
    };
    let Some(model) = obj.bounds.filter(|b| b.is_finite()) else {
        return Staged {
            camera: Camera::framing(None, FOV_Y_DEGREES),
            light,
        };
    };
    let camera = three_quarter_camera(&model);
    if staging.stage != Stage::None {
        add_stage(obj, &model, staging.stage);
    }
    Staged { camera, light }
}

/// The stage alone, around a model already placed (a glTF's objects, whose bounds are
/// `model`): its geometry as a mesh of its own (`None` for [`Stage::None`] or no model), and
/// the camera and light [`stage`] gives.
pub fn stage_around(model: Option<Bounds>, stage_kind: Stage) -> (Option<LoadedObj>, Staged) {
    let mut obj = LoadedObj {
        mesh: Mesh::default(),
        materials: Vec::new(),
        stats: crate::mesh::LoadStats::default(),
        bounds: model,
    };
    let staged = stage(
        &mut obj,
        Staging {
            stage: stage_kind,
            up: UpAxis::Y,
        },
    );
    let geometry = (obj.mesh.triangle_count() > 0).then(|| {
        obj.bounds = obj.mesh.bounds();
        obj
    });
    (geometry, staged)
}

/// (x, y, z) -> (x, z, -y): a rotation (determinant +1, so windings and normals stay right)
/// taking +Z to +Y and -Y (a z-up model's front) to +Z.
fn turn_z_up_to_y_up(mesh: &mut Mesh) {
    let turn = |[x, y, z]: [f32; 3]| [x, z, -y];
    for p in &mut mesh.positions {
        *p = turn(*p);
    }
    for n in &mut mesh.normals {
        *n = turn(*n);
    }
}

/// Bounds of the vertices the triangles use, as the loader computes them.
fn mesh_bounds(mesh: &Mesh) -> Option<Bounds> {
    Bounds::from_points(
        mesh.indices
            .iter()
            .filter_map(|&i| mesh.positions.get(i as usize))
            .map(|&p| Vec3::from(p)),
    )
}

/// The radius of the bounding sphere, never 0 (a point-sized model still gets a stage).
fn radius(model: &Bounds) -> f32 {
    let r = model.diagonal() * 0.5;
    if r > 0.0 { r } else { 1.0 }
}

/// Looking at the model's centre from the front, at [`CAMERA_AZIMUTH_DEGREES`] and
/// [`CAMERA_ELEVATION_DEGREES`], far enough that the bounding sphere fits the vertical field of
/// view (and so the wider horizontal one).
pub fn three_quarter_camera(model: &Bounds) -> Camera {
    let centre = model.center();
    let distance = FRAMING_MARGIN * radius(model) / (FOV_Y_DEGREES.to_radians() * 0.5).sin();
    Camera {
        position: centre + spherical(CAMERA_AZIMUTH_DEGREES, CAMERA_ELEVATION_DEGREES) * distance,
        target: centre,
        up: Vec3::Y,
        fov_y_degrees: FOV_Y_DEGREES,
    }
}

/// One quad of the stage: its corners (counter-clockwise seen from the side `normal` faces)
/// and its material's index.
struct Quad {
    corners: [Vec3; 4],
    normal: Vec3,
    material: usize,
}

/// The stage's quads around `model` (the model's own bounds, before the stage).
fn stage_quads(model: &Bounds, stage: Stage, first_material: usize) -> Vec<Quad> {
    let r = radius(model);
    let s = FLOOR_HALF_SIDE_RADII * r;
    let c = model.center();
    let (x0, x1) = (c.x - s, c.x + s);
    let (z0, z1) = (c.z - s, c.z + s);
    let y0 = model.min.y;
    let y1 = y0 + WALL_HEIGHT_RADII * r;
    let mut quads = vec![Quad {
        corners: [
            Vec3::new(x0, y0, z1),
            Vec3::new(x1, y0, z1),
            Vec3::new(x1, y0, z0),
            Vec3::new(x0, y0, z0),
        ],
        normal: Vec3::Y,
        material: first_material,
    }];
    if stage == Stage::Box {
        quads.push(Quad {
            corners: [
                Vec3::new(x0, y0, z0),
                Vec3::new(x1, y0, z0),
                Vec3::new(x1, y1, z0),
                Vec3::new(x0, y1, z0),
            ],
            normal: Vec3::Z,
            material: first_material + 1,
        });
        quads.push(Quad {
            corners: [
                Vec3::new(x1, y0, z0),
                Vec3::new(x1, y0, z1),
                Vec3::new(x1, y1, z1),
                Vec3::new(x1, y1, z0),
            ],
            normal: -Vec3::X,
            material: first_material + 2,
        });
    }
    quads
}

fn stage_materials(stage: Stage) -> Vec<Material> {
    let material = |name: &str, albedo| Material {
        name: name.to_owned(),
        albedo,
        albedo_texture: None,
        alpha_cutoff: None,
        sampling: Default::default(),
    };
    let mut materials = vec![material("stage_floor", FLOOR_ALBEDO)];
    if stage == Stage::Box {
        materials.push(material("stage_back_wall", BACK_WALL_ALBEDO));
        materials.push(material("stage_side_wall", SIDE_WALL_ALBEDO));
    }
    materials
}

/// Appends the stage's quads (one draw each) and materials, and grows the bounds over them.
fn add_stage(obj: &mut LoadedObj, model: &Bounds, stage: Stage) {
    let quads = stage_quads(model, stage, obj.materials.len());
    obj.materials.extend(stage_materials(stage));
    let mesh = &mut obj.mesh;
    let mut bounds = *model;
    for quad in quads {
        // The loader has already refused meshes whose vertices do not fit u32 indices; four more
        // vertices past that limit are refused the same way (the stage is left out).
        let (Ok(base), Ok(first_index)) = (
            u32::try_from(mesh.positions.len()),
            u32::try_from(mesh.indices.len()),
        ) else {
            return;
        };
        if base.checked_add(4).is_none() {
            return;
        }
        for corner in quad.corners {
            mesh.positions.push(corner.to_array());
            mesh.normals.push(quad.normal.to_array());
            mesh.uvs.push([0.0, 0.0]);
            bounds.include(corner);
        }
        mesh.indices
            .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
        mesh.draws.push(Draw {
            first_index,
            index_count: 6,
            material: quad.material,
        });
    }
    obj.bounds = Some(bounds);
}

#[cfg(test)]
#[path = "stage_tests.rs"]
mod tests;
