//! Bad glTF input: each case is one error naming the file and the JSON pointer (or accessor)
//! of what is wrong, never a panic; non-triangle primitives are skipped with one warning; and a
//! fuzz test over mutated GLB bytes (deterministic, a few seconds) finds no panic.

mod common;

use bounce_scene::Scene;
use common::gltf::{GltfFixture, TRIANGLE};
use common::temp_dir;
use serde_json::json;
use std::path::Path;

fn triangle() -> GltfFixture {
    let mut g = GltfFixture::new();
    g.mesh(&TRIANGLE, Some(&[0, 1, 2]), None);
    g.node(json!({"mesh": 0}), true);
    g
}

/// Loads `g` written as `name` and returns the error's message, which must start with the
/// file's path and contain each of `expected`.
fn error_of(g: &GltfFixture, name: &str, expected: &[&str]) -> String {
    let dir = temp_dir("gltf-errors");
    let path = g.write(&dir, name);
    error_at(&path, expected)
}

fn error_at(path: &Path, expected: &[&str]) -> String {
    let message = match Scene::load(path) {
        Ok(_) => panic!("{} loaded", path.display()),
        Err(e) => e.to_string(),
    };
    assert!(
        message.starts_with(&path.display().to_string()),
        "names the file: {message}"
    );
    for part in expected {
        assert!(message.contains(part), "{part:?} in {message}");
    }
    assert_eq!(message.lines().count(), 1, "one line: {message}");
    message
}

#[test]
fn malformed_json_is_one_error_with_its_line() {
    let dir = temp_dir("gltf-json");
    let path = dir.join("bad.gltf");
    std::fs::write(&path, "{\"asset\": {\"version\": \"2.0\"},\n \"nodes\": [}").unwrap();
    error_at(&path, &["malformed glTF JSON", "line 2"]);
}

#[test]
fn a_missing_or_short_buffer_is_named() {
    let g = triangle();
    let mut missing = GltfFixture {
        json: g.json.clone(),
        bin: g.bin.clone(),
    };
    missing.json["buffers"] = json!([{"byteLength": 40, "uri": "nowhere.bin"}]);
    let dir = temp_dir("gltf-missing");
    let path = dir.join("missing.gltf");
    std::fs::write(&path, missing.json.to_string()).unwrap();
    error_at(&path, &["#/buffers/0: cannot read", "nowhere.bin"]);

    let mut short = triangle();
    short.json["buffers"] = json!([]);
    let mut json = short.with_short_buffer();
    json["buffers"][0]["byteLength"] = json!(short.bin.len() + 100);
    let path = dir.join("short.gltf");
    std::fs::write(&path, json.to_string()).unwrap();
    error_at(&path, &["#/buffers/0", "shorter than its byteLength"]);
}

#[test]
fn an_accessor_past_its_buffer_view_is_named() {
    let mut g = triangle();
    g.json["accessors"][0]["count"] = json!(30);
    error_of(&g, "range.glb", &["#/accessors/0", "30 elements need"]);
    let mut g = triangle();
    g.json["bufferViews"][0]["byteLength"] = json!(10_000);
    error_of(
        &g,
        "view.glb",
        &["#/bufferViews/0", "past the end of buffer 0"],
    );
}

#[test]
fn an_accessor_of_the_wrong_type_is_named() {
    let mut g = triangle();
    g.json["accessors"][0]["type"] = json!("VEC2");
    error_of(&g, "type.glb", &["#/accessors/0", "POSITION must be Vec3"]);
    let mut g = triangle();
    g.json["accessors"][1]["componentType"] = json!(5126);
    error_of(
        &g,
        "indices.glb",
        &["#/accessors/1", "indices must be Scalar of unsigned"],
    );
}

