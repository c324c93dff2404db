//! What a view sees of an object's bounds: whether any of it is inside the view's clip volume
//! (objects outside are not drawn, and moving them does not rerun the pass), and which pixels
//! of the view's target it can cover (the region a partial re-render must redo).

use bounce_scene::Bounds;
use glam::{Mat4, Vec4};

/// The box's corners in clip space.
fn clip_corners(view_proj: &Mat4, bounds: &Bounds) -> [Vec4; 8] {
    bounds.corners().map(|c| *view_proj * c.extend(1.0))
}

/// Whether every corner is outside one plane of the clip volume (wgpu's: |x|, |y| <= w,
/// 0 <= z <= w): then nothing of the box can be rasterised. Conservative: a box that passes
/// may still be outside (beyond a frustum's corner), never the other way round.
fn outside(corners: &[Vec4; 8]) -> bool {
    let all = |f: fn(&Vec4) -> bool| corners.iter().all(f);
    all(|c| c.x > c.w)
        || all(|c| c.x < -c.w)
        || all(|c| c.y > c.w)
        || all(|c| c.y < -c.w)
        || all(|c| c.z < 0.0)
        || all(|c| c.z > c.w)
}

/// Whether the view may see anything of `bounds`. A box with a non-finite corner is kept: it
/// cannot be proven outside.
pub(crate) fn may_see(view_proj: &Mat4, bounds: &Bounds) -> bool {
    let corners = clip_corners(view_proj, bounds);
    if corners.iter().any(|c| !c.is_finite()) {
        return true;
    }
    !outside(&corners)
}

/// A rectangle of texels, `x0..x1` by `y0..y1` (rows from the top).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rect {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

impl Rect {
    pub fn whole(size: (u32, u32)) -> Rect {
        Rect {
            x0: 0,
            y0: 0,
            x1: size.0,
            y1: size.1,
        }
    }

    pub fn width(&self) -> u32 {
        self.x1.saturating_sub(self.x0)
    }

    pub fn height(&self) -> u32 {
        self.y1.saturating_sub(self.y0)
    }

    pub fn area(&self) -> u64 {
        u64::from(self.width()) * u64::from(self.height())
    }

    pub fn is_empty(&self) -> bool {
        self.area() == 0
    }

    pub fn union(&self, other: &Rect) -> Rect {
        if self.is_empty() {
            return *other;
        }
        if other.is_empty() {
            return *self;
        }
        Rect {
            x0: self.x0.min(other.x0),
            y0: self.y0.min(other.y0),
            x1: self.x1.max(other.x1),
            y1: self.y1.max(other.y1),
        }
    }

    pub fn intersects(&self, other: &Rect) -> bool {
        self.x0 < other.x1 && other.x0 < self.x1 && self.y0 < other.y1 && other.y0 < self.y1
    }
}

