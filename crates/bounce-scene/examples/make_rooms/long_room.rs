//! `long_room_spot`: a hall six times longer than wide, lit by one spot from its near end: the
//! spot's map covers distances from a few centimetres to the far wall, and the bounce must
//! reach along the whole length.

use super::shapes::{Cuboid, GREEN, RED, Room, WHITE, cuboid, group, shell};

/// The inside (mm): 600 wide (x), 500 high, 3600 long (z).
pub const INSIDE: ([f64; 3], [f64; 3]) = ([0.0, 0.0, 0.0], [600.0, 500.0, 3600.0]);
const WALL: f64 = 40.0;
/// Where the pilasters and the beams across the ceiling stand along the hall.
const BAYS: [f64; 5] = [600.0, 1200.0, 1800.0, 2400.0, 3000.0];

/// Pilasters (60 mm out from each wall, 80 mm wide, full height) at every bay.
fn pilasters() -> Vec<Cuboid> {
    BAYS.iter()
        .flat_map(|&z| {
            [
                cuboid([0.0, 0.0, z - 40.0], [60.0, 500.0, z + 40.0]),
                cuboid([540.0, 0.0, z - 40.0], [600.0, 500.0, z + 40.0]),
            ]
        })
        .collect()
}

/// Beams across the ceiling between the pilasters, 60 mm deep and 80 mm wide.
fn beams() -> Vec<Cuboid> {
    BAYS.iter()
        .map(|&z| cuboid([60.0, 440.0, z - 40.0], [540.0, 500.0, z + 40.0]))
        .collect()
}

pub fn room() -> Room {
    let (lo, hi) = INSIDE;
    let s = shell(cuboid(lo, hi), WALL);
    Room {
        stem: "long_room_spot",
        module: "long_room",
        description: "a closed hall six times longer than wide, for a spot light.\n\
# Inside x 0..600, y 0..500, z 0..3600 (walls, floor and roof 40 mm thick); the red wall at\n\
# x = 600 (the camera's left, looking along +z), the green one at x = 0. Pilasters 60 mm out\n\
# from both walls and beams 60 mm under the ceiling at z = 600, 1200, 1800, 2400, 3000.\n",
        groups: vec![
            group("floor", WHITE, vec![s.floor]),
            group("ceiling", WHITE, vec![s.roof]),
            group("green_wall", GREEN, vec![s.wall_neg_x]),
            group("red_wall", RED, vec![s.wall_pos_x]),
            group("near_wall", WHITE, vec![s.wall_neg_z]),
            group("far_wall", WHITE, vec![s.wall_pos_z]),
            group("pilasters", WHITE, pilasters()),
            group("beams", WHITE, beams()),
        ],
        materials: &[WHITE, RED, GREEN],
    }
}
