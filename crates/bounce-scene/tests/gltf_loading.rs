//! glTF 2.0 loading: buffers (GLB, data: URI, external), primitives (indexed or not, flat
//! normals where none, strips and fans), the node hierarchy (TRS, matrices, instancing,
//! mirroring, shear), KHR_lights_punctual and cameras, staging, scene files placing a glTF,
//! and the Debian assimp-testmodels samples.

mod common;

use bounce_scene::{Light, Scene, Stage, Staging};
use common::gltf::{GltfFixture, TRIANGLE, sample};
use common::temp_dir;
use glam::{Mat4, Quat, Vec3};
use serde_json::json;

fn triangle_scene(node: serde_json::Value) -> GltfFixture {
    let mut g = GltfFixture::new();
    g.mesh(&TRIANGLE, Some(&[0, 1, 2]), None);
    g.node(node, true);
    g
}

/// The world-space triangles' geometric normals agree with their vertex normals.
fn assert_fronts_agree(scene: &Scene) {
    let m = &scene.mesh;
    for t in m.indices.chunks_exact(3) {
        let p = |i: u32| Vec3::from(m.positions[i as usize]);
        let geometric = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0])).normalize();
        for &v in t {
            let n = Vec3::from(m.normals[v as usize]);
            assert!(geometric.dot(n) > 0.99, "{geometric} vs {n}");
        }
    }
}

#[test]
fn a_glb_and_a_gltf_with_a_data_uri_load_the_same_mesh() {
    let dir = temp_dir("gltf-forms");
    let g = triangle_scene(json!({"mesh": 0, "name": "tri"}));
    let a = Scene::load(&g.write(&dir, "a.gltf")).expect("the .gltf loads");
    let b = Scene::load(&g.write(&dir, "b.glb")).expect("the .glb loads");
    assert_eq!(a.mesh, b.mesh);
    assert_eq!(a.mesh.triangle_count(), 1);
    assert_eq!(a.objects[0].name, "tri");
}

#[test]
fn an_external_buffer_beside_the_file_loads() {
    let dir = temp_dir("gltf-external");
    let g = triangle_scene(json!({"mesh": 0}));
    let mut json = g.json.clone();
    json["buffers"] = json!([{"byteLength": g.bin.len(), "uri": "tri%20data.bin"}]);
    std::fs::write(dir.join("tri data.bin"), &g.bin).unwrap();
    std::fs::write(dir.join("tri.gltf"), json.to_string()).unwrap();
    let scene = Scene::load(&dir.join("tri.gltf")).expect("loads with its .bin");
    assert_eq!(scene.mesh.triangle_count(), 1);
}

#[test]
fn a_sparse_accessor_substitutes_its_values() {
    let dir = temp_dir("gltf-sparse");
    let mut g = GltfFixture::new();
    g.mesh(&TRIANGLE, None, None);
    g.node(json!({"mesh": 0}), true);
    let indices = g.view(&2u16.to_le_bytes());
    let values: Vec<u8> = [0.0f32, 2.0, 0.0]
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    let values = g.view(&values);
    g.json["accessors"][0]["sparse"] = json!({"count": 1,
        "indices": {"bufferView": indices, "componentType": 5123},
        "values": {"bufferView": values}});
    let scene = Scene::load(&g.write(&dir, "sparse.glb")).unwrap();
    let positions: Vec<[f32; 3]> = scene.mesh.positions.clone();
    assert_eq!(positions, [TRIANGLE[0], TRIANGLE[1], [0.0, 2.0, 0.0]]);
    // A sparse index past the accessor's elements is an error at its pointer.
    let at = g.json["bufferViews"][indices]["byteOffset"]
        .as_u64()
        .unwrap() as usize;
    g.bin[at..at + 2].copy_from_slice(&9u16.to_le_bytes());
    let error = Scene::load(&g.write(&dir, "bad.glb"))
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("#/accessors/0/sparse: sparse index 9"),
        "{error}"
    );
}

