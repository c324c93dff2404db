//! Reading a glTF file into a validated document and its buffers: the JSON (or the GLB's JSON
//! chunk) parsed and checked by the `gltf` crate, the extensions it requires checked against
//! what bounce implements, and every buffer loaded (the GLB's BIN chunk, a `data:` URI, or a
//! file beside the glTF) and checked against its declared length.

use std::fs;
use std::path::Path;

use super::Fail;

/// The extensions bounce implements: a file that requires any other is refused, since drawing
/// it without the extension would be wrong (the specification's rule for `extensionsRequired`).
pub const SUPPORTED_EXTENSIONS: [&str; 1] = ["KHR_lights_punctual"];

/// A parsed, validated document with its buffers' bytes (`buffers[i]` for `/buffers/i`).
pub struct Loaded {
    pub document: ::gltf::Document,
    pub buffers: Vec<Vec<u8>>,
}

/// Reads, parses and validates `path` (a `.gltf` or a `.glb`, told apart by their contents).
pub fn read(path: &Path) -> Result<Loaded, Fail> {
    let bytes = fs::read(path).map_err(|e| Fail::file(format!("cannot read: {e}")))?;
    parse(&bytes, path.parent().unwrap_or(Path::new("")))
}

/// [`read`] on bytes already in memory; external buffers resolve against `dir`.
pub fn parse(bytes: &[u8], dir: &Path) -> Result<Loaded, Fail> {
    let ::gltf::Gltf { document, blob } =
        ::gltf::Gltf::from_slice_without_validation(bytes).map_err(parse_error)?;
    let root = document.into_json();
    for (i, name) in root.extensions_required.iter().enumerate() {
        if !SUPPORTED_EXTENSIONS.contains(&name.as_str()) {
            return Err(Fail::at(
                format!("/extensionsRequired/{i}"),
                format!(
                    "the file requires the extension {name}, which bounce does not support \
                     (it supports {})",
                    SUPPORTED_EXTENSIONS.join(", ")
                ),
            ));
        }
    }
    check_channels(&root)?;
    let document = ::gltf::Document::from_json(root).map_err(parse_error)?;
    let buffers = load_buffers(&document, blob, dir)?;
    Ok(Loaded { document, buffers })
}

/// The checks the gltf crate's validation leaves out or runs too late: 1.4 validates an
/// animation's samplers but not its channels' targets (whose node and path its accessors then
/// unwrap), reads a primitive's POSITION accessor before checking its index, and unwraps an
/// image's `mimeType` (or its `uri`) that it does not require.
fn check_channels(root: &::gltf::json::Root) -> Result<(), Fail> {
    use ::gltf::json::validation::Checked;
    for (i, image) in root.images.iter().enumerate() {
        let problem = match (&image.buffer_view, &image.mime_type, &image.uri) {
            (Some(_), None, _) => Some("an image in a buffer view must give its mimeType"),
            (None, _, None) => Some("an image must have a uri or a bufferView"),
            _ => None,
        };
        if let Some(problem) = problem {
            return Err(Fail::at(
                format!("/images/{i}"),
                format!("invalid glTF: {problem}"),
            ));
        }
    }
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let at = format!("/meshes/{m}/primitives/{p}");
            for (semantic, accessor) in &primitive.attributes {
                if accessor.value() >= root.accessors.len() {
                    let name = match semantic {
                        Checked::Valid(s) => s.to_string(),
                        Checked::Invalid => "?".into(),
                    };
                    return Err(Fail::at(
                        format!("{at}/attributes/{name}"),
                        format!(
                            "invalid glTF: accessor {} does not exist (there are {})",
                            accessor.value(),
                            root.accessors.len()
                        ),
                    ));
                }
            }
        }
    }
    for (a, animation) in root.animations.iter().enumerate() {
        for (c, channel) in animation.channels.iter().enumerate() {
            let at = format!("/animations/{a}/channels/{c}/target");
            let node = channel.target.node.value();
            if node >= root.nodes.len() {
                return Err(Fail::at(
                    format!("{at}/node"),
                    format!(
                        "invalid glTF: the channel targets node {node}, but there are {}",
                        root.nodes.len()
                    ),
                ));
            }
            if !matches!(channel.target.path, Checked::Valid(_)) {
                return Err(Fail::at(
                    format!("{at}/path"),
                    "invalid glTF: the path must be translation, rotation, scale or weights".into(),
                ));
            }
        }
    }
    Ok(())
}

/// The gltf crate's error as one line, at the JSON pointer of its first validation error.
fn parse_error(error: ::gltf::Error) -> Fail {
    match error {
        ::gltf::Error::Validation(errors) => {
            let count = errors.len();
            let Some((path, error)) = errors.into_iter().next() else {
                return Fail::file("the document does not validate".into());
            };
            let more = if count > 1 {
                format!(" (and {} more problems)", count - 1)
            } else {
                String::new()
            };
            Fail::at(
                json_pointer(path.as_str()),
                format!("invalid glTF: {}{more}", validation_reason(&error)),
            )
        }
        ::gltf::Error::Deserialize(e) => Fail::file(format!("malformed glTF JSON: {e}")),
        ::gltf::Error::Binary(e) => Fail::file(format!("malformed GLB: {e}")),
        other => Fail::file(format!("cannot read glTF: {other}")),
    }
}