#[test]
fn indices_past_the_vertex_count_are_named() {
    let mut g = GltfFixture::new();
    g.mesh(&TRIANGLE, Some(&[0, 1, 7]), None);
    g.node(json!({"mesh": 0}), true);
    error_of(
        &g,
        "indices.glb",
        &[
            "#/meshes/0/primitives/0/indices",
            "index 2 of accessor 1 is 7, past the primitive's 3 vertices",
        ],
    );
}

#[test]
fn a_required_extension_bounce_lacks_is_refused() {
    let mut g = triangle();
    g.json["extensionsUsed"] = json!(["KHR_draco_mesh_compression"]);
    g.json["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
    error_of(
        &g,
        "draco.glb",
        &[
            "#/extensionsRequired/0",
            "requires the extension KHR_draco_mesh_compression",
        ],
    );
}

#[test]
fn non_finite_positions_are_named() {
    let mut g = GltfFixture::new();
    let positions = [
        [0.0, 0.0, 0.0],
        [f32::NAN, 0.0, 0.0],
        [0.0, f32::INFINITY, 0.0],
    ];
    g.mesh(&positions, None, None);
    g.node(json!({"mesh": 0}), true);
    error_of(
        &g,
        "nan.glb",
        &["#/accessors/0", "POSITION 1 is not finite"],
    );
}

#[test]
fn a_texture_that_does_not_decode_is_named() {
    let mut g = triangle();
    g.json["images"] = json!([{"uri": "data:image/png;base64,bm90IGEgcG5n"}]);
    g.json["textures"] = json!([{"source": 0}]);
    g.json["materials"] = json!([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]);
    g.json["meshes"][0]["primitives"][0]["material"] = json!(0);
    error_of(
        &g,
        "texture.glb",
        &["#/images/0", "the image does not decode"],
    );
}

#[test]
fn a_broken_hierarchy_and_a_missing_scene_are_refused() {
    let mut g = triangle();
    g.json["nodes"][0]["children"] = json!([0]);
    error_of(&g, "cycle.glb", &["#/nodes/0", "reached twice"]);
    let mut g = triangle();
    g.json["scene"] = json!(3);
    error_of(&g, "scene.glb", &["#/scene", "invalid glTF"]);
}

#[test]
fn points_and_lines_are_skipped_with_one_warning() {
    let dir = temp_dir("gltf-lines");
    let mut g = triangle();
    let lines = json!({"attributes": {"POSITION": 0}, "mode": 1});
    let points = json!({"attributes": {"POSITION": 0}, "mode": 0});
    g.json["meshes"][0]["primitives"]
        .as_array_mut()
        .unwrap()
        .extend([lines, points]);
    let scene = Scene::load(&g.write(&dir, "lines.glb")).expect("the triangles load");
    assert_eq!(scene.mesh.triangle_count(), 1);
    let warnings: Vec<_> = scene
        .stats
        .warnings
        .iter()
        .filter(|w| w.contains("not triangles"))
        .collect();
    assert_eq!(warnings.len(), 1, "{:?}", scene.stats.warnings);
    assert!(warnings[0].contains("/meshes/0/primitives/1, /meshes/0/primitives/2"));
}

/// A deterministic xorshift, so the fuzz test's inputs are the same on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// A 2x2 PNG, encoded here.
fn png_2x2() -> Vec<u8> {
    let image = image::RgbaImage::from_raw(2, 2, vec![255; 16]).expect("2x2 RGBA");
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut bytes, image::ImageFormat::Png)
        .expect("PNG encodes");
    bytes.into_inner()
}