#[test]
fn without_normals_or_indices_triangles_are_flat_shaded() {
    let dir = temp_dir("gltf-flat");
    let mut g = GltfFixture::new();
    // Two triangles sharing an edge at an angle: flat normals differ per face.
    let positions = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 0.0, -1.0],
        [0.0, 1.0, 0.0],
    ];
    g.mesh(&positions, None, None);
    g.node(json!({"mesh": 0}), true);
    let scene = Scene::load(&g.write(&dir, "flat.glb")).unwrap();
    assert_eq!(scene.mesh.triangle_count(), 2);
    assert!(scene.stats.normals_generated);
    assert_fronts_agree(&scene);
    let n0 = Vec3::from(scene.mesh.normals[0]);
    let n3 = Vec3::from(scene.mesh.normals[3]);
    assert!(
        n0.dot(n3) < 0.99,
        "each face keeps its own normal: {n0} {n3}"
    );
}

#[test]
fn strips_and_fans_are_triangulated_front_facing() {
    let dir = temp_dir("gltf-strips");
    let quad = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
    ];
    for (mode, positions) in [
        (5, quad.to_vec()),
        (6, vec![quad[0], quad[1], quad[3], quad[2]]),
    ] {
        let mut g = GltfFixture::new();
        g.mesh(&positions, None, None);
        g.json["meshes"][0]["primitives"][0]["mode"] = json!(mode);
        g.node(json!({"mesh": 0}), true);
        let scene = Scene::load(&g.write(&dir, &format!("mode{mode}.glb"))).unwrap();
        assert_eq!(scene.mesh.triangle_count(), 2, "mode {mode}");
        for n in &scene.mesh.normals {
            assert!(Vec3::from(*n).z > 0.99, "mode {mode}: {n:?}");
        }
    }
}

#[test]
fn trs_and_matrix_nodes_place_alike_and_children_inherit() {
    let dir = temp_dir("gltf-trs");
    let rotation = Quat::from_rotation_y(0.7);
    let (t, s) = (Vec3::new(1.0, 2.0, 3.0), Vec3::new(2.0, 2.0, 2.0));
    let matrix = Mat4::from_scale_rotation_translation(s, rotation, t);
    let mut trs = GltfFixture::new();
    trs.mesh(&TRIANGLE, None, None);
    let child = trs.node(json!({"mesh": 0, "translation": [0.0, 1.0, 0.0]}), false);
    trs.node(
        json!({"translation": t.to_array(), "rotation": rotation.to_array(), "scale": s.to_array(), "children": [child]}),
        true,
    );
    let mut mat = GltfFixture::new();
    mat.mesh(&TRIANGLE, None, None);
    let child = mat.node(json!({"mesh": 0, "translation": [0.0, 1.0, 0.0]}), false);
    mat.node(
        json!({"matrix": matrix.to_cols_array(), "children": [child]}),
        true,
    );
    let a = Scene::load(&trs.write(&dir, "trs.glb")).unwrap();
    let b = Scene::load(&mat.write(&dir, "mat.glb")).unwrap();
    let world = matrix * Mat4::from_translation(Vec3::Y);
    for (i, p) in TRIANGLE.iter().enumerate() {
        let expected = world.transform_point3(Vec3::from(*p));
        for scene in [&a, &b] {
            let got = Vec3::from(scene.mesh.positions[i]);
            assert!(got.abs_diff_eq(expected, 1e-5), "{got} vs {expected}");
        }
    }
}

#[test]
fn a_mesh_on_several_nodes_is_one_mesh_drawn_as_instances() {
    let dir = temp_dir("gltf-instances");
    let mut g = GltfFixture::new();
    g.mesh(&TRIANGLE, None, None);
    for x in [0.0, 5.0, 10.0] {
        g.node(
            json!({"mesh": 0, "name": "tri", "translation": [x, 0.0, 0.0]}),
            true,
        );
    }
    let scene = Scene::load(&g.write(&dir, "instances.glb")).unwrap();
    assert_eq!(scene.meshes.len(), 1);
    let names: Vec<&str> = scene.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["tri", "tri_2", "tri_3"]);
    assert!(scene.objects.iter().all(|o| o.mesh == 0));
    assert_eq!(scene.mesh.triangle_count(), 3);
}

