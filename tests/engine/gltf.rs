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
/// convention of v = 0 at the image's bottom row; or the nearest texel's.
fn filtered(texture: &bounce_scene::TextureImage, uv: Vec2, nearest: bool) -> Vec3 {
    let (w, h) = (texture.width as i64, texture.height as i64);
    let x = uv.x * w as f32 - 0.5;
    let y = (1.0 - uv.y) * h as f32 - 0.5;
    if nearest {
        return texel_at(texture, (x + 0.5).floor() as i64, (y + 0.5).floor() as i64);
    }
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let texel = |i: i64, j: i64| texel_at(texture, i, j);
    let (x0, y0) = (x0 as i64, y0 as i64);
    let top = texel(x0, y0).lerp(texel(x0 + 1, y0), fx);
    let bottom = texel(x0, y0 + 1).lerp(texel(x0 + 1, y0 + 1), fx);
    top.lerp(bottom, fy)
}

/// Texel (i, j) (wrapped, rows from the top), linear.
fn texel_at(texture: &bounce_scene::TextureImage, i: i64, j: i64) -> Vec3 {
    let (w, h) = (i64::from(texture.width), i64::from(texture.height));
    let (i, j) = (i.rem_euclid(w) as usize, j.rem_euclid(h) as usize);
    let k = (j * w as usize + i) * 4;
    Vec3::from_array(std::array::from_fn(|c| {
        srgb_to_linear(texture.rgba8_srgb[k + c])
    }))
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
        // The box is minified at this size (256 texels a face over fewer pixels), so the
        // sampler's minification filter applies: the file's NEAREST_MIPMAP_LINEAR is nearest
        // (maps have no mipmaps).
        let expected = Vec3::from(m.albedo) * filtered(texture, uv, m.sampling.min_nearest);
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

/// The Cornell box glTF with a second, small instance of its mesh (a "crate" 0.15 of its size)
/// whose node the file's animation moves LINEARly across the floor, 200 mm in 2 s, with a STEP
/// quarter turn at 1 s.
fn animated_cornell(dir: &std::path::Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string(crate::common::repo("assets/cornell_box_open.gltf"))
        .expect("the shipped glTF");
    let mut json: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let floats = |v: &[f32]| -> Vec<u8> { v.iter().flat_map(|x| x.to_le_bytes()).collect() };
    // A second buffer, a file beside it: times, translations, rotations.
    let quarter = glam::Quat::from_rotation_y(std::f32::consts::FRAC_PI_2).to_array();
    let mut bin = floats(&[0.0, 1.0, 2.0]);
    bin.extend(floats(&[
        150.0, 5.0, 150.0, 250.0, 5.0, 150.0, 350.0, 5.0, 150.0,
    ]));
    bin.extend(floats(&[[0.0, 0.0, 0.0, 1.0], quarter, quarter].concat()));
    let views = json["bufferViews"].as_array().expect("views").len();
    let accessors = json["accessors"].as_array().expect("accessors").len();
    for (offset, length) in [(0, 12), (12, 36), (48, 48)] {
        json["bufferViews"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!(
            {"buffer": 1, "byteOffset": offset, "byteLength": length}));
    }
    for (k, ty, count) in [(0, "SCALAR", 3), (1, "VEC3", 3), (2, "VEC4", 3)] {
        let mut accessor = serde_json::json!({"bufferView": views + k, "componentType": 5126,
            "count": count, "type": ty});
        if k == 0 {
            accessor["min"] = serde_json::json!([0.0]);
            accessor["max"] = serde_json::json!([2.0]);
        }
        json["accessors"].as_array_mut().unwrap().push(accessor);
    }
    std::fs::write(dir.join("animation.bin"), &bin).expect("write the keys");
    json["buffers"]
        .as_array_mut()
        .unwrap()
        .push(serde_json::json!(
        {"byteLength": bin.len(), "uri": "animation.bin"}));
    let node = json["nodes"].as_array().expect("nodes").len();
    json["nodes"]
        .as_array_mut()
        .unwrap()
        .push(serde_json::json!({"name": "crate", "mesh": 0, "scale": [0.15, 0.15, 0.15]}));
    json["scenes"][0]["nodes"]
        .as_array_mut()
        .unwrap()
        .push(serde_json::json!(node));
    json["animations"] = serde_json::json!([{
        "channels": [
            {"sampler": 0, "target": {"node": node, "path": "translation"}},
            {"sampler": 1, "target": {"node": node, "path": "rotation"}},
        ],
        "samplers": [
            {"input": accessors, "output": accessors + 1, "interpolation": "LINEAR"},
            {"input": accessors, "output": accessors + 2, "interpolation": "STEP"},
        ],
    }]);
    let path = dir.join("animated.gltf");
    std::fs::write(&path, json.to_string()).expect("write the fixture");
    path
}

/// `--frames 3 --time-step 0.6` ends on the file's animation at 1.2 s, byte for byte what
/// `--time 1.2` renders (pipelines/rsm.ron: no history), and not the scene at rest.
fn an_animated_gltf_renders_its_keyframes_frame_by_frame() {
    let dir = scratch("gltf-animated");
    let scene = animated_cornell(&dir);
    let scene = scene.to_str().expect("utf-8");
    let run = |extra: &[&str], name: &str| {
        let out = dir.join(name);
        let mut args = vec!["--scene", scene, "--pipeline", "pipelines/rsm.ron"];
        args.extend_from_slice(extra);
        assert_ran(&render(&out, &args), name);
        std::fs::read(&out).expect("written")
    };
    let stepped = run(&["--frames", "3", "--time-step", "0.6"], "stepped.exr");
    let at = run(&["--time", "1.2"], "at.exr");
    let rest = run(&[], "rest.exr");
    assert_eq!(
        stepped, at,
        "frame 2 of steps of 0.6 s is the file's animation at 1.2 s"
    );
    assert_ne!(stepped, rest, "the crate moved");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The buffer both test files below lay out the same way, two quads of four vertices: each
/// quad's positions (with their `min` and `max`), the shared normals and texture coordinates and
/// six u16 indices, in that order in `uri` (188 bytes); `json` gets its accessors, views and buffer.
fn two_quads_buffer(json: &mut serde_json::Value, bounds: [([f32; 3], [f32; 3]); 2], uri: &str) {
    let view = |offset: usize, length: usize| serde_json::json!({"buffer": 0, "byteOffset": offset, "byteLength": length});
    let positions = |k: usize| {
        serde_json::json!({"bufferView": k, "componentType": 5126, "count": 4, "type": "VEC3",
            "min": bounds[k].0, "max": bounds[k].1})
    };
    json["accessors"] = serde_json::json!([
        positions(0),
        positions(1),
        {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 3, "componentType": 5126, "count": 4, "type": "VEC2"},
        {"bufferView": 4, "componentType": 5123, "count": 6, "type": "SCALAR"},
    ]);
    json["bufferViews"] = serde_json::json!([
        view(0, 48),
        view(48, 48),
        view(96, 48),
        view(144, 32),
        view(176, 12)
    ]);
    json["buffers"] = serde_json::json!([{"byteLength": 188, "uri": uri}]);
}

/// A masked leaf over a floor, lit straight down: a 1 m² quad at y = 1 whose 4x1 albedo map is
/// transparent on its left half (alpha 0, 0, 1, 1 along x, MASK with cutoff 0.5), over a floor
/// at y = 0. Written as a .gltf with its buffer and its PNG beside it.
fn masked_leaf(dir: &std::path::Path) -> std::path::PathBuf {
    let quad = |y: f32, half: f32| -> Vec<f32> {
        [
            [-half, y, half],
            [half, y, half],
            [half, y, -half],
            [-half, y, -half],
        ]
        .concat()
    };
    let floats = |v: &[f32]| -> Vec<u8> { v.iter().flat_map(|x| x.to_le_bytes()).collect() };
    let mut bin = floats(&quad(0.0, 2.0));
    bin.extend(floats(&quad(1.0, 1.0)));
    bin.extend(floats(&[[0.0, 1.0, 0.0]; 4].concat()));
    bin.extend(floats(&[0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]));
    bin.extend([0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()));
    std::fs::write(dir.join("leaf.bin"), &bin).expect("write the buffer");
    let alpha = [0u8, 0, 255, 255];
    let texels: Vec<u8> = alpha.iter().flat_map(|&a| [40, 200, 40, a]).collect();
    image::RgbaImage::from_raw(4, 1, texels)
        .expect("4x1")
        .save(dir.join("leaf.png"))
        .expect("write the PNG");
    let json = serde_json::json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0, 1, 2]}],
        "nodes": [
            {"name": "floor", "mesh": 0},
            {"name": "leaf", "mesh": 1},
            {"name": "sun", "rotation": glam::Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2).to_array(),
             "extensions": {"KHR_lights_punctual": {"light": 0}}},
        ],
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"name": "sun", "type": "directional", "intensity": 683.0}]}},
        "cameras": [],
        "meshes": [
            {"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 2, "TEXCOORD_0": 3}, "indices": 4, "material": 0}]},
            {"primitives": [{"attributes": {"POSITION": 1, "NORMAL": 2, "TEXCOORD_0": 3}, "indices": 4, "material": 1}]},
        ],
        "materials": [
            {"name": "floor", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1.0]}},
            {"name": "leaf", "alphaMode": "MASK", "alphaCutoff": 0.5,
             "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}},
        ],
        "textures": [{"source": 0}],
        "images": [{"uri": "leaf.png"}],
    });
    let mut json = json;
    two_quads_buffer(
        &mut json,
        [
            ([-2.0, 0.0, -2.0], [2.0, 0.0, 2.0]),
            ([-1.0, 1.0, -1.0], [1.0, 1.0, 1.0]),
        ],
        "leaf.bin",
    );
    let path = dir.join("leaf.gltf");
    std::fs::write(&path, json.to_string()).expect("write the glTF");
    path
}

