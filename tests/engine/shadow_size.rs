//! Shadow maps have their own resolution (`shadow.size_directional`, `_spot`, `_point`), apart
//! from the RSM's `rsm.size`:
//! - the shadow outline of a cube on a plane approaches its analytic outline as the shadow map
//!   grows (the cube's silhouette projected along the light onto the plane);
//! - the RSM's radiometry (the Light block's `texel_scale`, `texel_area`) follows the RSM's size,
//!   not the shadow map's: the indirect image does not change with the shadow map.

use bounce::session::Session;
use bounce_scene::glam::{Vec2, Vec3};
use bounce_scene::{Camera, DirectionalLight, Light, Scene};

/// A 4 x 4 ground at y = 0 with a unit cube standing in the middle.
const GROUND_AND_CUBE: &str = "\
v -2 0 -2\nv 2 0 -2\nv 2 0 2\nv -2 0 2\n\
v -0.5 0 -0.5\nv 0.5 0 -0.5\nv 0.5 0 0.5\nv -0.5 0 0.5\n\
v -0.5 1 -0.5\nv 0.5 1 -0.5\nv 0.5 1 0.5\nv -0.5 1 0.5\n\
f 1 3 2\nf 1 4 3\n\
f 5 6 10\nf 5 10 9\nf 6 7 11\nf 6 11 10\nf 7 8 12\nf 7 12 11\nf 8 5 9\nf 8 9 12\n\
f 9 10 11\nf 9 11 12\n";

/// The direction the light travels: 45 degrees of elevation, oblique to the cube's faces, so
/// the shadow is a hexagon with edges at several angles to the shadow map's texel grid.
const LIGHT: Vec3 = Vec3::new(0.6, -1.0, 0.35);
const SIZE: (u32, u32) = (256, 192);

/// The two tests build it at once: each in a folder of its own, or one removes the file while the
/// other reads it (an OBJ cut short loads without its ground).
fn scene() -> Scene {
    let dir = crate::common::scratch("shadow_size");
    let path = dir.join("ground_and_cube.obj");
    std::fs::write(&path, GROUND_AND_CUBE).expect("write the OBJ");
    let mut scene = Scene::load(&path).expect("the OBJ loads");
    let _ = std::fs::remove_dir_all(&dir);
    scene.lights = vec![Light::Directional(DirectionalLight {
        name: Some("sun".to_owned()),
        direction: LIGHT.normalize(),
        irradiance: Vec3::ONE,
        indirect: true,
    })];
    // From above and in front, the whole shadow in view.
    scene.camera = Camera {
        position: Vec3::new(0.3, 4.5, 3.0),
        target: Vec3::new(0.3, 0.0, 0.2),
        up: Vec3::Y,
        fov_y_degrees: 40.0,
    };
    scene
}

