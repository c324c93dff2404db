//! `occluder_room`: a closed room lit by the sun through one window, full of thin parts that
//! occlude the light and its bounce: window bars, a row of thin pillars, a slatted shelf, a table
//! on thin legs. Most of what the camera sees is lit only by the bounce.

use super::shapes::{BLUE, Cuboid, GREEN, RED, Room, WHITE, cuboid, group, shell};

/// The inside (mm): 1400 wide (x), 700 high, 1000 deep (z).
pub const INSIDE: ([f64; 3], [f64; 3]) = ([0.0, 0.0, 0.0], [1400.0, 700.0, 1000.0]);
/// The window through the wall at x = 1400 (y and z).
pub const WINDOW: ([f64; 2], [f64; 2]) = ([300.0, 300.0], [620.0, 700.0]);
const WALL: f64 = 40.0;

/// A table: a top on four thin legs.
fn table() -> Vec<Cuboid> {
    let (x0, x1, z0, z1, top) = (800.0, 1100.0, 400.0, 700.0, 300.0);
    let leg = |x: f64, z: f64| cuboid([x, 0.0, z], [x + 15.0, top - 20.0, z + 15.0]);
    vec![
        cuboid([x0, top - 20.0, z0], [x1, top, z1]),
        leg(x0 + 10.0, z0 + 10.0),
        leg(x1 - 25.0, z0 + 10.0),
        leg(x0 + 10.0, z1 - 25.0),
        leg(x1 - 25.0, z1 - 25.0),
    ]
}

/// A shelf against the back wall: two side panels and five boards 10 mm thick.
fn shelf() -> Vec<Cuboid> {
    let (x0, x1, z0, z1) = (150.0, 600.0, 820.0, 1000.0);
    let mut parts = vec![
        cuboid([x0, 0.0, z0], [x0 + 15.0, 620.0, z1]),
        cuboid([x1 - 15.0, 0.0, z0], [x1, 620.0, z1]),
    ];
    parts.extend((0..5).map(|i| {
        let y = 20.0 + 150.0 * f64::from(i);
        cuboid([x0 + 15.0, y, z0], [x1 - 15.0, y + 10.0, z1])
    }));
    parts
}

pub fn room() -> Room {
    let (lo, hi) = INSIDE;
    let s = shell(cuboid(lo, hi), WALL);
    let (w0, w1) = WINDOW;
    let window = cuboid([0.0, w0[0], w0[1]], [2000.0, w1[0], w1[1]]);
    // The window's bars: one upright and one across, 10 mm, in the wall's outer half.
    let bars = vec![
        cuboid([1420.0, w0[0], 495.0], [1440.0, w1[0], 505.0]),
        cuboid([1420.0, 455.0, w0[1]], [1440.0, 465.0, w1[1]]),
    ];
    // Thin pillars (20 mm square, floor to ceiling) in a row between the window and the table,
    // 100 mm apart: the sunbeam crosses them and falls striped.
    let pillars = (0..7)
        .map(|i| {
            let z = 190.0 + 100.0 * f64::from(i);
            cuboid([1200.0, 0.0, z], [1220.0, 700.0, z + 20.0])
        })
        .collect();
    Room {
        stem: "occluder_room",
        module: "occluders",
        description: "a closed room lit through one window, full of thin occluders.\n\
# Inside x 0..1400, y 0..700, z 0..1000 (walls, floor and roof 40 mm thick); the window in the\n\
# wall at x = 1400 (the camera's left), y 250..550, z 300..700, with two 10 mm bars. Seven\n\
# pillars 20 mm square (x 1200..1220) stand in the sunbeam; a table (top x 700..1000, z\n\
# 450..750, y 280..300, red) on 15 mm legs; a shelf of five 10 mm boards against the back wall.\n",
        groups: vec![
            group("floor", WHITE, vec![s.floor]),
            group("ceiling", WHITE, vec![s.roof]),
            group("blue_wall", BLUE, vec![s.wall_neg_x]),
            group("window_wall", WHITE, s.wall_pos_x.around(&window, 0)),
            group("window_bars", WHITE, bars),
            group("front_wall", WHITE, vec![s.wall_neg_z]),
            group("back_wall", GREEN, vec![s.wall_pos_z]),
            group("pillars", WHITE, pillars),
            group("table", RED, table()),
            group("shelf", WHITE, shelf()),
        ],
        materials: &[WHITE, RED, GREEN, BLUE],
    }
}