#[test]
fn a_mirroring_node_keeps_its_fronts_outside() {
    let dir = temp_dir("gltf-mirror");
    let mut g = GltfFixture::new();
    let n = [[0.0, 0.0, 1.0]; 3];
    g.mesh(&TRIANGLE, None, Some(&n));
    g.node(json!({"mesh": 0, "scale": [-1.0, 1.0, 1.0]}), true);
    g.node(
        json!({"mesh": 0, "matrix": [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0]}),
        true,
    );
    let scene = Scene::load(&g.write(&dir, "mirror.glb")).unwrap();
    assert!(scene.objects.iter().all(|o| o.transform.mirrors()));
    assert_fronts_agree(&scene);
    // The z-mirrored one faces -z now.
    assert!(scene.mesh.normals[3][2] < -0.99);
}

#[test]
fn a_shearing_hierarchy_is_baked_exactly() {
    let dir = temp_dir("gltf-shear");
    let mut g = GltfFixture::new();
    g.mesh(&TRIANGLE, None, None);
    let child = g.node(
        json!({"mesh": 0, "rotation": Quat::from_rotation_z(0.6).to_array()}),
        false,
    );
    g.node(json!({"scale": [3.0, 1.0, 1.0], "children": [child]}), true);
    let scene = Scene::load(&g.write(&dir, "shear.glb")).unwrap();
    let world = Mat4::from_scale(Vec3::new(3.0, 1.0, 1.0)) * Mat4::from_rotation_z(0.6);
    for (i, p) in TRIANGLE.iter().enumerate() {
        let expected = world.transform_point3(Vec3::from(*p));
        assert!(Vec3::from(scene.mesh.positions[i]).abs_diff_eq(expected, 1e-5));
    }
    assert_fronts_agree(&scene);
}

fn lit(lights: serde_json::Value, light_node: serde_json::Value) -> Scene {
    let dir = temp_dir("gltf-lights");
    let mut g = triangle_scene(json!({"mesh": 0}));
    g.json["extensionsUsed"] = json!(["KHR_lights_punctual"]);
    g.json["extensions"] = json!({"KHR_lights_punctual": {"lights": lights}});
    g.node(light_node, true);
    Scene::load(&g.write(&dir, "lit.glb")).expect("the lit file loads")
}