fn validation_reason(error: &::gltf::json::validation::Error) -> &'static str {
    use ::gltf::json::validation::Error as E;
    match error {
        E::IndexOutOfBounds => "an index refers to an element that does not exist",
        E::Invalid => "an invalid value",
        E::Missing => "a required value is missing",
        E::Oversize => "a size or offset exceeds the system's limits",
        E::Unsupported => "a required extension is not supported",
    }
}

/// The gltf crate's path (`meshes[0].primitives[1].attributes["POSITION"]`) as a JSON pointer
/// (`/meshes/0/primitives/1/attributes/POSITION`, RFC 6901).
pub fn json_pointer(path: &str) -> String {
    let mut pointer = String::new();
    let mut token = String::new();
    let flush = |pointer: &mut String, token: &mut String| {
        if !token.is_empty() {
            pointer.push('/');
            pointer.push_str(&extension_name(token).replace('~', "~0").replace('/', "~1"));
            token.clear();
        }
    };
    // A value check is written `field = "value"`: the pointer ends at the field.
    let path = path.split(" = ").next().unwrap_or(path);
    for c in path.chars() {
        match c {
            '.' | '[' | ']' => flush(&mut pointer, &mut token),
            '"' => {}
            c => token.push(c),
        }
    }
    flush(&mut pointer, &mut token);
    pointer
}

/// The gltf crate names an extension's object by its Rust field (`khrLightsPunctual`); the
/// file's key is `KHR_lights_punctual`.
fn extension_name(token: &str) -> String {
    match token.strip_prefix("khr") {
        Some(rest) if rest.starts_with(|c: char| c.is_ascii_uppercase()) => {
            let mut name = String::from("KHR");
            for c in rest.chars() {
                if c.is_ascii_uppercase() {
                    name.push('_');
                    name.push(c.to_ascii_lowercase());
                } else {
                    name.push(c);
                }
            }
            name
        }
        _ => token.to_owned(),
    }
}

fn load_buffers(
    document: &::gltf::Document,
    mut blob: Option<Vec<u8>>,
    dir: &Path,
) -> Result<Vec<Vec<u8>>, Fail> {
    let mut buffers = Vec::new();
    for buffer in document.buffers() {
        let at = format!("/buffers/{}", buffer.index());
        let data = match buffer.source() {
            ::gltf::buffer::Source::Bin => blob.take().ok_or_else(|| {
                Fail::at(
                    at.clone(),
                    "refers to the GLB's binary chunk, which the file does not have".into(),
                )
            })?,
            ::gltf::buffer::Source::Uri(uri) => {
                read_uri(uri, dir).map_err(|reason| Fail::at(at.clone(), reason))?
            }
        };
        if data.len() < buffer.length() {
            return Err(Fail::at(
                at,
                format!(
                    "is {} bytes long, shorter than its byteLength {}",
                    data.len(),
                    buffer.length()
                ),
            ));
        }
        buffers.push(data);
    }
    Ok(buffers)
}

/// The bytes a buffer's or an image's URI names: a base64 `data:` URI, or a relative path
/// (percent-encoded) beside the glTF file.
pub fn read_uri(uri: &str, dir: &Path) -> Result<Vec<u8>, String> {
    if uri.starts_with("data:") {
        if !uri.contains(";base64,") {
            return Err("a data: URI that is not base64 is not supported".into());
        }
        return ::gltf::buffer::Data::from_source(::gltf::buffer::Source::Uri(uri), None)
            .map(|data| data.0)
            .map_err(|e| format!("cannot decode its data: URI: {e}"));
    }
    if uri.contains("://") {
        return Err(format!(
            "the URI {uri:?} is not a relative file path or a data: URI"
        ));
    }
    let relative = percent_decode(uri)?;
    let file = dir.join(&relative);
    fs::read(&file).map_err(|e| format!("cannot read {}: {e}", file.display()))
}

/// `%XX` escapes decoded (URIs in glTF are percent-encoded); the result must be UTF-8.
fn percent_decode(uri: &str) -> Result<String, String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while let Some(&b) = bytes.get(i) {
        if b == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("the URI {uri:?} has a bad percent escape"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(b);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("the URI {uri:?} does not decode to UTF-8"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gltf_paths_become_json_pointers() {
        assert_eq!(
            json_pointer(r#"meshes[0].primitives[1].attributes["POSITION"]"#),
            "/meshes/0/primitives/1/attributes/POSITION"
        );
        assert_eq!(
            json_pointer("accessors[3].bufferView"),
            "/accessors/3/bufferView"
        );
        assert_eq!(json_pointer(r#"nodes[2].name = "x""#), "/nodes/2/name");
        assert_eq!(
            json_pointer("extensions.khrLightsPunctual.lights[0].spot"),
            "/extensions/KHR_lights_punctual/lights/0/spot"
        );
    }

    #[test]
    fn percent_escapes_decode_and_bad_ones_are_errors() {
        assert_eq!(percent_decode("a%20b.bin").as_deref(), Ok("a b.bin"));
        assert!(percent_decode("a%2").is_err());
        assert!(percent_decode("a%ff").is_err());
    }
}
