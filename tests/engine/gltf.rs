//! glTF scenes on the GPU: the glTF Cornell box renders the default scene's image with the
//! default pipeline (its light from the file); the BoxTextured sample's G-buffer albedo is its
//! decoded texture; `bounce render` draws a `.glb` and refuses a broken one with one line and
//! exit status 1. The loader's CPU tests are in crates/bounce-scene/tests/gltf_*.rs.

use crate::common::run::{assert_ran, assert_refused_writing_nothing, render};
use crate::common::{image4, read, request, scratch, session, session_of};
use bounce_reference::{mean_rgb, relative_rmse};
use bounce_scene::{Scene, srgb_to_linear};
use glam::{Vec2, Vec3};

const SIZE: (u32, u32) = (160, 120);
const BOX_TEXTURED: &str = "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";

/// The golden tests' tolerance: the same shaders on the same device agree up to float
/// reordering.
const GOLDEN_TOLERANCE: f64 = 0.01;

fn the_gltf_cornell_box_renders_the_default_scene() {
    let obj = session("pipelines/converge.ron", "assets/scenes/cornell_box.ron");
    let gltf = session("pipelines/converge.ron", "assets/cornell_box_open.gltf");
    let (a, _) = obj
        .render(&request(&obj, SIZE, &[]))
        .expect("the OBJ scene renders");
    let (b, _) = gltf
        .render(&request(&gltf, SIZE, &[]))
        .expect("the glTF renders");
    for name in ["hdr", "direct", "indirect.lowres"] {
        let reference = image4(read(&obj, &a, name));
        let image = image4(read(&gltf, &b, name));
        let everything = vec![true; image.data.len()];
        let mean = mean_rgb(&image, &everything).expect("non-empty");
        assert!(
            mean.iter().all(|c| *c > 1e-4),
            "`{name}` is black: {mean:?}"
        );
        let error = relative_rmse(&image, &reference, &everything).expect("same size");
        assert!(
            error < GOLDEN_TOLERANCE,
            "`{name}`: the glTF box is {error:.4} from the OBJ scene"
        );
    }
}

fn box_textured() -> Scene {
    let path = std::path::Path::new(BOX_TEXTURED);
    assert!(
        path.exists(),
        "{BOX_TEXTURED} is missing: install the Debian package assimp-testmodels (scripts/test.sh does)"
    );
    Scene::load(path).expect("the sample loads")
}

/// The texture's linear albedo at `uv`, filtered bilinearly with repeat addressing as the GPU's
/// sampler does (in linear space: an sRGB texture decodes before it filters), with bounce's
/// convention of v = 0 at the image's bottom row.
fn bilinear(texture: &bounce_scene::TextureImage, uv: Vec2) -> Vec3 {
    let (w, h) = (texture.width as i64, texture.height as i64);
    let x = uv.x * w as f32 - 0.5;
    let y = (1.0 - uv.y) * h as f32 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let texel = |i: i64, j: i64| {
        let (i, j) = (i.rem_euclid(w) as usize, j.rem_euclid(h) as usize);
        let k = (j * w as usize + i) * 4;
        Vec3::from_array(std::array::from_fn(|c| {
            srgb_to_linear(texture.rgba8_srgb[k + c])
        }))
    };
    let (x0, y0) = (x0 as i64, y0 as i64);
    let top = texel(x0, y0).lerp(texel(x0 + 1, y0), fx);
    let bottom = texel(x0, y0 + 1).lerp(texel(x0 + 1, y0 + 1), fx);
    top.lerp(bottom, fy)
}

