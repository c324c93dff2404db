//! Axis-aligned bounds of the scene: what the camera's depth range and the light's orthographic
//! rectangle are fitted to.

use glam::Vec3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: Vec3,
    pub max: Vec3,
}

impl Bounds {
    pub fn new(min: Vec3, max: Vec3) -> Self {
        Self { min, max }
    }

    /// Smallest bounds containing every point; `None` for no points. Non-finite points are the
    /// caller's to reject (the OBJ loader does), they would poison min/max here.
    pub fn from_points(points: impl IntoIterator<Item = Vec3>) -> Option<Self> {
        let mut points = points.into_iter();
        let first = points.next()?;
        let mut bounds = Self::new(first, first);
        for p in points {
            bounds.include(p);
        }
        Some(bounds)
    }

    pub fn include(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    pub fn union(&self, other: &Bounds) -> Bounds {
        Bounds::new(self.min.min(other.min), self.max.max(other.max))
    }

    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    pub fn extent(&self) -> Vec3 {
        self.max - self.min
    }

    /// Length of the diagonal: the natural length scale of the scene, used wherever a tolerance
    /// must scale with the scene instead of being an absolute epsilon.
    pub fn diagonal(&self) -> f32 {
        self.extent().length()
    }

    pub fn corners(&self) -> [Vec3; 8] {
        let (a, b) = (self.min, self.max);
        [
            Vec3::new(a.x, a.y, a.z),
            Vec3::new(b.x, a.y, a.z),
            Vec3::new(a.x, b.y, a.z),
            Vec3::new(b.x, b.y, a.z),
            Vec3::new(a.x, a.y, b.z),
            Vec3::new(b.x, a.y, b.z),
            Vec3::new(a.x, b.y, b.z),
            Vec3::new(b.x, b.y, b.z),
        ]
    }

    /// The same bounds scaled about the origin (the scale-invariance tests use it); a negative
    /// factor keeps min <= max.
    pub fn scaled(&self, factor: f32) -> Bounds {
        let (a, b) = (self.min * factor, self.max * factor);
        Bounds::new(a.min(b), a.max(b))
    }

    /// The same bounds grown by `fraction` of the diagonal on every side.
    pub fn padded(&self, fraction: f32) -> Bounds {
        let pad = Vec3::splat(self.diagonal() * fraction);
        Bounds::new(self.min - pad, self.max + pad)
    }

    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    pub fn is_finite(&self) -> bool {
        self.min.is_finite() && self.max.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_points_spans_them() {
        let b =
            Bounds::from_points([Vec3::new(1.0, -2.0, 3.0), Vec3::new(-1.0, 2.0, 0.0)]).unwrap();
        assert_eq!(b.min, Vec3::new(-1.0, -2.0, 0.0));
        assert_eq!(b.max, Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(b.center(), Vec3::new(0.0, 0.0, 1.5));
        assert_eq!(b.extent(), Vec3::new(2.0, 4.0, 3.0));
        assert!((b.diagonal() - 29.0f32.sqrt()).abs() < 1e-6);
    }

    #[test]
    fn no_points_no_bounds() {
        assert_eq!(Bounds::from_points(std::iter::empty()), None);
    }

    #[test]
    fn corners_are_the_eight_combinations() {
        let b = Bounds::new(Vec3::ZERO, Vec3::ONE);
        let corners = b.corners();
        for (i, c) in corners.iter().enumerate() {
            assert!(b.contains(*c));
            for (j, d) in corners.iter().enumerate() {
                if i != j {
                    assert_ne!(c, d);
                }
            }
        }
    }

    #[test]
    fn scaled_keeps_min_below_max() {
        let b = Bounds::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(4.0, 5.0, 6.0)).scaled(-2.0);
        assert!(b.min.cmple(b.max).all());
        assert_eq!(b.min, Vec3::new(-8.0, -10.0, -12.0));
    }
}