/// The convex hull (counter-clockwise) of `points`: Andrew's monotone chain.
fn convex_hull(mut points: Vec<Vec2>) -> Vec<Vec2> {
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let cross = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<Vec2> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Vec2>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// The analytic shadow on the plane y = 0: the cube's eight corners moved along the light onto
/// the plane, as (x, z); a convex body's shadow is the hull of its projected corners.
fn analytic_shadow() -> Vec<Vec2> {
    let d = LIGHT.normalize();
    let mut corners = Vec::new();
    for x in [-0.5f32, 0.5] {
        for y in [0.0f32, 1.0] {
            for z in [-0.5f32, 0.5] {
                let t = -y / d.y;
                let p = Vec3::new(x, y, z) + t * d;
                corners.push(Vec2::new(p.x, p.z));
            }
        }
    }
    convex_hull(corners)
}

/// Signed distance from `q` to the boundary of the convex counter-clockwise polygon: negative
/// inside.
fn signed_distance(polygon: &[Vec2], q: Vec2) -> f32 {
    let mut inside = true;
    let mut nearest = f32::INFINITY;
    for (i, &a) in polygon.iter().enumerate() {
        let b = polygon[(i + 1) % polygon.len()];
        let ab = b - a;
        if ab.perp_dot(q - a) < 0.0 {
            inside = false;
        }
        let t = ((q - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
        nearest = nearest.min((a + t * ab - q).length());
    }
    if inside { -nearest } else { nearest }
}

/// How the rendered shadow on the ground differs from the analytic one.
struct Outline {
    ground: usize,
    misclassified: usize,
    /// Mean distance of the misclassified pixels from the analytic outline, world units.
    mean_distance: f32,
}

fn outline(s: &Session, shadow_size: u32) -> Outline {
    let sets = [
        "rsm.enabled=false".to_owned(),
        format!("shadow.size_directional={shadow_size}"),
    ];
    let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
    let (renderer, _) = s
        .render(&crate::common::request(s, SIZE, &sets))
        .expect("the frame renders");
    let shadow = crate::common::read(s, &renderer, "shadow.sun.depth");
    assert_eq!((shadow.width, shadow.height), (shadow_size, shadow_size));
    let position = crate::common::read(s, &renderer, "gbuffer.position");
    let normal = crate::common::read(s, &renderer, "gbuffer.normal");
    let albedo = crate::common::read(s, &renderer, "gbuffer.albedo");
    let direct = crate::common::read(s, &renderer, "direct");
    let polygon = analytic_shadow();
    let w_l = -LIGHT.normalize();
    let (mut ground, mut misclassified, mut distance) = (0, 0, 0.0f32);
    for (i, &p) in position.data.iter().enumerate() {
        if p[3] < 0.5 || p[1].abs() > 1e-4 || normal.data[i][1] < 0.99 {
            continue;
        }
        ground += 1;
        // V from the direct light against the unshadowed rho/pi E_L cos.
        let unshadowed = albedo.data[i][0] / std::f32::consts::PI * w_l.y;
        let lit = direct.data[i][0] / unshadowed;
        let rendered_shadow = lit < 0.5;
        let q = Vec2::new(p[0], p[2]);
        let d = signed_distance(&polygon, q);
        if rendered_shadow != (d < 0.0) {
            misclassified += 1;
            distance += d.abs();
        }
    }
    Outline {
        ground,
        misclassified,
        mean_distance: distance / misclassified.max(1) as f32,
    }
}

fn the_shadow_outline_converges_to_the_analytic_one() {
    let s = crate::common::session_of("pipelines/rsm.ron", scene());
    let mut errors = Vec::new();
    for size in [128u32, 512, 2048] {
        let o = outline(&s, size);
        let fraction = o.misclassified as f32 / o.ground as f32;
        eprintln!(
            "shadow map {size}^2: {} of {} ground pixels misclassified ({:.3}%), mean distance \
             from the analytic outline {:.4} (cube side 1)",
            o.misclassified,
            o.ground,
            100.0 * fraction,
            o.mean_distance
        );
        assert!(o.ground > 10_000, "the ground fills the frame");
        errors.push(fraction);
    }
    assert!(
        errors[0] > errors[1] && errors[1] > errors[2],
        "the error does not shrink: {errors:?}"
    );
    // Measured on lavapipe: 109, 15 and 3 of 29821 ground pixels (0.37%, 0.050%, 0.010%), the
    // misclassified ones 0.019, 0.0041 and 0.0010 from the outline (about half a texel of each
    // map). The bound leaves 3x the finest, and fails at 512^2.
    assert!(errors[2] < 3e-4, "finest: {:?}", errors[2]);
}

/// The Light block's RSM fields come from the RSM's size whatever the shadow map's: the
/// indirect image (which multiplies the RSM by `texel_scale = E_L A_t`) is the same for a
/// shadow map 4 times smaller and 16 times larger than the RSM.
fn the_rsm_does_not_depend_on_the_shadow_map_size() {
    let s = crate::common::session_of("pipelines/rsm.ron", scene());
    let indirect = |shadow: u32| {
        let sets = [
            "rsm.size=64".to_owned(),
            format!("shadow.size_directional={shadow}"),
        ];
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let (renderer, _) = s
            .render(&crate::common::request(&s, (96, 72), &sets))
            .expect("the frame renders");
        crate::common::read(&s, &renderer, "indirect")
    };
    let (small, large) = (indirect(16), indirect(1024));
    let peak = small.data.iter().map(|p| p[0]).fold(0.0f32, f32::max);
    assert!(peak > 0.0, "no indirect light");
    assert_eq!(
        small.data, large.data,
        "the indirect light changed with the shadow map"
    );
}

tests!(Gpu: [
    the_shadow_outline_converges_to_the_analytic_one,
    the_rsm_does_not_depend_on_the_shadow_map_size,
]);
