//! Vertex normals: generated from the geometry when the file has none, repaired where the file's
//! are unusable, normalised where they are merely not unit length.

use glam::DVec3;

use crate::mesh::LoadStats;

/// A file normal this far from unit length counts as "normalised" in the stats (every normal is
/// renormalised anyway, so the shader can rely on unit length).
const UNIT_TOLERANCE: f64 = 1e-4;

/// Accumulated face normals that cancel below this fraction of their summed magnitudes (a vertex
/// shared by two opposite faces) have no meaningful direction.
const CANCELLED: f64 = 1e-9;

/// Fallback for a vertex used by no kept triangle: any unit vector will do, it is never drawn.
const UNUSED: [f32; 3] = [0.0, 1.0, 0.0];

/// Area-weighted normals of `triangles` (counter-clockwise = front), one per vertex.
///
/// The cross product of two edges has the length of twice the triangle's area, so summing raw
/// cross products weights each face by its area. Computed in f64: the inputs may be at any scale.
pub(super) fn area_weighted(positions: &[[f32; 3]], triangles: &[[u32; 3]]) -> Vec<[f32; 3]> {
    let mut sum = vec![DVec3::ZERO; positions.len()];
    let mut magnitude = vec![0.0f64; positions.len()];
    let mut first_face = vec![None::<DVec3>; positions.len()];
    let p = |i: u32| DVec3::from(positions[i as usize].map(f64::from));
    for &[a, b, c] in triangles {
        let cross = (p(b) - p(a)).cross(p(c) - p(a));
        for v in [a, b, c] {
            let v = v as usize;
            sum[v] += cross;
            magnitude[v] += cross.length();
            first_face[v].get_or_insert(cross);
        }
    }
    (0..positions.len())
        .map(|v| {
            let n = if sum[v].length() > CANCELLED * magnitude[v] {
                sum[v]
            } else {
                // Opposite faces cancelled: use one of them rather than an arbitrary vector.
                match first_face[v] {
                    Some(face) => face,
                    None => return UNUSED,
                }
            };
            n.normalize().as_vec3().to_array()
        })
        .collect()
}

/// The normals to use for one object: the file's where usable, geometric ones otherwise.
/// `file` is `None` when the file gives no normal (or not one per vertex) for this object.
pub(crate) fn resolve(
    positions: &[[f32; 3]],
    triangles: &[[u32; 3]],
    file: Option<Vec<[f32; 3]>>,
    stats: &mut LoadStats,
) -> Vec<[f32; 3]> {
    let geometric = area_weighted(positions, triangles);
    let Some(file) = file else {
        stats.normals_generated |= !positions.is_empty();
        return geometric;
    };
    file.iter()
        .zip(geometric)
        .map(|(n, geometric)| {
            let n = DVec3::from(n.map(f64::from));
            let length = n.length();
            if !(length.is_finite() && length > 0.0) {
                stats.normals_repaired += 1;
                return geometric;
            }
            if (length - 1.0).abs() > UNIT_TOLERANCE {
                stats.normals_normalised += 1;
            }
            (n / length).as_vec3().to_array()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const QUAD: [[f32; 3]; 4] = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];

    #[test]
    fn counter_clockwise_faces_the_viewer() {
        let n = area_weighted(&QUAD, &[[0, 1, 2], [0, 2, 3]]);
        assert!(n.iter().all(|n| *n == [0.0, 0.0, 1.0]), "{n:?}");
    }

    #[test]
    fn larger_faces_weigh_more() {
        // A big face in XY (area 50, +Z) and a small one in XZ (area 5, -Y) sharing vertex 0.
        let p = [
            [0.0, 0.0, 0.0],
            [10.0, 0.0, 0.0],
            [0.0, 10.0, 0.0],
            [0.0, 0.0, -1.0],
        ];
        let n = area_weighted(&p, &[[0, 1, 2], [0, 3, 1]]);
        let n0 = glam::Vec3::from(n[0]);
        assert!(n0.z > 0.99 && n0.y < 0.0, "{n0}");
    }

    #[test]
    fn cancelling_faces_fall_back_to_one_of_them() {
        let n = area_weighted(&QUAD[..3], &[[0, 1, 2], [0, 2, 1]]);
        assert!(n.iter().all(|n| n[2].abs() == 1.0), "{n:?}");
    }

    #[test]
    fn broken_file_normals_are_repaired_and_long_ones_normalised() {
        let mut stats = LoadStats::default();
        let file = vec![
            [0.0, 0.0, 0.0],
            [f32::NAN, 0.0, 1.0],
            [0.0, 0.0, 3.0],
            [0.0, 0.0, 1.0],
        ];
        let n = resolve(&QUAD, &[[0, 1, 2], [0, 2, 3]], Some(file), &mut stats);
        assert!(n.iter().all(|n| *n == [0.0, 0.0, 1.0]), "{n:?}");
        assert_eq!(stats.normals_repaired, 2);
        assert_eq!(stats.normals_normalised, 1);
        assert!(!stats.normals_generated);
    }
}