#[test]
fn punctual_lights_take_their_node_and_convert_units() {
    let down = Quat::from_rotation_arc(Vec3::NEG_Z, Vec3::NEG_Y);
    let scene = lit(
        json!([{"type": "directional", "intensity": 1366.0, "color": [1.0, 0.5, 0.25], "name": "key light"}]),
        json!({"rotation": down.to_array(), "extensions": {"KHR_lights_punctual": {"light": 0}}}),
    );
    let [Light::Directional(sun)] = scene.lights.as_slice() else {
        panic!("{:?}", scene.lights)
    };
    assert_eq!(sun.name.as_deref(), Some("key_light"));
    assert!(sun.direction.abs_diff_eq(Vec3::NEG_Y, 1e-6));
    // 1366 lux / 683 lm/W = 2 W/m², times the colour.
    assert!(sun.irradiance.abs_diff_eq(Vec3::new(2.0, 1.0, 0.5), 1e-6));

    let scene = lit(
        json!([{"type": "spot", "intensity": 683.0, "range": 5.0,
            "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.5}}]),
        json!({"translation": [1.0, 2.0, 3.0], "extensions": {"KHR_lights_punctual": {"light": 0}}}),
    );
    let [Light::Spot(spot)] = scene.lights.as_slice() else {
        panic!("{:?}", scene.lights)
    };
    assert_eq!(spot.position, Vec3::new(1.0, 2.0, 3.0));
    assert!(spot.direction.abs_diff_eq(Vec3::NEG_Z, 1e-6));
    assert!(spot.intensity.abs_diff_eq(Vec3::ONE, 1e-6));
    assert!((spot.outer_angle_degrees - 0.5f32.to_degrees()).abs() < 1e-4);
    assert!((spot.inner_angle_degrees - 0.2f32.to_degrees()).abs() < 1e-4);
    assert!(
        scene.stats.notes.iter().any(|n| n.contains("range")),
        "{:?}",
        scene.stats.notes
    );

    let scene = lit(
        json!([{"type": "point", "intensity": 68.3}]),
        json!({"translation": [0.0, 4.0, 0.0], "extensions": {"KHR_lights_punctual": {"light": 0}}}),
    );
    let [Light::Point(point)] = scene.lights.as_slice() else {
        panic!("{:?}", scene.lights)
    };
    assert_eq!(point.position, Vec3::new(0.0, 4.0, 0.0));
    assert!(point.intensity.abs_diff_eq(Vec3::splat(0.1), 1e-6));
}

#[test]
fn the_first_perspective_camera_is_the_scenes() {
    let dir = temp_dir("gltf-camera");
    let mut g = triangle_scene(json!({"mesh": 0}));
    g.json["cameras"] = json!([
        {"type": "orthographic", "orthographic": {"xmag": 1.0, "ymag": 1.0, "znear": 0.1, "zfar": 10.0}},
        {"type": "perspective", "perspective": {"yfov": 0.5, "znear": 0.1}},
    ]);
    g.node(json!({"camera": 0, "translation": [9.0, 9.0, 9.0]}), true);
    g.node(json!({"camera": 1, "translation": [0.2, 0.3, 4.0]}), true);
    let scene = Scene::load(&g.write(&dir, "camera.glb")).unwrap();
    assert_eq!(scene.camera.position, Vec3::new(0.2, 0.3, 4.0));
    assert!(scene.camera.forward().abs_diff_eq(Vec3::NEG_Z, 1e-6));
    assert!((scene.camera.fov_y_degrees - 0.5f32.to_degrees()).abs() < 1e-4);
}

#[test]
fn a_file_without_lights_is_lit_like_a_bare_obj_or_staged() {
    let dir = temp_dir("gltf-unlit");
    let path = triangle_scene(json!({"mesh": 0, "name": "tri"})).write(&dir, "unlit.glb");
    let plain = Scene::load(&path).unwrap();
    assert_eq!(plain.lights.len(), 1);
    assert_eq!(plain.objects.len(), 1);
    let staged = Scene::load_staged(
        &path,
        Staging {
            stage: Stage::Box,
            ..Staging::default()
        },
    )
    .unwrap();
    let names: Vec<&str> = staged.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["tri", "stage"]);
    // Floor and two walls: 6 more triangles.
    assert_eq!(staged.mesh.triangle_count(), 7);
    assert!(matches!(staged.lights.as_slice(), [Light::Directional(_)]));
}

#[test]
fn a_scene_file_places_a_gltf_under_its_object() {
    let dir = temp_dir("gltf-in-ron");
    let mut g = GltfFixture::new();
    g.mesh(&TRIANGLE, None, None);
    g.node(json!({"mesh": 0, "name": "a"}), true);
    g.node(
        json!({"mesh": 0, "name": "b", "translation": [0.0, 0.0, 1.0]}),
        true,
    );
    g.write(&dir, "two.glb");
    std::fs::write(
        dir.join("scene.ron"),
        r#"Scene(objects: [(name: "pair", mesh: "two.glb",
            transform: (translation: (10, 0, 0), scale: 2))])"#,
    )
    .unwrap();
    let scene = Scene::load(&dir.join("scene.ron")).unwrap();
    let names: Vec<&str> = scene.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["pair_a", "pair_b"]);
    // Node b's (0, 0, 0) at (0, 0, 1), scaled by 2 and moved by 10 in x.
    let b = scene.objects[1]
        .transform
        .matrix()
        .transform_point3(Vec3::ZERO);
    assert!(b.abs_diff_eq(Vec3::new(10.0, 0.0, 2.0), 1e-5), "{b}");
    // An animation of the object cannot move a file of two nodes.
    std::fs::write(
        dir.join("spin.ron"),
        r#"Scene(objects: [(name: "pair", mesh: "two.glb",
            animation: Spin(axis: (0, 1, 0), degrees_per_second: 10))])"#,
    )
    .unwrap();
    let error = Scene::load(&dir.join("spin.ron")).unwrap_err().to_string();
    assert!(error.contains("applies to a glTF of one node"), "{error}");
}

