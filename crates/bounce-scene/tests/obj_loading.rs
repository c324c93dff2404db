//! `load_obj` on tiny OBJ fixtures: what it accepts, repairs, counts and rejects.

mod common;

use bounce_scene::{SceneError, load_obj};
use common::write_files;
use glam::Vec3;

/// A unit quad in the XY plane, counter-clockwise seen from +Z.
const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

fn load(name: &str, obj: &str) -> Result<bounce_scene::LoadedObj, SceneError> {
    let dir = write_files(name, &[("m.obj", obj)]);
    load_obj(&dir.join("m.obj"))
}

#[test]
fn missing_normals_are_generated_facing_the_counter_clockwise_side() {
    let obj = load("gen-normals", &format!("{QUAD}f 1 2 3 4\n")).unwrap();
    assert!(obj.stats.normals_generated);
    assert_eq!(obj.stats.triangles, 2);
    assert_eq!(obj.mesh.normals.len(), obj.mesh.positions.len());
    for n in &obj.mesh.normals {
        assert_eq!(*n, [0.0, 0.0, 1.0]);
    }
    // Reversed winding, reversed normal.
    let flipped = load("gen-normals-cw", &format!("{QUAD}f 4 3 2 1\n")).unwrap();
    assert!(flipped.mesh.normals.iter().all(|n| *n == [0.0, 0.0, -1.0]));
}

#[test]
fn generated_normals_are_area_weighted_and_unit() {
    // Two faces sharing an edge, folded 90 degrees: the shared vertices get the diagonal.
    let obj = load(
        "fold",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 1 0 -1\nf 1 2 3\nf 2 4 3\n",
    )
    .unwrap();
    for n in &obj.mesh.normals {
        assert!((Vec3::from(*n).length() - 1.0).abs() < 1e-6);
    }
    let shared = obj
        .mesh
        .positions
        .iter()
        .position(|p| *p == [1.0, 0.0, 0.0])
        .unwrap();
    let n = Vec3::from(obj.mesh.normals[shared]);
    assert!(n.x > 0.5 && n.z > 0.5, "{n}");
}

#[test]
fn zero_and_nan_normals_are_repaired_and_long_ones_normalised() {
    let text = format!("{QUAD}vn 0 0 0\nvn nan 0 1\nvn 0 0 5\nvn 0 0 1\nf 1//1 2//2 3//3 4//4\n");
    let obj = load("repair-normals", &text).unwrap();
    assert_eq!(obj.stats.normals_repaired, 2);
    assert_eq!(obj.stats.normals_normalised, 1);
    assert!(!obj.stats.normals_generated);
    for n in &obj.mesh.normals {
        assert_eq!(*n, [0.0, 0.0, 1.0]);
    }
}

#[test]
fn normals_given_for_some_faces_only_are_all_regenerated() {
    let text = format!("{QUAD}vn 0 0 1\nf 1//1 2//1 3//1\nf 1 3 4\n");
    let obj = load("partial-normals", &text).unwrap();
    assert!(obj.stats.normals_generated);
    assert_eq!(obj.mesh.normals.len(), obj.mesh.positions.len());
    assert!(obj.mesh.normals.iter().all(|n| *n == [0.0, 0.0, 1.0]));
}

#[test]
fn degenerate_triangles_are_skipped_and_counted() {
    let text = format!("{QUAD}v 2 0 0\nf 1 2 3\nf 1 1 2\nf 1 2 5\nf 1 3 4\n");
    let obj = load("degenerate", &text).unwrap();
    assert_eq!(
        obj.stats.degenerate_skipped, 2,
        "a repeated vertex and a collinear triple"
    );
    assert_eq!(obj.stats.triangles, 2);
    assert_eq!(obj.mesh.indices.len(), 6);
}

#[test]
fn duplicate_vertices_are_fine() {
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nf 4 5 6\n";
    let obj = load("duplicates", text).unwrap();
    assert_eq!(obj.stats.triangles, 2);
    assert_eq!(obj.stats.degenerate_skipped, 0);
}

