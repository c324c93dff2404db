use super::*;
use crate::mesh::LoadStats;

/// A box-shaped model from `min` to `max` (only its 8 corners and two triangles that use them
/// all matter to staging: the bounds).
fn model(min: Vec3, max: Vec3) -> LoadedObj {
    let b = Bounds::new(min, max);
    let positions: Vec<[f32; 3]> = b.corners().iter().map(|c| c.to_array()).collect();
    let mesh = Mesh {
        normals: vec![[0.0, 1.0, 0.0]; 8],
        uvs: vec![[0.0, 0.0]; 8],
        positions,
        indices: vec![0, 1, 2, 3, 4, 5, 6, 7, 0],
        draws: vec![Draw {
            first_index: 0,
            index_count: 9,
            material: 0,
        }],
    };
    LoadedObj {
        mesh,
        materials: vec![Material::default_material()],
        stats: LoadStats::default(),
        bounds: Some(b),
    }
}

fn staging(stage: Stage, up: UpAxis) -> Staging {
    Staging { stage, up }
}

/// The stage's quads as (corners, normal, material), from the mesh after the model's draw.
fn stage_quads_of(obj: &LoadedObj) -> Vec<([Vec3; 4], Vec3, usize)> {
    obj.mesh.draws[1..]
        .iter()
        .map(|d| {
            let i = &obj.mesh.indices[d.first_index as usize..][..6];
            let p = |k: u32| Vec3::from(obj.mesh.positions[k as usize]);
            let corners = [p(i[0]), p(i[1]), p(i[2]), p(i[5])];
            (
                corners,
                Vec3::from(obj.mesh.normals[i[0] as usize]),
                d.material,
            )
        })
        .collect()
}

#[test]
fn the_floor_is_under_the_bounds_and_wider_than_them() {
    let (min, max) = (Vec3::new(-1.0, 2.0, 3.0), Vec3::new(3.0, 5.0, 4.0));
    let mut obj = model(min, max);
    stage(&mut obj, staging(Stage::Floor, UpAxis::Y));
    let quads = stage_quads_of(&obj);
    assert_eq!(quads.len(), 1, "a floor only");
    let (corners, normal, material) = quads[0];
    assert_eq!(normal, Vec3::Y);
    assert_eq!(obj.materials[material].albedo, FLOOR_ALBEDO);
    for c in corners {
        assert_eq!(c.y, min.y, "the floor touches the model's lowest point");
    }
    let floor = Bounds::from_points(corners).unwrap();
    // The model's footprint and a margin as wide as the model is tall (its shadow) fit on it.
    let height = max.y - min.y;
    assert!(floor.min.x <= min.x - height && floor.max.x >= max.x + height);
    assert!(floor.min.z <= min.z - height && floor.max.z >= max.z + height);
    // The triangles face up: counter-clockwise seen from above.
    let n = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
    assert!(n.normalize().dot(Vec3::Y) > 0.999, "{n}");
    // The scene's bounds grew over the floor.
    let bounds = obj.bounds.unwrap();
    assert!(bounds.contains(floor.min) && bounds.contains(floor.max));
}

#[test]
fn the_camera_looks_at_the_centre_from_the_front_at_three_quarters() {
    let (min, max) = (Vec3::new(-1.0, 0.0, -0.5), Vec3::new(1.0, 1.5, 0.5));
    let mut obj = model(min, max);
    let staged = stage(&mut obj, staging(Stage::Floor, UpAxis::Y));
    let camera = staged.camera;
    let centre = Bounds::new(min, max).center();
    assert!(camera.validate().is_ok());
    assert!((camera.target - centre).length() < 1e-6);
    let to_camera = (camera.position - centre).normalize();
    // In front: three quarters from +Z (glTF's front) and from -X (the bunny's), a little above.
    let azimuth = to_camera.x.atan2(to_camera.z).to_degrees();
    assert!(azimuth < -30.0 && azimuth > -60.0, "azimuth {azimuth}");
    let elevation = to_camera.y.asin().to_degrees();
    assert!(elevation > 5.0 && elevation < 45.0, "elevation {elevation}");
    assert_eq!(camera.up, Vec3::Y);
    // The whole model is in view at 16:9 and 1:1.
    for aspect in [16.0 / 9.0, 1.0] {
        let vp = camera.view_projection(aspect, obj.bounds.as_ref());
        for c in Bounds::new(min, max).corners() {
            let ndc = vp.project_point3(c);
            assert!(
                ndc.x.abs() <= 1.0 && ndc.y.abs() <= 1.0 && (0.0..=1.0).contains(&ndc.z),
                "{c} -> {ndc}"
            );
        }
    }
}

#[test]
fn the_light_comes_down_from_the_cameras_side() {
    let mut obj = model(Vec3::ZERO, Vec3::ONE);
    let staged = stage(&mut obj, staging(Stage::Floor, UpAxis::Y));
    let d = staged.light.direction;
    assert!((d.length() - 1.0).abs() < 1e-6);
    assert!(staged.light.validate().is_ok());
    // Travelling down, steeply enough for a short shadow, not straight down (it would hide it).
    let elevation = (-d.y).asin().to_degrees();
    assert!(
        elevation > 30.0 && elevation < 70.0,
        "elevation {elevation}"
    );
    // Towards the light and towards the camera are on the same side, seen from above.
    let to_light = Vec3::new(-d.x, 0.0, -d.z).normalize();
    let c = staged.camera;
    let to_camera =
        Vec3::new(c.position.x - c.target.x, 0.0, c.position.z - c.target.z).normalize();
    let cos = to_light.dot(to_camera);
    assert!(
        cos > 0.5,
        "light and camera {} degrees apart",
        cos.acos().to_degrees()
    );
    // But not from behind the camera: the shadow falls beside the model, where it shows.
    assert!(cos < 0.95, "the shadow would hide behind the model");
    // The floor faces the light.
    assert!(Vec3::Y.dot(-d) > 0.5);
}

