//! Exact visibility of the pixel lights (crate docs, "Visibility"): the rule that zeroes an
//! occluded VPL's contribution, and the occluders' triangles from plain mesh data.

use glam::{DVec3, Vec3};

use crate::ReferenceError;
use crate::vpl::PixelLight;

pub use bounce_bvh::Bvh;

/// `E_p * V`: the contribution `e` of `vpl` at receiver `x`, times 0 when `occluders` block the
/// segment from the VPL to the receiver. Only a contribution with a positive channel is tested
/// (the segment test is the expensive part, and a zero stays zero); an occluded one is multiplied
/// by 0 rather than replaced, so a NaN still reaches the output.
pub fn visible_contribution(occluders: Option<&Bvh>, vpl: &PixelLight, x: Vec3, e: DVec3) -> DVec3 {
    match occluders {
        Some(bvh) if e.cmpgt(DVec3::ZERO).any() && bvh.occluded_exact(vpl.position, x) => e * 0.0,
        _ => e,
    }
}

/// The triangles `[positions[i0], positions[i1], positions[i2]]` of an indexed triangle list
/// (three indices a triangle), as [`Bvh::build`] takes them. Checks the index count and every
/// index; degenerate triangles are left to the build, which skips and counts them.
pub fn indexed_triangles(
    positions: &[Vec3],
    indices: &[u32],
) -> Result<Vec<[Vec3; 3]>, ReferenceError> {
    if !indices.len().is_multiple_of(3) {
        return Err(ReferenceError::IndexCount {
            count: indices.len(),
        });
    }
    let vertex = |corner: usize| {
        let index = indices[corner];
        positions
            .get(index as usize)
            .copied()
            .ok_or(ReferenceError::IndexOutOfRange {
                corner,
                index,
                vertex_count: positions.len(),
            })
    };
    (0..indices.len() / 3)
        .map(|t| Ok([vertex(3 * t)?, vertex(3 * t + 1)?, vertex(3 * t + 2)?]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_indexed_list_becomes_its_triangles() {
        let positions = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        let triangles = indexed_triangles(&positions, &[0, 1, 2, 3, 2, 1]).expect("valid");
        assert_eq!(
            triangles,
            [[Vec3::ZERO, Vec3::X, Vec3::Y], [Vec3::Z, Vec3::Y, Vec3::X]]
        );
        assert_eq!(indexed_triangles(&positions, &[]), Ok(Vec::new()));
    }

    #[test]
    fn bad_index_lists_are_refused_with_the_culprit() {
        let positions = [Vec3::ZERO, Vec3::X, Vec3::Y];
        assert_eq!(
            indexed_triangles(&positions, &[0, 1]),
            Err(ReferenceError::IndexCount { count: 2 })
        );
        assert_eq!(
            indexed_triangles(&positions, &[0, 1, 2, 2, 1, 7]),
            Err(ReferenceError::IndexOutOfRange {
                corner: 5,
                index: 7,
                vertex_count: 3
            })
        );
    }

    #[test]
    fn only_positive_occluded_contributions_become_zero() {
        let wall = indexed_triangles(
            &[
                Vec3::new(-1.0, -1.0, 0.5),
                Vec3::new(1.0, -1.0, 0.5),
                Vec3::new(0.0, 1.0, 0.5),
            ],
            &[0, 1, 2],
        )
        .expect("valid");
        let bvh = Bvh::build(&wall);
        let vpl = PixelLight {
            flux: Vec3::ONE,
            position: Vec3::ZERO,
            normal: Vec3::Z,
        };
        let (behind, beside) = (Vec3::Z, Vec3::new(5.0, 0.0, 1.0));
        let e = DVec3::new(1.0, 2.0, 0.0);
        assert_eq!(
            visible_contribution(Some(&bvh), &vpl, behind, e),
            DVec3::ZERO
        );
        assert_eq!(visible_contribution(Some(&bvh), &vpl, beside, e), e);
        assert_eq!(visible_contribution(None, &vpl, behind, e), e);
        // A NaN channel survives the zeroing.
        let nan = DVec3::new(f64::NAN, 1.0, 0.0);
        assert!(
            visible_contribution(Some(&bvh), &vpl, behind, nan)
                .x
                .is_nan()
        );
    }
}
