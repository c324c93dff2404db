//! Choosing an up vector that is never parallel to a view direction. Shared by the camera and the
//! light so both degrade the same way.

use glam::Vec3;

/// Above this |cos| between the view direction and the requested up, the cross product that
/// builds the view basis loses too much precision; pick another up instead.
const PARALLEL_COS: f32 = 0.999;

/// Returns a unit up vector usable with the unit view direction `forward`: `preferred` when it is
/// usable, otherwise world +Y, otherwise world +Z (one of the two is always far from `forward`).
pub(crate) fn robust_up(forward: Vec3, preferred: Vec3) -> Vec3 {
    let candidates = [preferred.normalize_or_zero(), Vec3::Y, Vec3::Z];
    candidates
        .into_iter()
        .find(|up| *up != Vec3::ZERO && up.is_finite() && forward.dot(*up).abs() < PARALLEL_COS)
        // Unreachable for a unit `forward` (it cannot be within 2.6 degrees of both Y and Z), but
        // X keeps the function total.
        .unwrap_or(Vec3::X)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_a_usable_up() {
        assert_eq!(robust_up(Vec3::Z, Vec3::Y), Vec3::Y);
    }

    #[test]
    fn replaces_a_parallel_up() {
        assert_eq!(robust_up(Vec3::Y, Vec3::Y), Vec3::Z);
        assert_eq!(robust_up(-Vec3::Y, Vec3::Y), Vec3::Z);
        assert_eq!(robust_up(Vec3::X, Vec3::X), Vec3::Y);
    }

    #[test]
    fn replaces_a_zero_or_nan_up() {
        assert_eq!(robust_up(Vec3::Z, Vec3::ZERO), Vec3::Y);
        assert_eq!(robust_up(Vec3::Z, Vec3::NAN), Vec3::Y);
    }
}
