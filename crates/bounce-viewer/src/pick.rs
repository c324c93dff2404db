//! Picking: the ray through a point of the scene view and the nearest object it hits, by exact
//! ray-triangle intersection against each object's triangles as placed. Pure CPU, no egui: the
//! viewer's gestures ([`crate::object_drag`]) and their unit tests share it.
//!
//! The ray is made from the same camera, aspect and depth range the renderer's projection uses
//! (the inverse of [`Camera::view_projection`]), so what it hits is what the pixel shows; it
//! starts on the near plane, because what lies in front of it is clipped from the picture.

use bounce_scene::glam::{Vec2, Vec3};
use bounce_scene::{Bounds, Camera, Mesh, Scene, Transform};

/// A half-line: `origin + t * direction` for `t >= 0`, the direction unit length (so `t` is a
/// distance in world units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub direction: Vec3,
}

impl Ray {
    /// `None` when either is not finite or the direction is zero: nothing downstream sees NaN.
    pub fn new(origin: Vec3, direction: Vec3) -> Option<Ray> {
        let direction = direction.try_normalize()?;
        origin.is_finite().then_some(Ray { origin, direction })
    }

    /// Through the point `uv` of the image (0..1 from the top-left corner, as the scene view
    /// shows it; outside that range is allowed, a drag may leave the view) of a camera rendering
    /// at `aspect` with the depth range fitted to `bounds`.
    pub fn through_image(
        camera: &Camera,
        aspect: f32,
        bounds: Option<&Bounds>,
        uv: Vec2,
    ) -> Option<Ray> {
        if camera.validate().is_err() || !uv.is_finite() {
            return None;
        }
        let inverse = camera.view_projection(aspect, bounds).inverse();
        if !inverse.is_finite() {
            return None;
        }
        // WebGPU's clip space: y up, depth 0 at the near plane and 1 at the far one.
        let ndc = Vec2::new(2.0 * uv.x - 1.0, 1.0 - 2.0 * uv.y);
        let near = inverse.project_point3(ndc.extend(0.0));
        let far = inverse.project_point3(ndc.extend(1.0));
        Ray::new(near, far - near)
    }

    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.direction * t
    }

    /// Where the ray meets the plane through `point` with normal `normal`, if it does so in
    /// front of its origin.
    pub fn meets_plane(&self, point: Vec3, normal: Vec3) -> Option<Vec3> {
        let facing = self.direction.dot(normal);
        // Nearly parallel rays meet the plane far away or not at all: not a place to put a thing.
        if facing.is_nan() || facing.abs() <= 1e-6 {
            return None;
        }
        let t = (point - self.origin).dot(normal) / facing;
        let hit = self.at(t);
        (t >= 0.0 && hit.is_finite()).then_some(hit)
    }
}

/// One placed mesh to pick from.
#[derive(Debug, Clone, Copy)]
pub struct Target<'a> {
    pub mesh: &'a Mesh,
    /// Of `mesh`, in its own space; `None` for a mesh with no triangles (never hit).
    pub bounds: Option<Bounds>,
    pub transform: Transform,
}

/// The nearest hit: which target, how far along the ray and where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    pub index: usize,
    pub distance: f32,
    pub point: Vec3,
}

/// The nearest of `targets` along `ray`, both faces of a triangle counting (a wall seen from
/// behind is still in the way).
pub fn nearest(targets: &[Target<'_>], ray: &Ray) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    for (index, target) in targets.iter().enumerate() {
        let Some(bounds) = target.bounds else {
            continue;
        };
        let world = world_bounds(&bounds, target);
        // Cheap rejection first: a bunny is 69 000 triangles.
        let Some(entry) = world.and_then(|b| enters(ray, &b)) else {
            continue;
        };
        if best.is_some_and(|b| entry > b.distance) {
            continue;
        }
        let inverse = target.transform.matrix().inverse();
        if !inverse.is_finite() {
            continue;
        }
        // In the mesh's own space the ray is no longer unit length, but an affine map keeps
        // the parameter: t there is the same point, and the same world distance, as t here.
        let origin = inverse.transform_point3(ray.origin);
        let direction = inverse.transform_vector3(ray.direction);
        if let Some(t) = nearest_triangle(target.mesh, origin, direction)
            && best.is_none_or(|b| t < b.distance)
        {
            best = Some(Hit {
                index,
                distance: t,
                point: ray.at(t),
            });
        }
    }
    best
}

