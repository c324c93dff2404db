//! `skylight_interior`: a closed hall lit only through a small opening in its roof. From the
//! sun most of its map is the roof's top and the walls' outsides, which face away from every
//! point inside: the case where sampling the map by flux wastes most samples.

use super::shapes::{GREEN, OCHRE, RED, Room, WHITE, cuboid, group, shell};

/// The inside of the hall (mm): 1600 wide (x), 800 high, 1200 deep (z).
pub const INSIDE: ([f64; 3], [f64; 3]) = ([0.0, 0.0, 0.0], [1600.0, 800.0, 1200.0]);
/// The opening through the roof (x and z; 300 x 250 mm, 3.5% of the roof's top).
pub const OPENING: ([f64; 2], [f64; 2]) = ([1000.0, 400.0], [1300.0, 650.0]);
const WALL: f64 = 40.0;
/// The gallery: a raised floor along the green wall (x 0..400), its top at y = 360.
const GALLERY_EDGE: f64 = 400.0;
const GALLERY_TOP: f64 = 360.0;
const STEPS: usize = 6;

pub fn room() -> Room {
    let (lo, hi) = INSIDE;
    let s = shell(cuboid(lo, hi), WALL);
    let (o0, o1) = OPENING;
    let hole = cuboid([o0[0], 0.0, o0[1]], [o1[0], 2000.0, o1[1]]);
    let gallery = cuboid(
        [0.0, GALLERY_TOP - 40.0, 0.0],
        [GALLERY_EDGE, GALLERY_TOP, 1200.0],
    );
    // A low parapet on the gallery's edge, open where the stairs arrive.
    let parapet = cuboid(
        [GALLERY_EDGE - 20.0, GALLERY_TOP, 0.0],
        [GALLERY_EDGE, 460.0, 900.0],
    );
    // Columns from floor to roof in a row along the red wall, the middle one standing in the
    // sunbeam from the floor up to about y = 580.
    let columns = [160.0, 560.0, 960.0]
        .map(|z| cuboid([1400.0, 0.0, z], [1480.0, 800.0, z + 80.0]))
        .to_vec();
    // Stairs against the back wall from the floor up to the gallery: step k is k * 60 high and
    // 100 deep, the highest one meeting the gallery's edge.
    let rise = GALLERY_TOP / STEPS as f64;
    let stairs = (1..=STEPS)
        .map(|k| {
            let x0 = GALLERY_EDGE + (STEPS - k) as f64 * 100.0;
            cuboid([x0, 0.0, 950.0], [x0 + 100.0, k as f64 * rise, 1200.0])
        })
        .collect();
    Room {
        stem: "skylight_interior",
        module: "skylight",
        description: "a closed hall lit only through an opening in its roof.\n\
# Inside x 0..1600, y 0..800, z 0..1200 (walls, floor and roof 40 mm thick); the opening\n\
# x 1000..1300, z 400..650. A gallery (a raised floor, top y = 360) along the green wall (x = 0)\n\
# with a parapet, stairs of six steps against the back wall up to it, and a row of three\n\
# columns (x 1180..1260) from floor to roof. The red wall is at x = 1600 (the camera's left).\n",
        groups: vec![
            group("floor", WHITE, vec![s.floor]),
            group("roof", WHITE, s.roof.around(&hole, 1)),
            group("green_wall", GREEN, vec![s.wall_neg_x]),
            group("red_wall", RED, vec![s.wall_pos_x]),
            group("front_wall", WHITE, vec![s.wall_neg_z]),
            group("back_wall", WHITE, vec![s.wall_pos_z]),
            group("gallery", WHITE, vec![gallery, parapet]),
            group("columns", WHITE, columns),
            group("stairs", OCHRE, stairs),
        ],
        materials: &[WHITE, RED, GREEN, OCHRE],
    }
}
