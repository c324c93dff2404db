//! Checks what the shipped rooms' suns light against their boxes with a small CPU ray caster:
//! through the skylight's opening only a patch of floor, the red wall's foot and a column; through
//! the occluder room's window the floor and the table, striped by the pillars; and what either sun
//! sees is nearly all outside (the claims of the scene files' comments).

mod common;

#[path = "../examples/make_rooms/mod_for_tests.rs"]
mod rooms;

use bounce_scene::{Light, Scene};
use common::assets;
use glam::DVec3;
use rooms::shapes::{Cuboid, Room};

/// The distance along `dir` from `origin` to where the ray enters `b`, if it does (slabs).
fn enters(origin: DVec3, dir: DVec3, b: &Cuboid) -> Option<f64> {
    let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
    for a in 0..3 {
        if dir[a].abs() < 1e-12 {
            if origin[a] <= b.min[a] || origin[a] >= b.max[a] {
                return None;
            }
            continue;
        }
        let (ta, tb) = (
            (b.min[a] - origin[a]) / dir[a],
            (b.max[a] - origin[a]) / dir[a],
        );
        t0 = t0.max(ta.min(tb));
        t1 = t1.min(ta.max(tb));
    }
    (t0 < t1).then_some(t0)
}

/// The group whose box the ray meets first, with the distance.
fn first_hit(room: &Room, origin: DVec3, dir: DVec3) -> Option<(f64, &'static str)> {
    room.groups
        .iter()
        .flat_map(|g| g.boxes.iter().map(move |b| (b, g.name)))
        .filter_map(|(b, name)| enters(origin, dir, b).map(|t| (t, name)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

fn sun_direction(stem: &str) -> DVec3 {
    let scene = Scene::load(&assets().join(format!("scenes/{stem}.ron"))).unwrap();
    let Light::Directional(sun) = &scene.lights[0] else {
        panic!("{stem}: a sun");
    };
    sun.direction.as_dvec3().normalize()
}

/// Points 10 mm apart over every face inside the room (`inside`), a hair off the face, each with
/// its group and whether the sun reaches it.
fn sunlit_points(room: &Room, inside: (DVec3, DVec3), dir: DVec3) -> Vec<(&str, DVec3, bool)> {
    let mut out = Vec::new();
    for g in &room.groups {
        for face in g.boxes.iter().flat_map(Cuboid::faces) {
            let [a, b, _, d] = face.corners;
            let (nu, nv) = (
                ((b - a).length() / 10.0) as usize,
                ((d - a).length() / 10.0) as usize,
            );
            for i in 0..nu.max(1) {
                for j in 0..nv.max(1) {
                    let (u, v) = (
                        (i as f64 + 0.5) / nu.max(1) as f64,
                        (j as f64 + 0.5) / nv.max(1) as f64,
                    );
                    let p = a + (b - a) * u + (d - a) * v + face.normal * 0.01;
                    if p.cmpgt(inside.0).all()
                        && p.cmplt(inside.1).all()
                        && face.normal.dot(dir) < 0.0
                    {
                        out.push((g.name, p, first_hit(room, p, -dir).is_none()));
                    }
                }
            }
        }
    }
    out
}

fn lit_groups(points: &[(&str, DVec3, bool)]) -> Vec<String> {
    let mut names: Vec<String> = points
        .iter()
        .filter(|p| p.2)
        .map(|p| p.0.to_owned())
        .collect();
    names.sort();
    names.dedup();
    names
}

fn inside(corners: ([f64; 3], [f64; 3])) -> (DVec3, DVec3) {
    (DVec3::from(corners.0), DVec3::from(corners.1))
}

#[test]
fn the_skylight_lights_a_patch_of_floor_the_red_wall_and_a_column() {
    let room = rooms::skylight::room();
    let points = sunlit_points(
        &room,
        inside(rooms::skylight::INSIDE),
        sun_direction(room.stem),
    );
    assert_eq!(lit_groups(&points), ["columns", "floor", "red_wall"]);
    let floor: Vec<_> = points.iter().filter(|p| p.0 == "floor").collect();
    let lit: Vec<_> = floor.iter().filter(|p| p.2).map(|p| p.1).collect();
    let share = lit.len() as f64 / floor.len() as f64;
    assert!(share > 0.01 && share < 0.05, "{share}");
    for p in &lit {
        assert!(p.x > 1340.0 && p.z > 580.0 && p.z < 870.0, "{p}");
    }
    let wall_top = points
        .iter()
        .filter(|p| p.0 == "red_wall" && p.2)
        .map(|p| p.1.y)
        .fold(0.0, f64::max);
    assert!(wall_top > 100.0 && wall_top < 160.0, "{wall_top}");
}

/// Rays from the sun over its map (the scene as it sees it, 5 mm apart): the share of those
/// that meet the scene whose first hit is inside the room.
fn share_of_the_suns_view_inside(room: &Room, corners: ([f64; 3], [f64; 3])) -> f64 {
    let dir = sun_direction(room.stem);
    let (lo, hi) = inside(corners);
    let side = dir.cross(DVec3::Y).normalize();
    let up = side.cross(dir);
    let centre = (lo + hi) / 2.0;
    let (mut inner, mut all) = (0usize, 0usize);
    for i in -300..300 {
        for j in -300..300 {
            let offset = side * f64::from(i) * 5.0 + up * f64::from(j) * 5.0;
            let origin = centre - dir * 5000.0 + offset;
            if let Some((t, _)) = first_hit(room, origin, dir) {
                all += 1;
                let p = origin + dir * t;
                inner += usize::from(p.cmpge(lo).all() && p.cmple(hi).all());
            }
        }
    }
    assert!(all > 10_000, "{}: the sun sees the scene", room.stem);
    inner as f64 / all as f64
}

/// The opening lets through a few percent of what the sun sees, the window a little more; the
/// rest is the roofs' tops and the walls' outsides, which face away from everything inside.
#[test]
fn most_of_each_suns_map_is_outside() {
    let skylight = share_of_the_suns_view_inside(&rooms::skylight::room(), rooms::skylight::INSIDE);
    assert!(skylight > 0.005 && skylight < 0.05, "{skylight}");
    let window = share_of_the_suns_view_inside(&rooms::occluders::room(), rooms::occluders::INSIDE);
    assert!(window > skylight && window < 0.1, "{window}");
}

#[test]
fn the_window_lights_the_floor_and_the_table_striped_by_the_pillars() {
    let room = rooms::occluders::room();
    let points = sunlit_points(
        &room,
        inside(rooms::occluders::INSIDE),
        sun_direction(room.stem),
    );
    let lit = lit_groups(&points);
    for expected in ["floor", "table", "pillars"] {
        assert!(lit.iter().any(|g| g == expected), "{expected}: {lit:?}");
    }
    for dark in ["blue_wall", "back_wall", "ceiling", "front_wall"] {
        assert!(!lit.iter().any(|g| g == dark), "{dark}: {lit:?}");
    }
    // The table's top is lit from x = 900 on, the floor from x = 410 to 900 round the table's
    // shadow.
    let xs = |group: &str, y: f64| {
        let lit = points
            .iter()
            .filter(|p| p.0 == group && p.2 && (p.1.y - y).abs() < 0.1);
        lit.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.1.x), hi.max(p.1.x))
        })
    };
    let (table_lo, table_hi) = xs("table", 300.01);
    assert!(
        table_lo > 890.0 && table_lo < 920.0 && table_hi > 1090.0,
        "{table_lo}..{table_hi}"
    );
    let (floor_lo, floor_hi) = xs("floor", 0.01);
    assert!(floor_lo > 400.0 && floor_lo < 430.0, "{floor_lo}");
    assert!(floor_hi > 880.0 && floor_hi < 920.0, "{floor_hi}");
    // Along z across the table's top, the pillars' shadows cut the light into stripes.
    let mut row: Vec<_> = points
        .iter()
        .filter(|p| p.0 == "table" && (p.1.y - 300.0).abs() < 0.1 && (p.1.x - 1005.0).abs() < 0.1)
        .map(|p| (p.1.z, p.2))
        .collect();
    row.sort_by(|a, b| a.0.total_cmp(&b.0));
    let runs = row.windows(2).filter(|w| w[0].1 && !w[1].1).count();
    assert!(runs >= 2, "{row:?}");
}