/// The scene's objects as [`nearest`] takes them, placed as at `time` seconds; the hit's index
/// is the object's in `scene.objects`.
pub fn scene_targets(scene: &Scene, time: f32) -> Vec<Target<'_>> {
    scene
        .objects
        .iter()
        .filter_map(|o| {
            let mesh = scene.meshes.get(o.mesh)?;
            Some(Target {
                mesh: &mesh.mesh,
                bounds: mesh.bounds,
                transform: o.transform_at(time),
            })
        })
        .collect()
}

/// The box around the transformed corners, padded a little so that a flat mesh or a triangle
/// on the box's face is not lost to the corners' rounding. `None` when not finite.
fn world_bounds(bounds: &Bounds, target: &Target<'_>) -> Option<Bounds> {
    let matrix = target.transform.matrix();
    let mut world = Bounds::from_points(bounds.corners().map(|c| matrix.transform_point3(c)))?;
    let pad = Vec3::splat(1e-4 * world.diagonal() + 1e-6);
    world = Bounds::new(world.min - pad, world.max + pad);
    (world.min.is_finite() && world.max.is_finite()).then_some(world)
}

/// The distance at which the ray enters the box (0 when it starts inside), if it meets it.
fn enters(ray: &Ray, bounds: &Bounds) -> Option<f32> {
    let (mut t_in, mut t_out) = (0.0f32, f32::INFINITY);
    for axis in 0..3 {
        let (o, d) = (ray.origin[axis], ray.direction[axis]);
        let (lo, hi) = (bounds.min[axis], bounds.max[axis]);
        if d == 0.0 {
            // Parallel to this slab: inside it everywhere or nowhere (no 0 * inf = NaN here).
            if o < lo || o > hi {
                return None;
            }
            continue;
        }
        let (a, b) = ((lo - o) / d, (hi - o) / d);
        t_in = t_in.max(a.min(b));
        t_out = t_out.min(a.max(b));
    }
    (t_in <= t_out).then_some(t_in)
}

/// The nearest triangle of `mesh` along `origin + t * direction`, `t >= 0`.
fn nearest_triangle(mesh: &Mesh, origin: Vec3, direction: Vec3) -> Option<f32> {
    let vertex = |i: u32| mesh.positions.get(i as usize).map(|&p| Vec3::from(p));
    let mut best: Option<f32> = None;
    for tri in mesh.indices.chunks_exact(3) {
        let (Some(a), Some(b), Some(c)) = (vertex(tri[0]), vertex(tri[1]), vertex(tri[2])) else {
            continue;
        };
        if let Some(t) = triangle(origin, direction, a, b, c)
            && best.is_none_or(|best| t < best)
        {
            best = Some(t);
        }
    }
    best
}