/// 3000 mutations of a GLB with two meshes, a hierarchy, a textured, masked material (its PNG
/// in the binary chunk, a sampler), a light, a camera and an animation: bytes overwritten, digits changed in the JSON, the file cut short.
/// Every load returns (an error names the file), none panics.
#[test]
fn mutated_glb_files_never_panic() {
    let dir = temp_dir("gltf-fuzz");
    let mut g = GltfFixture::new();
    g.mesh(&TRIANGLE, Some(&[0, 1, 2]), None);
    g.mesh(&TRIANGLE, None, Some(&[[0.0, 0.0, 1.0]; 3]));
    let times = g.floats(&[0.0, 1.0], "SCALAR");
    let moves = g.floats(&[0.0, 0.0, 0.0, 1.0, 2.0, 3.0], "VEC3");
    let child = g.node(json!({"mesh": 1, "scale": [1.0, -2.0, 1.0]}), false);
    g.node(
        json!({"mesh": 0, "children": [child], "translation": [1.0, 0.0, 0.0]}),
        true,
    );
    g.node(json!({"camera": 0, "translation": [0.0, 0.0, 5.0]}), true);
    g.node(
        json!({"extensions": {"KHR_lights_punctual": {"light": 0}}}),
        true,
    );
    g.json["cameras"] =
        json!([{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}]);
    g.json["extensionsUsed"] = json!(["KHR_lights_punctual"]);
    g.json["extensions"] = json!({"KHR_lights_punctual": {"lights": [{"type": "spot", "intensity": 50.0, "spot": {"outerConeAngle": 0.6}}]}});
    let uvs = g.floats(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0], "VEC2");
    g.json["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = json!(uvs);
    let png = g.view(&png_2x2());
    g.json["images"] = json!([{"bufferView": png, "mimeType": "image/png"}]);
    g.json["samplers"] = json!([{"wrapS": 33071}]);
    g.json["textures"] = json!([{"source": 0, "sampler": 0}]);
    g.json["materials"] = json!([{"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1.0],
        "baseColorTexture": {"index": 0}}, "alphaMode": "MASK", "alphaCutoff": 0.25}]);
    g.json["meshes"][0]["primitives"][0]["material"] = json!(0);
    g.json["animations"] = json!([{"channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
        "samplers": [{"input": times, "output": moves, "interpolation": "LINEAR"}]}]);
    let original = g.glb();
    Scene::load(&g.write(&dir, "original.glb")).expect("the unmutated file loads");
    let json_end = 20 + u32::from_le_bytes(original[12..16].try_into().unwrap()) as usize;
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let path = dir.join("mutated.glb");
    let (mut loaded, mut refused) = (0, 0);
    let rounds: usize = std::env::var("BOUNCE_FUZZ_ROUNDS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(3000);
    for round in 0..rounds {
        let mut bytes = original.clone();
        match round % 4 {
            // A digit in the JSON: counts, offsets, indices, enums.
            0 | 1 => {
                let digits: Vec<usize> = (20..json_end)
                    .filter(|&i| bytes[i].is_ascii_digit())
                    .collect();
                for _ in 0..1 + rng.below(3) {
                    let i = digits[rng.below(digits.len())];
                    bytes[i] = b"0123456789"[rng.below(10)];
                }
            }
            // Random bytes anywhere (the header, the chunks, the binary data).
            2 => {
                for _ in 0..1 + rng.below(4) {
                    let i = rng.below(bytes.len());
                    bytes[i] = rng.next() as u8;
                }
            }
            _ => bytes.truncate(rng.below(bytes.len())),
        }
        std::fs::write(&path, &bytes).unwrap();
        let result =
            std::panic::catch_unwind(|| Scene::load(&path).map(|s| s.mesh.triangle_count()));
        match result {
            Ok(Ok(_)) => loaded += 1,
            Ok(Err(e)) => {
                assert!(
                    e.to_string().starts_with(&path.display().to_string()),
                    "{e}"
                );
                refused += 1;
            }
            Err(_) => {
                let kept = dir.join(format!("panic{round}.glb"));
                std::fs::write(&kept, &bytes).unwrap();
                panic!("round {round} panicked (input kept as {})", kept.display());
            }
        }
    }
    // Both outcomes occur: the mutations reach past the parser.
    assert!(
        loaded > 100 && refused > 100,
        "{loaded} loaded, {refused} refused"
    );
}