#[test]
fn empty_mesh_loads_with_no_bounds() {
    let obj = load("empty", "# nothing here\nv 0 0 0\n").unwrap();
    assert_eq!(obj.stats.triangles, 0);
    assert!(obj.mesh.indices.is_empty() && obj.mesh.draws.is_empty());
    assert_eq!(obj.bounds, None);
    // Only degenerate triangles: also empty.
    let obj = load("only-degenerate", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n").unwrap();
    assert_eq!((obj.stats.triangles, obj.stats.degenerate_skipped), (0, 1));
    assert_eq!(obj.bounds, None);
}

#[test]
fn bounds_span_the_triangles() {
    let obj = load("bounds", &format!("{QUAD}v 9 9 9\nf 1 2 3 4\n")).unwrap();
    let bounds = obj.bounds.unwrap();
    assert_eq!(bounds.min, Vec3::ZERO);
    assert_eq!(
        bounds.max,
        Vec3::new(1.0, 1.0, 0.0),
        "an unused vertex is not part of the scene"
    );
}

#[test]
fn nan_position_is_rejected_naming_file_and_vertex() {
    let dir = write_files(
        "nan",
        &[("bad.obj", "v 0 0 0\nv 1 0 0\nv nan 0 1\nf 1 2 3\n")],
    );
    let path = dir.join("bad.obj");
    let err = load_obj(&path).unwrap_err();
    assert!(
        matches!(err, SceneError::NonFinitePosition { vertex: 3, .. }),
        "{err:?}"
    );
    assert_eq!(
        err.to_string(),
        format!(
            "{}: vertex 3 has a non-finite position (NaN, 0, 1)",
            path.display()
        )
    );
}

#[test]
fn infinite_position_is_rejected() {
    let err = load("inf", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n").unwrap_err();
    assert!(
        err.to_string()
            .contains("vertex 2 has a non-finite position (inf, 0, 0)"),
        "{err}"
    );
}

#[test]
fn out_of_range_index_is_rejected_with_its_line() {
    let dir = write_files(
        "range",
        &[("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 7\n")],
    );
    let err = load_obj(&dir.join("m.obj")).unwrap_err();
    assert!(
        matches!(
            err,
            SceneError::IndexOutOfRange {
                line: 5,
                index: 7,
                count: 3,
                ..
            }
        ),
        "{err:?}"
    );
    assert!(
        err.to_string().contains("m.obj:5: face refers to vertex 7"),
        "{err}"
    );
    // Index 0 does not exist in OBJ (indices are 1-based), nor do normals past the end.
    assert!(load("zero", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n").is_err());
    let bad_normal = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n";
    let err = load("range-normal", bad_normal).unwrap_err();
    assert!(err.to_string().contains("refers to normal 2"), "{err}");
}

#[test]
fn parse_failure_is_rejected_naming_file_and_reason() {
    let dir = write_files("parse", &[("broken.obj", "v 0 0 zero\n")]);
    let err = load_obj(&dir.join("broken.obj")).unwrap_err();
    assert!(matches!(err, SceneError::ObjParse { .. }), "{err:?}");
    let message = err.to_string();
    assert!(
        message.contains("broken.obj") && message.contains("position parse error"),
        "{message}"
    );
}

#[test]
fn unreadable_file_is_an_io_error_naming_it() {
    let dir = common::temp_dir("absent");
    let err = load_obj(&dir.join("absent.obj")).unwrap_err();
    assert!(matches!(err, SceneError::Io { .. }));
    assert!(err.to_string().contains("absent.obj"));
}

#[test]
fn materials_become_one_draw_each_over_one_index_buffer() {
    let mtl = "newmtl a\nKd 0.5 0.25 1.0\nnewmtl b\nKd 2.0 0.1 0.1\n";
    let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
               usemtl b\nf 1 2 3\nusemtl a\nf 1 3 4\nusemtl b\nf 4 1 3\nusemtl nope\nf 1 2 4\n";
    let dir = write_files("materials", &[("m.obj", obj), ("m.mtl", mtl)]);
    let loaded = load_obj(&dir.join("m.obj")).unwrap();
    let names: Vec<_> = loaded.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(
        names,
        ["a", "b", "default"],
        "an unknown material falls back to the default"
    );
    assert_eq!(loaded.materials[0].albedo, [0.5, 0.25, 1.0]);
    assert_eq!(
        loaded.materials[1].albedo,
        [1.0, 0.1, 0.1],
        "albedo above 1 is clamped"
    );
    assert_eq!(loaded.stats.albedo_clamped, 1);
    let draws: Vec<_> = loaded
        .mesh
        .draws
        .iter()
        .map(|d| (d.first_index, d.index_count, d.material))
        .collect();
    assert_eq!(draws, [(0, 3, 0), (3, 6, 1), (9, 3, 2)]);
    assert_eq!(loaded.mesh.indices.len(), 12);
}

#[test]
fn missing_mtl_gives_the_default_material_and_a_note() {
    let obj = format!("mtllib nowhere.mtl\n{QUAD}usemtl red\nf 1 2 3 4\n");
    let loaded = load("no-mtl", &obj).unwrap();
    assert!(loaded.stats.missing_materials);
    assert_eq!(loaded.materials.len(), 1);
    assert_eq!(loaded.materials[0].albedo, [0.8; 3]);
    assert_eq!(loaded.mesh.draws.len(), 1);
}

#[test]
fn faces_without_material_use_the_default() {
    let loaded = load("no-usemtl", &format!("{QUAD}f 1 2 3 4\n")).unwrap();
    assert!(!loaded.stats.missing_materials);
    assert_eq!(loaded.materials[0].name, "default");
    assert_eq!(loaded.mesh.draws[0].material, 0);
}

#[test]
fn broken_mtl_is_an_error_naming_it() {
    let dir = write_files(
        "bad-mtl",
        &[
            ("m.obj", &format!("mtllib m.mtl\n{QUAD}f 1 2 3\n")),
            ("m.mtl", "newmtl a\nKd x y z\n"),
        ],
    );
    let err = load_obj(&dir.join("m.obj")).unwrap_err();
    assert!(matches!(err, SceneError::Material { .. }), "{err:?}");
    assert!(err.to_string().contains("m.mtl"), "{err}");
}

const TEXTURED_QUAD: &str = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
                             vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl wood\nf 1/1 2/2 3/3 4/4\n";

#[test]
fn missing_texture_is_rejected_naming_texture_and_material_files() {
    let dir = write_files(
        "no-texture",
        &[
            ("m.obj", TEXTURED_QUAD),
            ("m.mtl", "newmtl wood\nKd 1 1 1\nmap_Kd wood.png\n"),
        ],
    );
    let err = load_obj(&dir.join("m.obj")).unwrap_err();
    assert!(matches!(err, SceneError::Texture { .. }), "{err:?}");
    let message = err.to_string();
    for part in ["wood.png", "m.mtl", "m.obj", "'wood'"] {
        assert!(message.contains(part), "{part} missing from: {message}");
    }
}

#[test]
fn textures_load_and_sample_linear() {
    let dir = write_files(
        "texture",
        &[
            ("m.obj", TEXTURED_QUAD),
            (
                "m.mtl",
                "newmtl wood\nKd 1 0.5 1\nmap_Kd -s 1 1 1 wood.png\n",
            ),
        ],
    );
    // 2x1: left texel sRGB 188 (linear ~0.5), right texel white.
    let pixels = vec![188, 188, 188, 255, 255, 255, 255, 255];
    image::RgbaImage::from_raw(2, 1, pixels)
        .unwrap()
        .save(dir.join("wood.png"))
        .unwrap();
    let loaded = load_obj(&dir.join("m.obj")).unwrap();
    let wood = &loaded.materials[0];
    let texture = wood.albedo_texture.as_ref().unwrap();
    assert_eq!((texture.width, texture.height), (2, 1));
    let left = wood.albedo_at([0.25, 0.5]);
    assert!(
        (left[0] - 0.5).abs() < 0.005 && (left[1] - 0.25).abs() < 0.005,
        "{left:?}"
    );
    assert_eq!(wood.albedo_at([0.75, 0.5]), [1.0, 0.5, 1.0]);
    assert_eq!(loaded.mesh.uvs.len(), loaded.mesh.positions.len());
    assert!(loaded.mesh.uvs.contains(&[1.0, 1.0]));
}

#[test]
fn textured_faces_without_texture_coordinates_are_rejected() {
    let obj = format!("mtllib m.mtl\n{QUAD}usemtl wood\nf 1 2 3 4\n");
    let dir = write_files(
        "no-uvs",
        &[("m.obj", &obj), ("m.mtl", "newmtl wood\nmap_Kd wood.png\n")],
    );
    image::RgbaImage::from_raw(1, 1, vec![255; 4])
        .unwrap()
        .save(dir.join("wood.png"))
        .unwrap();
    let err = load_obj(&dir.join("m.obj")).unwrap_err();
    assert!(
        matches!(err, SceneError::MissingTexcoords { .. }),
        "{err:?}"
    );
}

#[test]
fn objects_and_groups_merge_into_one_vertex_buffer() {
    let text = format!("{QUAD}o a\nf 1 2 3\ng b\nf 1 3 4\n");
    let obj = load("objects", &text).unwrap();
    assert_eq!(obj.stats.triangles, 2);
    assert_eq!(obj.mesh.draws.len(), 1);
    let max = *obj.mesh.indices.iter().max().unwrap() as usize;
    assert!(max < obj.mesh.positions.len());
}

/// tobj 4.0.5 computes `index * 3` before its bounds check: indices near 2^63 overflowed (a
/// panic in debug builds). Found by tests/hard_fuzz.rs; the loader now refuses them first.
#[test]
fn huge_texcoord_and_normal_indices_are_refused_not_overflowed() {
    let dir = std::env::temp_dir().join(format!("bounce-obj-huge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, face) in [
        ("normal", "f 1//6148914691236517206 2//1 3//1"),
        ("texcoord", "f 1/9223372036854775807 2/1 3/1"),
        ("relative", "f 1//-9223372036854775807 2//1 3//1"),
    ] {
        let path = dir.join(format!("{name}.obj"));
        std::fs::write(
            &path,
            format!("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n{face}\n"),
        )
        .unwrap();
        let message = bounce_scene::load_obj(&path).unwrap_err().to_string();
        assert!(
            message.contains(&format!("{name}.obj:6:")) && message.contains("but there are only 1"),
            "{message}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