/// The texture coordinates of the world point `p` on the scene's triangles (the one it lies on).
fn uv_at(scene: &Scene, p: Vec3) -> Option<(Vec2, usize)> {
    let m = &scene.mesh;
    scene.mesh.triangles().find_map(|(t, material)| {
        let [a, b, c] = t.map(|i| Vec3::from(m.positions[i as usize]));
        let n = (b - a).cross(c - a);
        if (p - a).dot(n.normalize()).abs() > 1e-3 {
            return None;
        }
        let area = n.length();
        let wa = (c - b).cross(p - b).dot(n) / (area * area);
        let wb = (a - c).cross(p - c).dot(n) / (area * area);
        let wc = 1.0 - wa - wb;
        if wa.min(wb).min(wc) < -1e-3 {
            return None;
        }
        let uv = |i: u32| Vec2::from(m.uvs[i as usize]);
        Some((uv(t[0]) * wa + uv(t[1]) * wb + uv(t[2]) * wc, material))
    })
}

fn box_textured_gbuffer_albedo_is_its_texture() {
    let scene = box_textured();
    let s = session_of("pipelines/rsm.ron", scene);
    let (renderer, _) = s
        .render(&request(&s, SIZE, &[]))
        .expect("the sample renders");
    let albedo = read(&s, &renderer, "gbuffer.albedo");
    let position = read(&s, &renderer, "gbuffer.position");
    let (mut errors, mut colours) = (Vec::new(), Vec::new());
    for (i, p) in position.data.iter().enumerate() {
        if p[3] < 0.5 {
            continue;
        }
        let Some((uv, material)) = uv_at(&s.scene, Vec3::new(p[0], p[1], p[2])) else {
            continue;
        };
        let m = &s.scene.materials[material];
        let texture = m.albedo_texture.as_ref().expect("the box is textured");
        let expected = Vec3::from(m.albedo) * bilinear(texture, uv);
        let got = Vec3::new(albedo.data[i][0], albedo.data[i][1], albedo.data[i][2]);
        errors.push((got - expected).abs().max_element());
        colours.push(expected);
    }
    assert!(errors.len() > 2000, "{} box pixels", errors.len());
    // The texture is not one colour (a missing texture, a white one, would pass otherwise).
    let spread = colours
        .iter()
        .fold(0.0f32, |m, c| m.max((*c - colours[0]).abs().max_element()));
    assert!(spread > 0.3, "the expected albedos hardly vary: {spread}");
    errors.sort_by(f32::total_cmp);
    let median = errors[errors.len() / 2];
    let p95 = errors[errors.len() * 95 / 100];
    // The albedo target is 16-bit float and the texture 8-bit: a few thousandths (measured
    // figures in docs/tests.md). A texture upside down is 0.7 off at the median.
    eprintln!(
        "albedo error: median {median}, 95th percentile {p95}, {} pixels",
        errors.len()
    );
    assert!(
        median < 0.005 && p95 < 0.02,
        "median {median}, 95th percentile {p95}"
    );
}

fn render_draws_a_glb_and_refuses_a_broken_one() {
    let dir = scratch("gltf-cli");
    let out = dir.join("box.png");
    let ran = render(&out, &["--scene", BOX_TEXTURED, "--stage", "box"]);
    assert_ran(&ran, "a staged .glb");
    let image = image::open(&out).expect("a PNG").into_rgb8();
    assert!(image.pixels().any(|p| p.0 != [0, 0, 0]), "not black");
    let broken = dir.join("broken.gltf");
    std::fs::write(&broken, "{\"asset\": {\"version\": \"2.0\"}, \"scene\": 4}").unwrap();
    let out = dir.join("broken.png");
    let refused = render(&out, &["--scene", broken.to_str().unwrap()]);
    assert_refused_writing_nothing(&refused, &out, "a broken glTF", &["broken.gltf#/scene"]);
    let up = render(&out, &["--scene", BOX_TEXTURED, "--up", "z"]);
    assert_refused_writing_nothing(&up, &out, "--up on a glTF", &["glTF is y-up"]);
    let _ = std::fs::remove_dir_all(&dir);
}

tests!(Gpu: [
    the_gltf_cornell_box_renders_the_default_scene,
    box_textured_gbuffer_albedo_is_its_texture,
    render_draws_a_glb_and_refuses_a_broken_one,
]);