/// Where a point is, against the leaf's halves (away from the map's blurred texel edges and
/// its wrap at u = 0 and 1): `Some(true)` under its transparent half, `Some(false)` under its
/// opaque one.
fn under_the_hole(x: f32, z: f32) -> Option<bool> {
    if z.abs() > 0.7 {
        return None;
    }
    if (-0.7..-0.1).contains(&x) {
        Some(true)
    } else if (0.1..0.7).contains(&x) {
        Some(false)
    } else {
        None
    }
}

/// The masked leaf's transparent half is absent everywhere: the camera sees the floor through
/// it, its shadow on the floor has the hole, and the sun's RSM sees the floor through it; its
/// opaque half is there in all three.
fn a_masked_materials_holes_show_in_its_shadow_and_its_rsm() {
    let dir = scratch("gltf-mask");
    let mut scene = Scene::load(&masked_leaf(&dir)).expect("the leaf loads");
    assert!(scene.materials[1].alpha_cutoff.is_some());
    scene.camera = bounce_scene::Camera {
        position: Vec3::new(0.0, 4.0, 3.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_degrees: 50.0,
    };
    let s = session_of("pipelines/rsm.ron", scene);
    let (renderer, _) = s.render(&request(&s, SIZE, &[])).expect("the leaf renders");
    let position = read(&s, &renderer, "gbuffer.position");
    let direct = read(&s, &renderer, "direct");
    // (seen, lit) counts per half: the leaf's pixels, and the floor's lit and dark pixels.
    let mut leaf = [0usize; 2];
    let mut floor_lit = [0usize; 2];
    let mut floor_dark = [0usize; 2];
    for (p, d) in position.data.iter().zip(&direct.data) {
        let Some(hole) = (p[3] > 0.5).then(|| under_the_hole(p[0], p[2])).flatten() else {
            continue;
        };
        let k = usize::from(hole);
        if (p[1] - 1.0).abs() < 1e-3 {
            leaf[k] += 1;
        } else if p[1].abs() < 1e-3 {
            if d[0] > 0.05 {
                floor_lit[k] += 1;
            } else {
                floor_dark[k] += 1;
            }
        }
    }
    // Index 1: under the hole; 0: under the opaque half.
    assert_eq!(leaf[1], 0, "the camera sees no leaf in the hole");
    assert!(leaf[0] > 200, "the opaque half is seen: {leaf:?}");
    assert!(
        floor_lit[1] > 100 && floor_dark[1] == 0,
        "the hole's shadow is lit: {floor_lit:?} {floor_dark:?}"
    );
    let rsm = read(&s, &renderer, "rsm.sun.position");
    let mut rsm_heights = [[0usize; 2]; 2];
    for p in &rsm.data {
        let Some(hole) = (p[3] > 0.5).then(|| under_the_hole(p[0], p[2])).flatten() else {
            continue;
        };
        let on_leaf = (p[1] - 1.0).abs() < 1e-3;
        rsm_heights[usize::from(hole)][usize::from(on_leaf)] += 1;
    }
    // Under the hole the sun's map sees only the floor; under the opaque half only the leaf.
    assert!(
        rsm_heights[1][0] > 100 && rsm_heights[1][1] == 0,
        "{rsm_heights:?}"
    );
    assert!(
        rsm_heights[0][1] > 100 && rsm_heights[0][0] == 0,
        "{rsm_heights:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Two quads side by side, each with texture coordinates u = 0..2 across it on a 2x1 map (red,
/// green) sampled nearest: the left one's sampler repeats, the right one's clamps to the edge.
fn sampled_quads(dir: &std::path::Path) -> std::path::PathBuf {
    let quad = |x0: f32| -> Vec<f32> {
        [
            [x0, -1.0, 0.0],
            [x0 + 2.0, -1.0, 0.0],
            [x0 + 2.0, 1.0, 0.0],
            [x0, 1.0, 0.0],
        ]
        .concat()
    };
    let floats = |v: &[f32]| -> Vec<u8> { v.iter().flat_map(|x| x.to_le_bytes()).collect() };
    let mut bin = floats(&quad(-2.2));
    bin.extend(floats(&quad(0.2)));
    bin.extend(floats(&[[0.0, 0.0, 1.0]; 4].concat()));
    bin.extend(floats(&[0.0, 0.5, 2.0, 0.5, 2.0, 0.5, 0.0, 0.5]));
    bin.extend([0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()));
    std::fs::write(dir.join("quads.bin"), &bin).expect("write the buffer");
    image::RgbaImage::from_raw(2, 1, vec![255, 0, 0, 255, 0, 255, 0, 255])
        .expect("2x1")
        .save(dir.join("red_green.png"))
        .expect("write the PNG");
    let primitive = |position: usize, material: usize| {
        serde_json::json!({"primitives": [{"attributes": {"POSITION": position, "NORMAL": 2,
            "TEXCOORD_0": 3}, "indices": 4, "material": material}]})
    };
    let material = |texture: usize| serde_json::json!({"pbrMetallicRoughness": {"baseColorTexture": {"index": texture}}});
    let json = serde_json::json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"name": "repeat", "mesh": 0}, {"name": "clamp", "mesh": 1}],
        "meshes": [primitive(0, 0), primitive(1, 1)],
        "materials": [material(0), material(1)],
        "samplers": [
            {"magFilter": 9728, "minFilter": 9728, "wrapS": 10497, "wrapT": 10497},
            {"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071},
        ],
        "textures": [{"source": 0, "sampler": 0}, {"source": 0, "sampler": 1}],
        "images": [{"uri": "red_green.png"}],
    });
    let mut json = json;
    two_quads_buffer(
        &mut json,
        [
            ([-2.2, -1.0, 0.0], [-0.2, 1.0, 0.0]),
            ([0.2, -1.0, 0.0], [2.2, 1.0, 0.0]),
        ],
        "quads.bin",
    );
    let path = dir.join("quads.gltf");
    std::fs::write(&path, json.to_string()).expect("write the glTF");
    path
}

