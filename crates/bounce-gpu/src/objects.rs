//! The scene's objects as a renderer draws them: which mesh each places and where it stands,
//! this frame and the previous one.
//!
//! Every object is one instance: a row of the instance buffer with its model matrix, its normal
//! matrix and last frame's model matrix (lib/vertex.wgsl's `Instance`), so moving an object
//! writes 176 bytes instead of baking and uploading the world. What each pass sees of them is
//! [`crate::culling`]'s.

use crate::geometry::{SceneBuffers, buffer};
use crate::{Gpu, GpuError};
use bounce_scene::{Bounds, Material, Mesh, Scene, Transform};
use glam::{Mat4, Vec3};

/// A mesh the renderer draws, in its own space.
#[derive(Clone, Copy, Debug)]
pub struct GeometryMesh<'a> {
    pub mesh: &'a Mesh,
    /// Where this mesh's materials start in [`SceneGeometry::materials`] (its draws' material
    /// indices are relative to it).
    pub first_material: usize,
}

/// One object: a mesh (an index into [`SceneGeometry::meshes`]) and where it stands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    pub mesh: usize,
    pub transform: Transform,
}

/// What a renderer draws: each mesh once, and the objects that place them.
#[derive(Clone, Debug)]
pub struct SceneGeometry<'a> {
    pub meshes: Vec<GeometryMesh<'a>>,
    pub objects: Vec<Placement>,
    pub materials: &'a [Material],
}

impl<'a> SceneGeometry<'a> {
    /// One mesh in world space, drawn as it is (a mesh built in code; tests).
    pub fn single(mesh: &'a Mesh, materials: &'a [Material]) -> Self {
        SceneGeometry {
            meshes: vec![GeometryMesh {
                mesh,
                first_material: 0,
            }],
            objects: vec![Placement {
                mesh: 0,
                transform: Transform::IDENTITY,
            }],
            materials,
        }
    }

    /// The scene's mesh files and its objects where [`Scene::place_at`] placed them.
    pub fn of_scene(scene: &'a Scene) -> Self {
        Self::of_scene_at(scene, scene.time)
    }

    /// The scene's mesh files and its objects placed as at `t` seconds.
    pub fn of_scene_at(scene: &'a Scene, t: f32) -> Self {
        SceneGeometry {
            meshes: scene
                .meshes
                .iter()
                .map(|m| GeometryMesh {
                    mesh: &m.mesh,
                    first_material: m.first_material,
                })
                .collect(),
            objects: scene
                .objects
                .iter()
                .map(|o| Placement {
                    mesh: o.mesh,
                    transform: o.transform_at(t),
                })
                .collect(),
            materials: &scene.materials,
        }
    }

    /// Every object refers to a mesh there is, and stands somewhere finite.
    pub(crate) fn check(&self) -> Result<(), GpuError> {
        for (i, o) in self.objects.iter().enumerate() {
            if o.mesh >= self.meshes.len() {
                return Err(GpuError::Input(format!(
                    "object {i} draws mesh {}, but the scene has {} meshes",
                    o.mesh,
                    self.meshes.len()
                )));
            }
        }
        check_transforms(self.objects.iter().map(|o| &o.transform))
    }
}

fn check_transforms<'t>(transforms: impl Iterator<Item = &'t Transform>) -> Result<(), GpuError> {
    for (i, t) in transforms.enumerate() {
        if !t.is_finite() || t.scale.cmpeq(Vec3::ZERO).any() {
            return Err(GpuError::Input(format!(
                "object {i} has a transform that is not finite or scales an axis to zero \
                 ({t:?})"
            )));
        }
    }
    Ok(())
}

/// One row of the instance buffer: lib/vertex.wgsl's `Instance`, 11 vec4 columns.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct InstanceRow {
    model: [[f32; 4]; 4],
    normal: [[f32; 4]; 3],
    previous: [[f32; 4]; 4],
}

/// The bytes of one instance row.
pub(crate) const INSTANCE_STRIDE: u64 = std::mem::size_of::<InstanceRow>() as u64;

fn instance_row(current: &Transform, previous: &Transform) -> InstanceRow {
    let n = current.normal_matrix();
    let uniform = current.scale.x.abs() == current.scale.y.abs()
        && current.scale.y.abs() == current.scale.z.abs();
    InstanceRow {
        model: current.matrix().to_cols_array_2d(),
        normal: [
            n.x_axis.extend(if uniform { 0.0 } else { 1.0 }).to_array(),
            n.y_axis.extend(0.0).to_array(),
            n.z_axis.extend(0.0).to_array(),
        ],
        previous: previous.matrix().to_cols_array_2d(),
    }
}

/// An object's world bounds under `transform`: its mesh's box, corners transformed.
fn world_bounds(mesh: Option<Bounds>, transform: &Transform) -> Option<Bounds> {
    let b = mesh?;
    if transform.is_identity() {
        return Some(b);
    }
    let model: Mat4 = transform.matrix();
    Bounds::from_points(b.corners().map(|c| model.transform_point3(c)))
}