#[test]
fn a_z_up_model_is_turned_to_stand_on_the_floor() {
    // Tall along Z (a column), its front towards -Y as z-up tools write it.
    let (min, max) = (Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 10.0));
    let mut obj = model(min, max);
    let top = obj
        .mesh
        .positions
        .iter()
        .position(|p| p[2] == 10.0)
        .unwrap();
    let front = obj
        .mesh
        .positions
        .iter()
        .position(|p| p[1] == -1.0)
        .unwrap();
    stage(&mut obj, staging(Stage::Floor, UpAxis::Z));
    assert_eq!(obj.mesh.positions[top][1], 10.0, "+Z became +Y");
    assert_eq!(obj.mesh.positions[front][2], 1.0, "the -Y front became +Z");
    let (corners, normal, _) = stage_quads_of(&obj)[0];
    assert_eq!(normal, Vec3::Y);
    for c in corners {
        assert_eq!(c.y, 0.0, "the floor is under the column's foot");
    }
    // The column stands: its height is along the camera's up.
    let bounds = obj.bounds.unwrap();
    assert!((bounds.extent().y - 10.0).abs() < 1e-5);
    // Normals turn with the positions.
    assert_eq!(obj.mesh.normals[0], [0.0, 0.0, -1.0]);
    // The same model declared y-up lies along Z: the floor is under its side.
    let mut lying = model(min, max);
    stage(&mut lying, staging(Stage::Floor, UpAxis::Y));
    assert_eq!(stage_quads_of(&lying)[0].0[0].y, -1.0);
}

#[test]
fn the_box_adds_a_back_and_a_side_wall_facing_in() {
    let (min, max) = (Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 2.0, 1.0));
    let mut obj = model(min, max);
    let staged = stage(&mut obj, staging(Stage::Box, UpAxis::Y));
    let quads = stage_quads_of(&obj);
    assert_eq!(quads.len(), 3, "floor and two walls");
    let centre = Bounds::new(min, max).center();
    let to_light = -staged.light.direction;
    let to_camera = staged.camera.position - centre;
    for (corners, normal, material) in &quads[1..] {
        let mid = corners.iter().copied().sum::<Vec3>() / 4.0;
        // Each wall faces the model, the camera and the light: it is seen from inside and lit.
        assert!(normal.dot(centre - mid) > 0.0, "{normal}");
        assert!(normal.dot(staged.camera.position - mid) > 0.0, "{normal}");
        assert!(normal.dot(to_light) > 0.0, "{normal} unlit");
        let n = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
        assert!(n.normalize().dot(*normal) > 0.999, "winding of {normal}");
        // Taller than the model.
        assert!(corners.iter().any(|c| c.y > max.y));
        assert!(*material >= 1);
    }
    // The walls stand behind the model and on the side away from the camera.
    let back = quads.iter().find(|q| q.1 == Vec3::Z).unwrap();
    assert!(back.0[0].z < min.z && to_camera.z > 0.0);
    let side = quads.iter().find(|q| q.1 == -Vec3::X).unwrap();
    assert!(side.0[0].x > max.x && to_camera.x < 0.0);
    assert_eq!(obj.materials[side.2].albedo, SIDE_WALL_ALBEDO);
    // The model keeps its material.
    assert_eq!(obj.mesh.draws[0].material, 0);
    assert_eq!(obj.materials[0], Material::default_material());
}

#[test]
fn no_stage_adds_nothing_but_still_frames_and_lights() {
    let mut obj = model(Vec3::ZERO, Vec3::ONE);
    let before = obj.mesh.clone();
    let staged = stage(&mut obj, staging(Stage::None, UpAxis::Y));
    assert_eq!(obj.mesh, before);
    assert_eq!(obj.bounds, Some(Bounds::new(Vec3::ZERO, Vec3::ONE)));
    assert!(staged.camera.position.z > 0.5 && staged.camera.position.x < 0.5);
}

#[test]
fn an_empty_model_gets_no_stage_and_a_valid_camera() {
    let mut obj = LoadedObj {
        mesh: Mesh::default(),
        materials: Vec::new(),
        stats: LoadStats::default(),
        bounds: None,
    };
    for stage_kind in [Stage::None, Stage::Floor, Stage::Box] {
        for up in [UpAxis::Y, UpAxis::Z] {
            let staged = stage(&mut obj, staging(stage_kind, up));
            assert_eq!(obj.mesh.triangle_count(), 0);
            assert!(obj.bounds.is_none());
            assert!(staged.camera.validate().is_ok());
            assert!(staged.light.validate().is_ok());
        }
    }
}

#[test]
fn the_stage_scales_with_the_model() {
    let small = model(Vec3::ZERO, Vec3::splat(1e-3));
    let large = model(Vec3::ZERO, Vec3::splat(1e3));
    let (mut a, mut b) = (small, large);
    let sa = stage(&mut a, staging(Stage::Box, UpAxis::Y));
    let sb = stage(&mut b, staging(Stage::Box, UpAxis::Y));
    let ea = a.bounds.unwrap().extent() * 1e6;
    let eb = b.bounds.unwrap().extent();
    assert!(
        (ea - eb).abs().max_element() < 1e-2 * eb.max_element(),
        "{ea} {eb}"
    );
    assert!((sa.camera.position * 1e6 - sb.camera.position).length() < 1e-2);
    assert_eq!(sa.light.direction, sb.light.direction);
}