/// The texels of a `size` target that `bounds` may cover seen through `view_proj`: `None`
/// when it covers none; the whole target when a corner is behind the eye (its projection is
/// unbounded) or not finite. The rectangle has a texel of margin on every side, so rounding in
/// the projection cannot leave out a texel the rasteriser covers.
pub(crate) fn footprint(view_proj: &Mat4, bounds: &Bounds, size: (u32, u32)) -> Option<Rect> {
    let corners = clip_corners(view_proj, bounds);
    if corners.iter().any(|c| !c.is_finite()) {
        return Some(Rect::whole(size));
    }
    if outside(&corners) {
        return None;
    }
    // Distances a million times closer than the far plane are "at the eye".
    if corners.iter().any(|c| c.w <= 1e-6 * c.w.abs().max(1.0)) {
        return Some(Rect::whole(size));
    }
    let (mut lo, mut hi) = (glam::Vec2::splat(f32::INFINITY), glam::Vec2::NEG_INFINITY);
    for c in &corners {
        let ndc = glam::Vec2::new(c.x / c.w, c.y / c.w);
        lo = lo.min(ndc);
        hi = hi.max(ndc);
    }
    let (w, h) = (size.0 as f32, size.1 as f32);
    // NDC x right, y up; texel rows from the top.
    let x0 = ((lo.x * 0.5 + 0.5) * w).floor() - 1.0;
    let x1 = ((hi.x * 0.5 + 0.5) * w).ceil() + 1.0;
    let y0 = ((0.5 - hi.y * 0.5) * h).floor() - 1.0;
    let y1 = ((0.5 - lo.y * 0.5) * h).ceil() + 1.0;
    let clamp = |v: f32, max: u32| v.clamp(0.0, max as f32) as u32;
    let rect = Rect {
        x0: clamp(x0, size.0),
        y0: clamp(y0, size.1),
        x1: clamp(x1, size.0),
        y1: clamp(y1, size.1),
    };
    (!rect.is_empty()).then_some(rect)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn ortho() -> Mat4 {
        // x, y in [-1, 1], depth from 0 at z = 0 to 1 at z = -1: looking down -z.
        Mat4::from_cols(Vec4::X, Vec4::Y, -Vec4::Z, Vec4::W)
    }

    /// A perspective eye at the origin looking down -z (w = -z).
    fn perspective() -> Mat4 {
        Mat4::from_cols(
            Vec4::X,
            Vec4::Y,
            Vec4::new(0.0, 0.0, -1.0, -1.0),
            Vec4::new(0.0, 0.0, -0.1, 0.0),
        )
    }

    fn unit_box(centre: Vec3, half: f32) -> Bounds {
        Bounds::new(centre - Vec3::splat(half), centre + Vec3::splat(half))
    }

    #[test]
    fn a_box_beside_the_view_is_not_seen_and_one_inside_is() {
        let view = ortho();
        assert!(may_see(&view, &unit_box(Vec3::new(0.0, 0.0, -0.5), 0.1)));
        assert!(!may_see(&view, &unit_box(Vec3::new(3.0, 0.0, -0.5), 0.1)));
        assert!(!may_see(&view, &unit_box(Vec3::new(0.0, 0.0, 2.0), 0.1)));
        // Straddling an edge counts as seen.
        assert!(may_see(&view, &unit_box(Vec3::new(1.0, 0.0, -0.5), 0.1)));
        let nan = Bounds::new(Vec3::NAN, Vec3::ONE);
        assert!(
            may_see(&view, &nan),
            "what cannot be proven outside is kept"
        );
    }

    #[test]
    fn the_footprint_holds_the_projected_box_with_a_texel_of_margin() {
        let view = ortho();
        // x in [-0.5, 0], y in [0, 0.5]: the upper left quadrant's inner quarter.
        let b = Bounds::new(Vec3::new(-0.5, 0.0, -0.6), Vec3::new(0.0, 0.5, -0.4));
        let r = footprint(&view, &b, (100, 100)).unwrap();
        assert_eq!(
            r,
            Rect {
                x0: 24,
                y0: 24,
                x1: 51,
                y1: 51
            }
        );
        assert_eq!(
            footprint(&view, &unit_box(Vec3::new(5.0, 0.0, -0.5), 0.1), (8, 8)),
            None
        );
        // Behind a perspective eye: the whole map.
        let persp = perspective();
        let around = unit_box(Vec3::new(0.0, 0.0, 0.0), 1.0);
        assert_eq!(
            footprint(&persp, &around, (64, 32)),
            Some(Rect::whole((64, 32)))
        );
    }

    #[test]
    fn rects_unite_and_intersect() {
        let a = Rect {
            x0: 0,
            y0: 0,
            x1: 4,
            y1: 4,
        };
        let b = Rect {
            x0: 6,
            y0: 1,
            x1: 8,
            y1: 2,
        };
        assert!(!a.intersects(&b));
        let u = a.union(&b);
        assert_eq!((u.x0, u.y0, u.x1, u.y1), (0, 0, 8, 4));
        assert!(u.intersects(&b));
        assert_eq!(Rect::whole((3, 5)).area(), 15);
    }
}