/// Möller-Trumbore, two-sided. Every test is written so that NaN fails it.
fn triangle(origin: Vec3, direction: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<f32> {
    let (e1, e2) = (b - a, c - a);
    let p = direction.cross(e2);
    let det = e1.dot(p);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let s = origin - a;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = direction.dot(q) * inv;
    if !(v >= 0.0 && u + v <= 1.0) {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t >= 0.0 && t.is_finite()).then_some(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use bounce_scene::glam::Quat;

    /// A unit cube centred on the origin, 12 triangles.
    fn cube() -> Mesh {
        let mut positions = Vec::new();
        for i in 0..8 {
            let bit = |k: u32| if i & (1 << k) != 0 { 0.5 } else { -0.5 };
            positions.push([bit(0), bit(1), bit(2)]);
        }
        // Two triangles per face, as corner indices (x bit 0, y bit 1, z bit 2).
        let faces = [
            [0, 2, 6, 4],
            [1, 5, 7, 3],
            [0, 4, 5, 1],
            [2, 3, 7, 6],
            [0, 1, 3, 2],
            [4, 6, 7, 5],
        ];
        let indices = faces
            .iter()
            .flat_map(|f| [f[0], f[1], f[2], f[0], f[2], f[3]])
            .collect();
        Mesh {
            normals: vec![[0.0, 1.0, 0.0]; 8],
            uvs: vec![[0.0, 0.0]; 8],
            positions,
            indices,
            draws: Vec::new(),
        }
    }

    fn unit_bounds() -> Option<Bounds> {
        Some(Bounds::new(Vec3::splat(-0.5), Vec3::splat(0.5)))
    }

    fn at(mesh: &Mesh, translation: Vec3, scale: f32) -> Target<'_> {
        Target {
            mesh,
            bounds: unit_bounds(),
            transform: Transform {
                translation,
                rotation: Quat::from_rotation_y(0.3),
                scale: Vec3::splat(scale),
            },
        }
    }

    fn camera() -> Camera {
        Camera {
            position: Vec3::new(0.0, 0.0, -10.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y_degrees: 40.0,
        }
    }

    #[test]
    fn a_ray_through_the_image_centre_picks_the_object_there() {
        let cube = cube();
        let targets = [
            at(&cube, Vec3::new(5.0, 0.0, 0.0), 1.0),
            at(&cube, Vec3::ZERO, 2.0),
        ];
        let bounds = Bounds::new(Vec3::splat(-6.0), Vec3::splat(6.0));
        let ray =
            Ray::through_image(&camera(), 1.5, Some(&bounds), Vec2::splat(0.5)).expect("a ray");
        assert!(ray.direction.abs_diff_eq(Vec3::Z, 1e-5), "{ray:?}");
        let hit = nearest(&targets, &ray).expect("a hit");
        assert_eq!(hit.index, 1);
        // The front face of the turned cube of side 2 lies a little over 1 before its centre.
        assert!(hit.point.z > -1.5 && hit.point.z < -0.9, "{hit:?}");
        assert!((hit.distance - ray.origin.distance(hit.point)).abs() < 1e-3);
    }

    #[test]
    fn the_nearest_of_two_along_the_ray_wins_in_either_order() {
        let cube = cube();
        let near = at(&cube, Vec3::new(0.0, 0.0, -3.0), 1.0);
        let far = at(&cube, Vec3::new(0.0, 0.0, 3.0), 1.0);
        let ray = Ray::new(Vec3::new(0.1, 0.1, -10.0), Vec3::Z).expect("a ray");
        assert_eq!(nearest(&[near, far], &ray).map(|h| h.index), Some(0));
        assert_eq!(nearest(&[far, near], &ray).map(|h| h.index), Some(1));
        // From between them, looking back: the one behind the origin does not count.
        let back = Ray::new(Vec3::ZERO, -Vec3::Z).expect("a ray");
        let hit = nearest(&[near, far], &back).expect("a hit");
        assert_eq!(hit.index, 0);
        assert!(hit.point.z < -2.0);
    }

    #[test]
    fn a_miss_picks_nothing() {
        let cube = cube();
        let targets = [at(&cube, Vec3::ZERO, 1.0)];
        let beside = Ray::new(Vec3::new(2.0, 0.0, -10.0), Vec3::Z).expect("a ray");
        assert_eq!(nearest(&targets, &beside), None);
        let away = Ray::new(Vec3::new(0.0, 0.0, -10.0), -Vec3::Z).expect("a ray");
        assert_eq!(nearest(&targets, &away), None);
        // Through the corner of the image: the small cube at the centre is not there.
        let corner = Ray::through_image(&camera(), 1.0, None, Vec2::new(0.02, 0.02));
        assert_eq!(nearest(&targets, &corner.expect("a ray")), None);
        assert_eq!(nearest(&[], &beside), None);
    }

    #[test]
    fn degenerate_input_picks_nothing_and_never_panics() {
        let cube = cube();
        assert_eq!(Ray::new(Vec3::ZERO, Vec3::ZERO), None);
        assert_eq!(Ray::new(Vec3::NAN, Vec3::Z), None);
        assert_eq!(Ray::new(Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 1.0)), None);
        assert_eq!(Ray::new(Vec3::splat(f32::INFINITY), Vec3::Z), None);
        let nan_uv = Vec2::new(f32::NAN, 0.5);
        assert_eq!(Ray::through_image(&camera(), 1.0, None, nan_uv), None);
        let blind = Camera {
            target: camera().position,
            ..camera()
        };
        assert_eq!(
            Ray::through_image(&blind, 1.0, None, Vec2::splat(0.5)),
            None
        );
        // Odd aspects are the projection's to tame; the ray stays finite.
        for aspect in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            let ray = Ray::through_image(&camera(), aspect, None, Vec2::splat(0.5));
            assert!(ray.is_some_and(|r| r.direction.is_finite()), "{aspect}");
        }
        let ray = Ray::new(Vec3::new(0.0, 0.0, -10.0), Vec3::Z).expect("a ray");
        // A NaN vertex, an index past the end, a zero-area triangle and a mesh without bounds.
        let mut broken = cube.clone();
        broken.positions[0] = [f32::NAN; 3];
        broken.indices.extend([0, 1, 99, 2, 2, 2]);
        let flat = Mesh {
            positions: vec![[0.0; 3]; 3],
            indices: vec![0, 1, 2],
            ..Mesh::default()
        };
        let targets = [
            Target {
                bounds: None,
                ..at(&cube, Vec3::ZERO, 1.0)
            },
            Target {
                bounds: Some(Bounds::new(Vec3::ZERO, Vec3::ZERO)),
                ..at(&flat, Vec3::ZERO, 1.0)
            },
            Target {
                bounds: Some(Bounds::new(Vec3::splat(f32::NAN), Vec3::splat(f32::NAN))),
                ..at(&cube, Vec3::ZERO, 1.0)
            },
        ];
        assert_eq!(nearest(&targets, &ray), None);
        // The NaN corner's triangles fail every test; the others still hit, nothing panics.
        let hit = nearest(&[at(&broken, Vec3::ZERO, 1.0)], &ray);
        assert!(hit.is_none_or(|h| h.point.is_finite()), "{hit:?}");
        let squashed = Target {
            transform: Transform {
                scale: Vec3::new(1.0, 0.0, 1.0),
                ..Transform::IDENTITY
            },
            ..at(&cube, Vec3::ZERO, 1.0)
        };
        let _ = nearest(&[squashed], &ray);
        assert_eq!(ray.meets_plane(Vec3::ZERO, Vec3::X), None, "parallel");
        assert_eq!(ray.meets_plane(Vec3::splat(f32::NAN), Vec3::Z), None);
    }

    /// What a drag relies on: a point moved in the plane through it parallel to the image, to
    /// where another pixel's ray meets that plane, is seen at that pixel.
    #[test]
    fn the_point_moved_in_the_image_plane_stays_under_the_cursor() {
        let camera = Camera {
            position: Vec3::new(3.0, 4.0, -9.0),
            ..camera()
        };
        let (aspect, bounds) = (1.6, Bounds::new(Vec3::splat(-5.0), Vec3::splat(5.0)));
        let through = |uv| Ray::through_image(&camera, aspect, Some(&bounds), uv).expect("ray");
        let grabbed = through(Vec2::new(0.4, 0.6)).at(11.0);
        let to = Vec2::new(0.7, 0.2);
        let moved = through(to)
            .meets_plane(grabbed, camera.forward())
            .expect("meets");
        let clip = camera
            .view_projection(aspect, Some(&bounds))
            .project_point3(moved);
        let seen = Vec2::new(0.5 * (clip.x + 1.0), 0.5 * (1.0 - clip.y));
        assert!(seen.abs_diff_eq(to, 1e-4), "{seen} against {to}");
        let depth = |p: Vec3| (p - camera.position).dot(camera.forward());
        assert!((depth(moved) - depth(grabbed)).abs() < 1e-3);
    }

    #[test]
    fn the_shipped_bunny_scene_picks_the_bunny_and_the_box() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../assets/scenes/cornell_box_bunny.ron");
        let scene = Scene::load(&path).expect("the shipped scene loads");
        let targets = scene_targets(&scene, 0.0);
        let name = |uv: Vec2| {
            let ray = Ray::through_image(&scene.camera, 1.0, scene.bounds.as_ref(), uv)?;
            nearest(&targets, &ray).map(|h| scene.objects[h.index].name.as_str())
        };
        // The bunny's middle, (420, 77, 135) in the world, as the camera sees it.
        let vp = scene.camera.view_projection(1.0, scene.bounds.as_ref());
        let clip = vp.project_point3(Vec3::new(420.0, 77.0, 135.0));
        let bunny = Vec2::new(0.5 * (clip.x + 1.0), 0.5 * (1.0 - clip.y));
        assert_eq!(name(bunny), Some("bunny"), "at {bunny}");
        assert_eq!(name(Vec2::new(0.5, 0.3)), Some("box"), "the back wall");
        // The top rows look in through the open front and out through the open top.
        assert_eq!(name(Vec2::new(0.5, 0.02)), None, "over the back wall");
    }
}
