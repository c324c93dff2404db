//! The light maps of a point light: the cube's texels are where the lookup finds them, and the
//! map views skip cube maps.

use super::*;

/// The point light's cube RSM is where the shaders look it up: the surface stored in texel
/// (face, s, t) lies in a direction from the lamp that `cube_face_uv` (the face selection the
/// shaders mirror) maps back to that face and texel, to half a texel.
fn cube_rsm_texels_are_where_the_lookup_finds_them() {
    let s = session(PIPELINE, POINT);
    let lamp = point_of(&s).position;
    let res = 64u32;
    let req = request(&s, SIZE, &["rsm.size=64"]);
    let (renderer, _) = s.render(&req).expect("frame renders");
    let position = read(&s, &renderer, "rsm.bulb.position");
    assert_eq!((position.width, position.height), (res, 6 * res));
    let (mut checked, mut worst, mut elsewhere) = (0, 0.0f32, 0);
    for face in 0..6 {
        for t in 0..res {
            for u in 0..res {
                let p = position.data[((face * res + t) * res + u) as usize];
                if p[3] < 0.5 {
                    continue;
                }
                let (found, st) = cube_face_uv(xyz(p) - lamp);
                let expected = bounce_scene::glam::Vec2::new(u as f32 + 0.5, t as f32 + 0.5);
                let off = (st * res as f32 - expected).abs().max_element();
                // On an edge both faces hold the same direction: compare the texel only when the
                // lookup picks the face that rendered it.
                if found as u32 == face {
                    worst = worst.max(off);
                    checked += 1;
                } else {
                    elsewhere += 1;
                }
            }
        }
    }
    eprintln!(
        "cube RSM: {checked} texels, worst offset {worst:.3} texels; {elsewhere} looked up on \
         another face"
    );
    // The floor fills the -Y face, the walls most of +X, -X and +Z (the top and front are open).
    assert!(
        checked > 2 * 64 * 64,
        "only {checked} texels hold a surface"
    );
    // Only texels on a face's edge may be found on the next face (rounding of equal coordinates).
    assert!(
        elsewhere <= 4 * 6 * 64,
        "{elsewhere} texels are found on another face"
    );
    assert!(
        worst <= 0.55,
        "a texel is {worst} texels from where the lookup finds it"
    );
}

/// The light-map views show a 2D map: the first light's that has one. A cube is not shown (the
/// display pass samples a 2D texture: binding it was a GPU validation error), so a scene lit only
/// by a point light has no `rsm-flux` view, and the mixed scene shows the sun's.
fn light_map_views_skip_cube_maps() {
    for (scene, expected) in [
        (POINT, None),
        (MIXED, Some("rsm.sun.flux")),
        (SPOT, Some("rsm.lamp.flux")),
    ] {
        let s = session(PIPELINE, scene);
        let views = &s.graph.loaded.pipeline.views;
        let shown = views.get("rsm-flux").map(|v| v.resource.as_str());
        assert_eq!(shown, expected, "{scene}");
        if expected.is_some() {
            let mut req = request(&s, (32, 24), &[]);
            req.view = Some("rsm-flux".to_owned());
            s.render(&req).expect("the view renders");
        }
    }
}

tests!(Gpu: [
    cube_rsm_texels_are_where_the_lookup_finds_them,
    light_map_views_skip_cube_maps,
]);
