//! glTF fixtures built in code: a document (serde_json) and its one binary buffer, written as a
//! `.gltf` with a `data:` URI or as a `.glb`.

use serde_json::{Value, json};
use std::path::{Path, PathBuf};

pub struct GltfFixture {
    pub json: Value,
    pub bin: Vec<u8>,
}

fn push(list: &mut Value, item: Value) -> usize {
    let list = list.as_array_mut().expect("a JSON array");
    list.push(item);
    list.len() - 1
}

impl Default for GltfFixture {
    fn default() -> Self {
        Self::new()
    }
}

impl GltfFixture {
    pub fn new() -> Self {
        GltfFixture {
            json: json!({
                "asset": {"version": "2.0"},
                "scene": 0,
                "scenes": [{"nodes": []}],
                "nodes": [], "meshes": [], "accessors": [], "bufferViews": [],
            }),
            bin: Vec::new(),
        }
    }

    pub fn view(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        push(
            &mut self.json["bufferViews"],
            json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len()}),
        )
    }

    /// A float accessor of `ty` ("VEC3", ...); POSITION-style min/max for VEC3.
    pub fn floats(&mut self, data: &[f32], ty: &str) -> usize {
        let width = match ty {
            "SCALAR" => 1,
            "VEC2" => 2,
            "VEC3" => 3,
            _ => 4,
        };
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&bytes);
        let mut accessor = json!({"bufferView": view, "componentType": 5126,
            "count": data.len() / width, "type": ty});
        if ty == "VEC3" {
            let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
            for v in data.chunks(3) {
                for i in 0..3 {
                    if v[i].is_finite() {
                        lo[i] = lo[i].min(v[i]);
                        hi[i] = hi[i].max(v[i]);
                    }
                }
            }
            accessor["min"] = json!(lo);
            accessor["max"] = json!(hi);
        }
        push(&mut self.json["accessors"], accessor)
    }

    pub fn indices(&mut self, data: &[u16]) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&bytes);
        push(
            &mut self.json["accessors"],
            json!({"bufferView": view, "componentType": 5123, "count": data.len(), "type": "SCALAR"}),
        )
    }

    /// A mesh of one primitive of `positions` (with `indices` and `normals` if given).
    pub fn mesh(
        &mut self,
        positions: &[[f32; 3]],
        indices: Option<&[u16]>,
        normals: Option<&[[f32; 3]]>,
    ) -> usize {
        let p = self.floats(&positions.concat(), "VEC3");
        let mut primitive = json!({"attributes": {"POSITION": p}});
        if let Some(normals) = normals {
            primitive["attributes"]["NORMAL"] = json!(self.floats(&normals.concat(), "VEC3"));
        }
        if let Some(indices) = indices {
            primitive["indices"] = json!(self.indices(indices));
        }
        push(&mut self.json["meshes"], json!({"primitives": [primitive]}))
    }

    /// Adds a node; a root node is listed in the scene.
    pub fn node(&mut self, node: Value, root: bool) -> usize {
        let index = push(&mut self.json["nodes"], node);
        if root {
            push(&mut self.json["scenes"][0]["nodes"], json!(index));
        }
        index
    }

    fn with_buffer(&self, uri: bool) -> Value {
        let mut json = self.json.clone();
        let mut buffer = json!({"byteLength": self.bin.len()});
        if uri {
            buffer["uri"] = json!(format!(
                "data:application/octet-stream;base64,{}",
                base64::encode(&self.bin)
            ));
        }
        json["buffers"] = json!([buffer]);
        json
    }

    /// The document with its buffer as a `data:` URI (for tests that then break it).
    pub fn with_short_buffer(&self) -> Value {
        self.with_buffer(true)
    }

    pub fn gltf_text(&self) -> String {
        serde_json::to_string_pretty(&self.with_buffer(true)).expect("JSON")
    }

    pub fn glb(&self) -> Vec<u8> {
        let mut json = serde_json::to_vec(&self.with_buffer(false)).expect("JSON");
        while !json.len().is_multiple_of(4) {
            json.push(b' ');
        }
        let mut bin = self.bin.clone();
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let total = 12 + 8 + json.len() + 8 + bin.len();
        let mut out = Vec::new();
        out.extend_from_slice(b"glTF");
        out.extend_from_slice(&2u32.to_le_bytes());
        out.extend_from_slice(&(total as u32).to_le_bytes());
        out.extend_from_slice(&(json.len() as u32).to_le_bytes());
        out.extend_from_slice(b"JSON");
        out.extend_from_slice(&json);
        out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&bin);
        out
    }

    /// Writes the fixture into `dir` as `name` (`.glb` binary, else `.gltf` text).
    pub fn write(&self, dir: &Path, name: &str) -> PathBuf {
        let path = dir.join(name);
        if name.ends_with(".glb") {
            std::fs::write(&path, self.glb()).expect("write a fixture");
        } else {
            std::fs::write(&path, self.gltf_text()).expect("write a fixture");
        }
        path
    }
}

/// One triangle in the z = 0 plane, facing +z (counter-clockwise seen from +z).
pub const TRIANGLE: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

/// The Debian package `assimp-testmodels`' glTF 2.0 samples (scripts/test.sh installs it).
pub fn sample(path: &str) -> PathBuf {
    let path = Path::new("/usr/share/assimp/models/glTF2").join(path);
    assert!(
        path.exists(),
        "{} is missing: install the Debian package assimp-testmodels (scripts/test.sh does)",
        path.display()
    );
    path
}