#[test]
fn the_box_textured_samples_load_alike_with_their_texture() {
    let forms = [
        "BoxTextured-glTF/BoxTextured.gltf",
        "BoxTextured-glTF-Binary/BoxTextured.glb",
        "BoxTextured-glTF-Embedded/BoxTextured.gltf",
    ];
    let scenes: Vec<Scene> = forms
        .iter()
        .map(|f| Scene::load(&sample(f)).unwrap())
        .collect();
    for (form, scene) in forms.iter().zip(&scenes) {
        assert_eq!(scene.mesh, scenes[0].mesh, "{form}");
        assert_eq!(scene.mesh.triangle_count(), 12, "{form}");
        let texture = scene.materials[0]
            .albedo_texture
            .as_ref()
            .expect("textured");
        assert_eq!(
            scene.materials[0].albedo_texture,
            scenes[0].materials[0].albedo_texture
        );
        assert!(texture.width > 1 && texture.height > 1);
    }
    assert!(scenes[0].has_feature("textured_materials"));
}

/// The engine sample's 67 mesh nodes against an independent bake of the same file: the gltf
/// crate's own readers and matrices, every node's vertices placed by the product of its
/// ancestors' matrices.
#[test]
fn the_engine_sample_draws_every_node_where_its_matrices_put_it() {
    let path = sample("2CylinderEngine-glTF-Binary/2CylinderEngine.glb");
    let scene = Scene::load(&path).unwrap();
    let (document, buffers, _) = gltf::import(&path).expect("the gltf crate imports it");
    let mut expected: Vec<Vec3> = Vec::new();
    let mut stack: Vec<(gltf::Node, Mat4)> = document
        .default_scene()
        .unwrap()
        .nodes()
        .map(|n| (n, Mat4::IDENTITY))
        .collect();
    while let Some((node, parent)) = stack.pop() {
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        if let Some(mesh) = node.mesh() {
            for primitive in mesh.primitives() {
                let reader = primitive.reader(|b| Some(&buffers[b.index()]));
                let positions: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
                let indices: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
                for i in indices {
                    let p = world.transform_point3(Vec3::from(positions[i as usize]));
                    expected.push(p);
                }
            }
        }
        stack.extend(node.children().map(|c| (c, world)));
    }
    let m = &scene.mesh;
    let got: Vec<Vec3> = m
        .indices
        .iter()
        .map(|&i| Vec3::from(m.positions[i as usize]))
        .collect();
    assert_eq!(scene.objects.len(), 67);
    // bounce drops zero-area triangles (the sample has some); every other one is drawn. (Counted
    // per mesh, drawn per object.)
    let dropped: usize = scene
        .objects
        .iter()
        .map(|o| scene.meshes[o.mesh].stats.degenerate_skipped)
        .sum();
    assert_eq!(got.len() + 3 * dropped, expected.len());
    assert!(dropped * 10 < expected.len() / 3, "{dropped} dropped");
    // Every drawn vertex is within TOLERANCE of one of the bake's (the engine is about 1000
    // units across; bounce composes the matrices as translation, rotation and scale, so the
    // last bits differ), found among the bake's sorted by x.
    const TOLERANCE: f32 = 1e-3;
    expected.sort_unstable_by(|a, b| a.x.total_cmp(&b.x));
    let (mut worst, mut misplaced) = (0.0f32, 0);
    for v in &got {
        let start = expected.partition_point(|e| e.x < v.x - TOLERANCE);
        let nearest = expected[start..]
            .iter()
            .take_while(|e| e.x <= v.x + TOLERANCE)
            .map(|e| e.distance(*v))
            .fold(f32::INFINITY, f32::min);
        if nearest > TOLERANCE {
            misplaced += 1;
        } else {
            worst = worst.max(nearest);
        }
    }
    assert_eq!(
        misplaced,
        0,
        "{misplaced} of {} vertices are misplaced",
        got.len()
    );
    eprintln!("worst distance to the bake: {worst}");
}
