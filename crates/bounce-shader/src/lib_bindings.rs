//! The shader library's modules declare distinct bindings: a shader may import any two of them,
//! except two that are alternatives for the same bindings.

use std::collections::BTreeMap;
use std::path::Path;

/// Every `@group(G) @binding(B)` a WGSL source declares.
fn declared_bindings(source: &str) -> Vec<(u32, u32)> {
    let number = |text: &str, key: &str| -> Option<u32> {
        let start = text.find(key)? + key.len();
        let end = start + text[start..].find(')')?;
        text[start..end].trim().parse().ok()
    };
    source
        .lines()
        .filter(|line| !line.trim_start().starts_with("//"))
        .filter_map(|line| Some((number(line, "@group(")?, number(line, "@binding(")?)))
        .collect()
}

/// Modules a shader imports one of, never both: the light's maps as 2D textures or as a cube,
/// at the same bindings.
const ALTERNATIVES: &[[&str; 2]] = &[["rsm_cube.wgsl", "rsm_map.wgsl"]];

#[test]
fn no_two_library_modules_declare_the_same_binding() {
    let lib = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders/lib");
    let mut owners: BTreeMap<(u32, u32), Vec<String>> = BTreeMap::new();
    let entries = std::fs::read_dir(&lib).expect("shaders/lib is a folder");
    for entry in entries {
        let path = entry.expect("a directory entry").path();
        if path.extension().and_then(|e| e.to_str()) != Some("wgsl") {
            continue;
        }
        let source = std::fs::read_to_string(&path).expect("a readable module");
        let name = path.file_name().expect("a file name").to_string_lossy();
        for binding in declared_bindings(&source) {
            owners.entry(binding).or_default().push(name.to_string());
        }
    }
    assert!(owners.len() > 5, "too few bindings found: {owners:?}");
    let clashes: Vec<_> = owners
        .iter()
        .filter(|(_, files)| {
            let mut files: Vec<&str> = files.iter().map(String::as_str).collect();
            files.sort_unstable();
            files.len() > 1 && !ALTERNATIVES.iter().any(|pair| files == pair)
        })
        .collect();
    assert!(clashes.is_empty(), "bindings declared twice: {clashes:?}");
}

#[test]
fn bindings_are_read_from_declarations_only() {
    let source = "// @group(0) @binding(3) in a comment\n@group(0) @binding(16) var t: texture_2d<f32>;\n@group(1) @binding( 2 ) var s: sampler;";
    assert_eq!(declared_bindings(source), vec![(0, 16), (1, 2)]);
}