/// The objects of one renderer: their meshes, where they stand now and stood in the last frame
/// rendered, and the instance buffer that holds both.
pub(crate) struct Objects {
    /// Mesh index per object.
    pub meshes: Vec<usize>,
    /// Per mesh, its bounds in its own space.
    mesh_bounds: Vec<Option<Bounds>>,
    pub current: Vec<Transform>,
    /// Where the objects stood in the last frame rendered (`current` before the first).
    pub previous: Vec<Transform>,
    /// Per object, its world bounds now; `None` for a mesh without triangles (never drawn).
    pub bounds: Vec<Option<Bounds>>,
    pub instances: wgpu::Buffer,
    /// What the instance buffer holds: (previous, current) per object.
    written: Option<(Vec<Transform>, Vec<Transform>)>,
}

impl Objects {
    pub fn new(gpu: &Gpu, geometry: &SceneGeometry<'_>) -> Result<Objects, GpuError> {
        geometry.check()?;
        let current: Vec<Transform> = geometry.objects.iter().map(|o| o.transform).collect();
        let mesh_bounds: Vec<Option<Bounds>> =
            geometry.meshes.iter().map(|m| m.mesh.bounds()).collect();
        let meshes: Vec<usize> = geometry.objects.iter().map(|o| o.mesh).collect();
        let rows: Vec<InstanceRow> = current.iter().map(|t| instance_row(t, t)).collect();
        let instances = buffer(
            gpu,
            "instances",
            bytemuck::cast_slice(&rows),
            wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        );
        let bounds = meshes
            .iter()
            .zip(&current)
            .map(|(&m, t)| world_bounds(mesh_bounds[m], t))
            .collect();
        Ok(Objects {
            meshes,
            mesh_bounds,
            previous: current.clone(),
            written: Some((current.clone(), current.clone())),
            current,
            bounds,
            instances,
        })
    }

    /// Moves the objects (one transform per object, in order).
    pub fn set(&mut self, transforms: &[Transform]) -> Result<(), GpuError> {
        if transforms.len() != self.current.len() {
            return Err(GpuError::Input(format!(
                "{} transforms for {} objects",
                transforms.len(),
                self.current.len()
            )));
        }
        check_transforms(transforms.iter())?;
        for (i, t) in transforms.iter().enumerate() {
            if self.current[i] != *t {
                self.current[i] = *t;
                self.bounds[i] = world_bounds(self.mesh_bounds[self.meshes[i]], t);
            }
        }
        Ok(())
    }

    /// Writes the instance rows this frame draws with (now, and as in the last frame), if the
    /// buffer does not hold them already.
    pub fn upload(&mut self, gpu: &Gpu) {
        if self
            .written
            .as_ref()
            .is_some_and(|(p, c)| *p == self.previous && *c == self.current)
        {
            return;
        }
        let rows: Vec<InstanceRow> = self
            .current
            .iter()
            .zip(&self.previous)
            .map(|(c, p)| instance_row(c, p))
            .collect();
        if !rows.is_empty() {
            gpu.queue
                .write_buffer(&self.instances, 0, bytemuck::cast_slice(&rows));
        }
        self.written = Some((self.previous.clone(), self.current.clone()));
    }

    /// The frame was rendered: what stands now is what the next frame moved from.
    pub fn frame_done(&mut self) {
        if self.previous != self.current {
            self.previous.clone_from(&self.current);
        }
    }

    /// Whether any object stands elsewhere than in the last frame rendered: the frame clock's
    /// `objects_moved` ([`crate::history`]), which shortens the histories while objects move.
    pub fn moved(&self) -> bool {
        self.previous != self.current
    }

    /// Object `j`'s world bounds if it stood at `transform`.
    pub fn bounds_at(&self, j: usize, transform: &Transform) -> Option<Bounds> {
        let mesh = *self.meshes.get(j)?;
        world_bounds(*self.mesh_bounds.get(mesh)?, transform)
    }

    /// The world-space triangles of every object as they stand now (for the BVH).
    pub fn world_triangles(&self, scene: &SceneBuffers) -> Vec<[Vec3; 3]> {
        let mut out = Vec::new();
        for (&m, t) in self.meshes.iter().zip(&self.current) {
            let Some(mesh) = scene.meshes.get(m) else {
                continue;
            };
            let model = t.matrix();
            let identity = t.is_identity();
            let vertex = |i: u32| {
                let p = mesh
                    .cpu_positions
                    .get(i as usize)
                    .map_or(Vec3::NAN, |&p| Vec3::from_array(p));
                if identity {
                    p
                } else {
                    model.transform_point3(p)
                }
            };
            // A dangling index gives a NaN vertex, which the BVH skips like any non-finite
            // triangle.
            out.extend(
                mesh.cpu_indices
                    .chunks_exact(3)
                    .map(|t| [vertex(t[0]), vertex(t[1]), vertex(t[2])]),
            );
        }
        out
    }

    /// The number of triangles every object draws.
    pub fn triangle_count(&self, scene: &SceneBuffers) -> usize {
        self.meshes
            .iter()
            .filter_map(|&m| scene.meshes.get(m))
            .map(|m| m.triangles)
            .sum()
    }
}
