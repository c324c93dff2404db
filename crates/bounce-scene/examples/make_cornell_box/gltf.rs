//! The open-topped Cornell box as a self-contained glTF 2.0 file (`cornell_box_open.gltf`): the
//! same triangles, normals and albedos as `cornell_box_open.obj` (the numbers go through the
//! same decimal text, so they are the same f32s), the default scene's camera as a perspective
//! camera and its sun as a `KHR_lights_punctual` directional light of 683 lux (bounce's
//! irradiance 1, see docs/scenes.md#gltf). Lengths are the data set's millimetres, as in the
//! OBJ, so the two scenes are the same scene.

use std::fmt::Write;

use glam::{DQuat, DVec3};

use crate::geometry::{self, MATERIALS};

/// The default scene's light direction (assets/scenes/cornell_box.ron), normalised on load.
pub const SUN_DIRECTION: [f64; 3] = [0.3, -1.0, -0.06];
pub const CAMERA_POSITION: [f64; 3] = [278.0, 273.0, -800.0];
pub const FOV_Y_DEGREES: f64 = 39.3;
/// 1 W/m² of bounce's irradiance, in lux (bounce divides by 683 lm/W).
pub const SUN_LUX: f64 = 683.0;

/// A number as the OBJ writes it, read back as f32 as the OBJ loader reads it.
fn as_obj_f32(x: f64, normal: bool) -> f32 {
    let text = if normal {
        format!("{:.6}", if x.abs() < 5e-7 { 0.0 } else { x })
    } else {
        format!("{x}")
    };
    text.parse().unwrap_or(0.0)
}

/// One primitive per material: every triangle with its own three vertices carrying its
/// geometric normal, as the OBJ's one `vn` per triangle gives, and u16 indices.
struct Primitive {
    material: usize,
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
}

fn primitives() -> Vec<Primitive> {
    let mut out: Vec<Primitive> = (0..MATERIALS.len())
        .map(|material| Primitive {
            material,
            positions: Vec::new(),
            normals: Vec::new(),
        })
        .collect();
    for group in geometry::groups(false) {
        let material = MATERIALS
            .iter()
            .position(|(name, _)| *name == group.material)
            .unwrap_or(0);
        for quad in &group.quads {
            for t in geometry::triangles(quad) {
                let n = geometry::triangle_normal(&t);
                for corner in t {
                    out[material]
                        .positions
                        .push(corner.map(|c| as_obj_f32(c, false)));
                    out[material]
                        .normals
                        .push([n.x, n.y, n.z].map(|c| as_obj_f32(c, true)));
                }
            }
        }
    }
    out.retain(|p| !p.positions.is_empty());
    out
}

fn floats(v: &[f32]) -> String {
    v.iter()
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The whole `.gltf` text.
// Whole: one JSON document written top to bottom; splitting it would only scatter it.
pub fn gltf_text() -> String {
    let primitives = primitives();
    let mut bin: Vec<u8> = Vec::new();
    let (mut views, mut accessors, mut prims) = (Vec::new(), Vec::new(), Vec::new());
    let mut view = |bin: &mut Vec<u8>, bytes: &[u8], target: u32| {
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        views.push(format!(
            "{{\"buffer\": 0, \"byteOffset\": {}, \"byteLength\": {}, \"target\": {target}}}",
            bin.len(),
            bytes.len()
        ));
        bin.extend_from_slice(bytes);
        views.len() - 1
    };
    for p in &primitives {
        let (min, max) = p.positions.iter().fold(
            ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]),
            |(lo, hi), v| {
                (
                    std::array::from_fn(|i| lo[i].min(v[i])),
                    std::array::from_fn(|i| hi[i].max(v[i])),
                )
            },
        );
        let le = |v: &[[f32; 3]]| -> Vec<u8> {
            v.iter().flatten().flat_map(|x| x.to_le_bytes()).collect()
        };
        let count = p.positions.len();
        let indices: Vec<u8> = (0..count as u16).flat_map(|i| i.to_le_bytes()).collect();
        let pv = view(&mut bin, &le(&p.positions), 34962);
        let nv = view(&mut bin, &le(&p.normals), 34962);
        let iv = view(&mut bin, &indices, 34963);
        let a = accessors.len();
        accessors.push(format!(
            "{{\"bufferView\": {pv}, \"componentType\": 5126, \"count\": {count}, \"type\": \
             \"VEC3\", \"min\": [{}], \"max\": [{}]}}",
            floats(&min),
            floats(&max)
        ));
        accessors.push(format!(
            "{{\"bufferView\": {nv}, \"componentType\": 5126, \"count\": {count}, \"type\": \"VEC3\"}}"
        ));
        accessors.push(format!(
            "{{\"bufferView\": {iv}, \"componentType\": 5123, \"count\": {count}, \"type\": \"SCALAR\"}}"
        ));
        prims.push(format!(
            "{{\"attributes\": {{\"POSITION\": {a}, \"NORMAL\": {}}}, \"indices\": {}, \
             \"material\": {}, \"mode\": 4}}",
            a + 1,
            a + 2,
            p.material
        ));
    }
    let materials: Vec<String> = MATERIALS
        .iter()
        .map(|(name, kd)| {
            let kd = kd.map(|c| as_obj_f32(c, false));
            format!(
                "{{\"name\": \"{name}\", \"pbrMetallicRoughness\": {{\"baseColorFactor\": [{}, \
                 1.0], \"metallicFactor\": 0.0, \"roughnessFactor\": 1.0}}}}",
                floats(&kd)
            )
        })
        .collect();
    let sun = DQuat::from_rotation_arc(DVec3::NEG_Z, DVec3::from(SUN_DIRECTION).normalize());
    let sun = sun.to_array().map(|c| c as f32);
    let mut out = String::new();
    let _ = write!(
        out,
        r#"{{
  "asset": {{"version": "2.0", "generator": "cargo run -p bounce-scene --example make_cornell_box (crates/bounce-scene/examples/make_cornell_box); edit the generator, not this file", "copyright": "Geometry and reflectances: Cornell University Program of Computer Graphics, measured Cornell box data, graphics.cornell.edu/online/box/data.html (units: mm, y up); open-topped, as cornell_box_open.obj"}},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {{"KHR_lights_punctual": {{"lights": [{{"name": "sun", "type": "directional", "color": [1.0, 1.0, 1.0], "intensity": {SUN_LUX:?}}}]}}}},
  "scene": 0,
  "scenes": [{{"name": "cornell_box_open", "nodes": [0, 1, 2]}}],
  "nodes": [
    {{"name": "box", "mesh": 0}},
    {{"name": "sun", "rotation": [{}], "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}},
    {{"name": "camera", "translation": [{}], "rotation": [0.0, 1.0, 0.0, 0.0], "camera": 0}}
  ],
  "cameras": [{{"type": "perspective", "perspective": {{"yfov": {:?}, "znear": 1.0}}}}],
  "meshes": [{{"name": "cornell_box_open", "primitives": [
    {}
  ]}}],
  "materials": [
    {}
  ],
  "accessors": [
    {}
  ],
  "bufferViews": [
    {}
  ],
  "buffers": [{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{}"}}]
}}
"#,
        floats(&sun),
        floats(&CAMERA_POSITION.map(|c| c as f32)),
        FOV_Y_DEGREES.to_radians() as f32,
        prims.join(",\n    "),
        materials.join(",\n    "),
        accessors.join(",\n    "),
        views.join(",\n    "),
        bin.len(),
        base64::encode(&bin)
    );
    out
}