/// The texture's sampler is the file's: where u is 1.1..1.4 the repeating quad shows the map's
/// red texel and the clamping one its edge's green; nearest filtering gives the texels' pure
/// colours (linear would blend in the wrapped neighbour near the quads' edges).
fn a_textures_sampler_wraps_and_filters_as_the_file_says() {
    let dir = scratch("gltf-sampler");
    let mut scene = Scene::load(&sampled_quads(&dir)).expect("the quads load");
    scene.camera = bounce_scene::Camera {
        position: Vec3::new(0.0, 0.0, 6.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_degrees: 50.0,
    };
    let s = session_of("pipelines/rsm.ron", scene);
    let (renderer, _) = s.render(&request(&s, SIZE, &[])).expect("the quads render");
    let albedo = read(&s, &renderer, "gbuffer.albedo");
    let position = read(&s, &renderer, "gbuffer.position");
    // Per quad (0 repeat, 1 clamp): pixels at u in 1.1..1.4, red-dominated ones among them, and
    // pixels at u in 0.1..0.4 whose green is above 0.01 (not pure red).
    let (mut far, mut red, mut blended) = ([0usize; 2], [0usize; 2], [0usize; 2]);
    for (p, a) in position.data.iter().zip(&albedo.data) {
        if p[3] < 0.5 || p[1].abs() > 0.9 {
            continue;
        }
        let (k, left) = if p[0] < 0.0 { (0, -2.2) } else { (1, 0.2) };
        let u = p[0] - left;
        if (1.1..1.4).contains(&u) {
            far[k] += 1;
            red[k] += usize::from(a[0] > a[1]);
        }
        if (0.1..0.4).contains(&u) && a[1] > 0.01 {
            blended[k] += 1;
        }
    }
    assert!(far.iter().all(|&n| n > 50), "{far:?}");
    assert_eq!(
        red,
        [far[0], 0],
        "repeat shows red there, clamp green: {red:?} of {far:?}"
    );
    assert_eq!(blended, [0, 0], "nearest filtering blends nothing");
    let _ = std::fs::remove_dir_all(&dir);
}

tests!(Gpu: [
    a_textures_sampler_wraps_and_filters_as_the_file_says,
    a_masked_materials_holes_show_in_its_shadow_and_its_rsm,
    an_animated_gltf_renders_its_keyframes_frame_by_frame,
    the_gltf_cornell_box_renders_the_default_scene,
    box_textured_gbuffer_albedo_is_its_texture,
    render_draws_a_glb_and_refuses_a_broken_one,
]);
