//! When to estimate again while the scene moves: after a light or an object has moved more than
//! a threshold since the last estimate (the estimates take a small frame and a few thousand
//! rays: too much for every frame, and they would not change between two frames anyway).

use glam::Vec3;

/// The points the last estimate was made at (lights' positions and directions, objects'
/// placements, as the caller marks them), and how far one may move before the next.
#[derive(Debug, Clone, PartialEq)]
pub struct Tracker {
    /// The farthest a marker may move (scene units) before the estimates are made again.
    pub threshold: f32,
    at: Option<Vec<Vec3>>,
}

impl Tracker {
    /// A tracker that has not estimated yet: the first [`Tracker::moved_far`] is true.
    pub fn new(threshold: f32) -> Self {
        Self {
            threshold,
            at: None,
        }
    }

    /// Whether the estimates are stale at `markers`: none yet, another number of markers (a
    /// light or object added), or one of them more than the threshold from where it was.
    pub fn moved_far(&self, markers: &[Vec3]) -> bool {
        match &self.at {
            None => true,
            Some(at) => {
                at.len() != markers.len()
                    || at
                        .iter()
                        .zip(markers)
                        .any(|(a, b)| a.distance(*b) > self.threshold)
            }
        }
    }

    /// The estimates were made at `markers`.
    pub fn mark(&mut self, markers: Vec<Vec3>) {
        self.at = Some(markers);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimates_again_only_past_the_threshold() {
        let mut t = Tracker::new(1.0);
        assert!(t.moved_far(&[Vec3::ZERO]));
        t.mark(vec![Vec3::ZERO, Vec3::X]);
        assert!(!t.moved_far(&[Vec3::new(0.0, 0.9, 0.0), Vec3::X]));
        assert!(t.moved_far(&[Vec3::new(0.0, 1.1, 0.0), Vec3::X]));
        assert!(t.moved_far(&[Vec3::ZERO, Vec3::new(2.5, 0.0, 0.0)]));
        // Small steps add up: the distance is from the last estimate, not the last frame.
        assert!(t.moved_far(&[Vec3::ZERO, Vec3::new(2.05, 0.0, 0.0)]));
        assert!(t.moved_far(&[Vec3::ZERO]), "a light removed");
    }
}
