//! Objects on the GPU: instancing, per-pass culling and change tracking, and light maps (and
//! any raster pass) re-rendered only where a moved object covers them, equal to a full render.

use crate::common::{read, repo, request, session_of};
use bounce::session::Session;
use bounce_gpu::{FrameReport, ImageF32, Renderer};
use bounce_scene::Scene;
use bounce_scene::glam::Vec3;

const PIPELINE: &str = "pipelines/rsm.ron";
const SIZE: (u32, u32) = (160, 120);

/// One more object for a test scene: `(name, mesh file in the repository, translation, scale)`.
type Extra<'a> = (&'a str, &'a str, Vec3, f32);

/// `scene` (a shipped scene of the open box: its `mesh:` line) with the box as the object `box`
/// and the `extra` objects after it, written to a temporary scene file and loaded.
fn scene_with(scene: &str, case: &str, extra: &[Extra<'_>]) -> Scene {
    let text = std::fs::read_to_string(repo(scene)).expect("the shipped scene");
    let line = "mesh: \"../cornell_box_open.obj\",";
    assert!(
        text.contains(line),
        "{scene} places the open box with `{line}`"
    );
    let mut objects = format!(
        "objects: [(name: \"box\", mesh: {:?}),",
        repo("assets/cornell_box_open.obj")
    );
    for (name, mesh, t, scale) in extra {
        objects.push_str(&format!(
            "(name: {name:?}, mesh: {:?}, transform: (translation: ({}, {}, {}), scale: {scale})),",
            repo(mesh),
            t.x,
            t.y,
            t.z
        ));
    }
    objects.push_str("],");
    let dir = std::env::temp_dir().join(format!("bounce-objects-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(format!("{case}.ron"));
    std::fs::write(&path, text.replace(line, &objects)).expect("write the scene");
    Scene::load(&path).unwrap_or_else(|e| panic!("{case}: {e}"))
}

fn frame(s: &Session, r: &Renderer) -> FrameReport {
    let inputs = s.frame_inputs(&request(s, SIZE, &[])).expect("inputs");
    r.render(&s.gpu, &inputs).expect("renders")
}

/// Moves object `name` by `by` in the session's scene (and its baked world) and returns every
/// object's transform.
fn move_object(s: &mut Session, name: &str, by: Vec3) -> Vec<bounce_scene::Transform> {
    let o = s
        .scene
        .objects
        .iter_mut()
        .find(|o| o.name == name)
        .expect("the object");
    o.transform.translation += by;
    s.scene.place_at(0.0).expect("places");
    s.scene.object_transforms()
}

fn bits(image: &ImageF32) -> Vec<u32> {
    image.data.iter().flatten().map(|v| v.to_bits()).collect()
}

/// The resources a step writes (its colour targets and depth).
fn written(s: &Session, r: &Renderer, step: &str) -> Vec<String> {
    let graph = r.graph();
    let pass = graph
        .passes
        .iter()
        .find(|p| p.name == step)
        .unwrap_or_else(|| panic!("no pass {step}"));
    pass.writes
        .iter()
        .chain(pass.depth.iter())
        .map(|&id| graph.resources[id].name.clone())
        .filter(|n| s.graph.resource_id(n).is_some())
        .collect()
}

/// For each light kind: a block on the floor moves by a few centimetres. The light's shadow map
/// and RSM (and the camera's G-buffer) are re-rendered only in part (the report says which
/// rectangle of which face), and every texture of the frame, maps included, is bit for bit what
/// a fresh renderer draws with the block where it now stands.
fn light_maps_updated_in_part_equal_a_full_render() {
    for (scene, light) in [
        ("assets/scenes/cornell_box.ron", "sun"),
        ("assets/scenes/cornell_box_spot.ron", ""),
        ("assets/scenes/cornell_box_point.ron", ""),
    ] {
        let block = (
            "block",
            "assets/models/cube.obj",
            Vec3::new(180.0, 30.0, 120.0),
            30.0,
        );
        let case = scene.rsplit('/').next().expect("a name");
        let mut s = session_of(PIPELINE, scene_with(scene, case, &[block]));
        let light = if light.is_empty() {
            s.scene.lights[0].name().to_owned()
        } else {
            light.to_owned()
        };
        let req = request(&s, SIZE, &[]);
        let r = s.renderer(&req).expect("builds");
        frame(&s, &r);
        let moved = move_object(&mut s, "block", Vec3::new(40.0, 0.0, 25.0));
        r.set_transforms(&moved).expect("moves");
        let report = frame(&s, &r);
        let maps = [format!("shadow.{light}"), format!("rsm.{light}")];
        let mut parts = 0;
        for (k, step) in report.steps.iter().enumerate() {
            let Some(faces) = &report.partial[k] else {
                continue;
            };
            parts += 1;
            let redone = faces.iter().flatten().count();
            assert!(
                redone > 0,
                "{case} {step}: a partial render redoes some face"
            );
            eprintln!("{case}: {step} redid {faces:?}");
        }
        for map in &maps {
            let k = report
                .steps
                .iter()
                .position(|s| s == map)
                .unwrap_or_else(|| panic!("{case}: {map} reran: {:?}", report.steps));
            assert!(
                report.partial[k].is_some(),
                "{case}: {map} is re-rendered in part, not whole"
            );
        }
        if case.contains("point") {
            let k = report
                .steps
                .iter()
                .position(|s| *s == maps[1])
                .expect("rsm");
            let faces = report.partial[k].as_ref().expect("partial");
            assert!(
                faces.iter().any(Vec::is_empty),
                "{case}: the block on the floor is not in every cube face: {faces:?}"
            );
        }
        assert!(parts >= 2, "{case}: shadow map and RSM at least");

        let fresh = s.renderer(&req).expect("builds");
        let full = frame(&s, &fresh);
        assert!(
            full.partial.iter().all(Option::is_none),
            "a first frame is whole"
        );
        let mut compared = 0;
        for step in maps.iter().map(String::as_str).chain(["gbuffer"]) {
            for name in written(&s, &r, step) {
                let (a, b) = (read(&s, &r, &name), read(&s, &fresh, &name));
                assert!(
                    bits(&a) == bits(&b),
                    "{case}: `{name}` after the partial update differs from a full render"
                );
                compared += 1;
            }
        }
        let (a, b) = (read(&s, &r, "hdr"), read(&s, &fresh, "hdr"));
        assert!(
            a.data.iter().flatten().any(|&v| v > 0.0),
            "{case}: the image is lit"
        );
        assert!(
            bits(&a) == bits(&b),
            "{case}: the final image equals a full render"
        );
        eprintln!("{case}: {compared} textures equal");
    }
}

/// The bunny under a non-uniform scale (x 1.4, y 0.6, z 1.0 times its 1000) and a rotation,
/// drawn through its instance, fills the G-buffer as the same world baked on the CPU (positions by
/// the model matrix, normals by the inverse transpose, renormalised per vertex) drawn as one
/// untransformed mesh: positions and normals agree at the bunny's pixels to rounding (through
/// the model matrix instead, a third of them tilt by more than 0.8 degrees).
fn an_instance_draws_what_the_cpu_bake_places() {
    let mut scene = Scene::load(&repo("assets/scenes/cornell_box_bunny.ron")).expect("loads");
    let bunny = scene
        .objects
        .iter_mut()
        .find(|o| o.name == "bunny")
        .expect("the bunny");
    bunny.transform.scale = Vec3::new(1400.0, 600.0, 1000.0);
    bunny.transform.rotation =
        bounce_scene::glam::Quat::from_euler(bounce_scene::glam::EulerRot::ZYX, 0.3, 0.8, -0.2);
    scene.place_at(0.0).expect("places");
    // The bunny's pixels: those whose position is inside its placed bounds.
    let bunny = scene.object("bunny").expect("the bunny");
    let model = bunny.transform.matrix();
    let bounds = bounce_scene::Bounds::from_points(
        scene.meshes[bunny.mesh]
            .bounds
            .expect("bounds")
            .corners()
            .map(|c| model.transform_point3(c)),
    )
    .expect("bounds");
    let baked = Scene::from_mesh(
        "baked".into(),
        scene.mesh.clone(),
        scene.materials.clone(),
        scene.camera,
        scene.lights.clone(),
    )
    .expect("a scene of the baked world");
    let gbuffer = |scene: Scene| {
        let s = session_of(PIPELINE, scene);
        let req = request(&s, SIZE, &[]);
        let r = s.renderer(&req).expect("builds");
        frame(&s, &r);
        (
            read(&s, &r, "gbuffer.position"),
            read(&s, &r, "gbuffer.normal"),
        )
    };
    let (p_instanced, n_instanced) = gbuffer(scene);
    let (p_baked, n_baked) = gbuffer(baked);
    let diagonal = 900.0;
    let (mut compared, mut tilted) = (0, 0);
    for i in 0..p_baked.data.len() {
        let (a, b) = (p_instanced.data[i], p_baked.data[i]);
        if a[3] == 0.0 || b[3] == 0.0 {
            assert_eq!(a[3], b[3], "pixel {i}: geometry in both or neither");
            continue;
        }
        let (pa, pb) = (Vec3::new(a[0], a[1], a[2]), Vec3::new(b[0], b[1], b[2]));
        // An edge pixel may see another surface after a rounding of the rasteriser.
        if pa.distance(pb) > 1e-3 * diagonal || !bounds.contains(pb) {
            continue;
        }
        compared += 1;
        let (na, nb) = (n_instanced.data[i], n_baked.data[i]);
        let (na, nb) = (
            Vec3::new(na[0], na[1], na[2]),
            Vec3::new(nb[0], nb[1], nb[2]),
        );
        // The target holds f16s: compare directions, not lengths.
        if na.normalize().dot(nb.normalize()) < 0.9999 {
            if tilted < 5 {
                eprintln!("{i}: {na} vs {nb} at {pa}");
            }
            tilted += 1;
        }
    }
    eprintln!("{compared} bunny pixels compared, {tilted} normals apart by more than 0.8 degrees");
    assert!(compared > 300, "the bunny is in the picture: {compared}");
    assert!(
        tilted * 1000 <= compared,
        "{tilted} of {compared} normals differ from the CPU bake's"
    );
}

/// With VPL visibility on (a shadow ray per gather sample against the BVH of the scene's
/// triangles), the block moves a little, then jumps across the box: the BVH follows it (refitted,
/// the box's walls being most of the tree, both times), so each frame equals a fresh renderer's
/// with the block there (it fails with a tree left as it was); and the moves change the occluded
/// light.
fn the_visibility_bvh_follows_a_moved_object() {
    let block = (
        "block",
        "assets/models/cube.obj",
        Vec3::new(300.0, 60.0, 200.0),
        60.0,
    );
    let mut s = session_of(
        PIPELINE,
        scene_with("assets/scenes/cornell_box.ron", "bvh", &[block]),
    );
    let req = request(&s, SIZE, &["rsm.occlusion=true"]);
    let render = |s: &Session, r: &Renderer| {
        let inputs = s.frame_inputs(&req).expect("inputs");
        r.render(&s.gpu, &inputs).expect("renders")
    };
    let r = s.renderer(&req).expect("builds");
    render(&s, &r);
    assert_eq!(r.bvh_updates(), Some((1, 0)), "built for the first frame");
    let mut before = read(&s, &r, "indirect.visible");
    for (by, updates) in [
        (Vec3::new(-30.0, 0.0, 20.0), (1, 1)),
        (Vec3::new(-200.0, 0.0, 200.0), (1, 2)),
    ] {
        let moved = move_object(&mut s, "block", by);
        r.set_transforms(&moved).expect("moves");
        let report = render(&s, &r);
        assert!(
            report.steps.iter().any(|s| s == "occlusion"),
            "the occlusion pass reran: {:?}",
            report.steps
        );
        assert_eq!(r.bvh_updates(), Some(updates), "after moving by {by}");
        let after = read(&s, &r, "indirect.visible");
        assert!(
            bits(&after) != bits(&before),
            "the move changed the indirect light"
        );
        let fresh = s.renderer(&req).expect("builds");
        render(&s, &fresh);
        assert!(
            bits(&after) == bits(&read(&s, &fresh, "indirect.visible")),
            "the indirect light after moving by {by} equals a fresh renderer's"
        );
        before = after;
    }
}

/// An object behind the camera and behind the spot light (inside the scene's bounds, which a
/// second object far behind keeps as they are) moves: nothing sees it, so no pass runs and the
/// image is what it was. The same move of a block in the box reruns the passes that draw.
fn moving_an_object_nothing_sees_runs_no_pass() {
    let cube = "assets/models/cube.obj";
    let scene = scene_with(
        "assets/scenes/cornell_box_spot.ron",
        "unseen",
        &[
            ("block", cube, Vec3::new(180.0, 30.0, 120.0), 30.0),
            ("marker", cube, Vec3::new(278.0, 273.0, -2400.0), 20.0),
            ("hidden", cube, Vec3::new(400.0, 273.0, -2000.0), 20.0),
        ],
    );
    let mut s = session_of(PIPELINE, scene);
    let req = request(&s, SIZE, &[]);
    let r = s.renderer(&req).expect("builds");
    frame(&s, &r);
    let still = frame(&s, &r);
    assert!(
        still.steps.is_empty(),
        "a still frame runs nothing: {:?}",
        still.steps
    );
    let before = read(&s, &r, "hdr");
    let bounds = s.scene.bounds;
    let moved = move_object(&mut s, "hidden", Vec3::new(-100.0, 0.0, 0.0));
    assert_eq!(s.scene.bounds, bounds, "the move keeps the scene's bounds");
    r.set_transforms(&moved).expect("moves");
    let report = frame(&s, &r);
    assert!(
        report.steps.is_empty(),
        "nothing sees the hidden object, yet {:?} ran",
        report.steps
    );
    assert!(bits(&read(&s, &r, "hdr")) == bits(&before));

    let moved = move_object(&mut s, "block", Vec3::new(30.0, 0.0, 0.0));
    r.set_transforms(&moved).expect("moves");
    let report = frame(&s, &r);
    for step in ["gbuffer", "shadow.", "rsm."] {
        assert!(
            report.steps.iter().any(|s| s.starts_with(step)),
            "moving the block reruns {step}: {:?}",
            report.steps
        );
    }
}

/// The 24 cubes of cornell_box_cubes.ron share one mesh: every pass that draws them draws each
/// instance once (25 objects with the box), in one draw call per material of a run of
/// instances; and each cube is where its own transform puts it (positions of the G-buffer or the
/// RSM fall in every cube's bounds).
fn instancing_draws_each_instance_once_per_pass() {
    let scene = Scene::load(&repo("assets/scenes/cornell_box_cubes.ron")).expect("loads");
    let s = session_of(PIPELINE, scene);
    let req = request(&s, (320, 240), &[]);
    let r = s.renderer(&req).expect("builds");
    let inputs = s.frame_inputs(&req).expect("inputs");
    let report = r.render(&s.gpu, &inputs).expect("renders");
    let objects = s.scene.objects.len() as u32;
    assert_eq!(objects, 25);
    let box_draws = s.scene.meshes[s.scene.objects[0].mesh].mesh.draws.len() as u32;
    let cube_draws = s.scene.meshes[s.scene.objects[1].mesh].mesh.draws.len() as u32;
    for step in ["gbuffer", "shadow.sun", "rsm.sun"] {
        let k = report.steps.iter().position(|s| s == step).expect("ran");
        let drawn = report.drawn[k];
        assert_eq!(drawn.instances, objects, "{step} draws each instance once");
        assert_eq!(
            drawn.calls,
            box_draws + cube_draws,
            "{step}: the 24 cubes are one instanced draw per material"
        );
    }
    // Seen from the camera, some cubes of the ring hide behind others; from the sun, above,
    // none does: a cube counts if either view has it.
    let mut positions = read(&s, &r, "gbuffer.position").data;
    positions.extend(read(&s, &r, "rsm.sun.position").data);
    let mut seen = vec![0usize; s.scene.objects.len()];
    let transforms = s.scene.object_transforms();
    let cube_bounds = s.scene.meshes[s.scene.objects[1].mesh]
        .bounds
        .expect("the cube has bounds");
    for p in positions.iter().filter(|p| p[3] > 0.0) {
        let p = Vec3::new(p[0], p[1], p[2]);
        for (i, t) in transforms.iter().enumerate().skip(1) {
            let local = t.matrix().inverse().transform_point3(p);
            if cube_bounds.padded(0.01).contains(local) {
                seen[i] += 1;
            }
        }
    }
    let missing: Vec<&str> = (1..seen.len())
        .filter(|&i| seen[i] == 0)
        .map(|i| s.scene.objects[i].name.as_str())
        .collect();
    eprintln!("G-buffer and RSM texels per cube: {:?}", &seen[1..]);
    assert!(
        missing.is_empty(),
        "cubes not drawn where they stand: {missing:?}"
    );
}

tests!(
    Core: [light_maps_updated_in_part_equal_a_full_render],
    Gpu: [
        an_instance_draws_what_the_cpu_bake_places,
        the_visibility_bvh_follows_a_moved_object,
        moving_an_object_nothing_sees_runs_no_pass,
        instancing_draws_each_instance_once_per_pass,
    ],
);
