//! One triangle against one segment: the Möller–Trumbore test in f32 (what the shader runs) and
//! in f64 (the reference's exact visibility), and which input triangles are kept.

use glam::{DVec3, Vec3};

use crate::{T_MAX, T_MIN};

/// `|det|` below this is a segment parallel to the triangle's plane: a miss (f32 test only).
pub const DET_MIN: f32 = 1e-30;

/// A kept triangle as the traversal reads it: `v0` and the edges `e1 = v1 - v0`, `e2 = v2 - v0`,
/// formed once in f32 (so the CPU and the GPU test the very same numbers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    pub v0: Vec3,
    pub e1: Vec3,
    pub e2: Vec3,
}

impl Triangle {
    /// The triangle of vertices `v`, or `None` when it is skipped: a non-finite vertex, a
    /// non-finite f32 edge (coordinates near `f32::MAX` whose difference overflows), or zero area
    /// (the f64 cross product of its edges is exactly zero: collinear or coincident vertices).
    pub fn new(v: &[Vec3; 3]) -> Option<Self> {
        if !v.iter().all(|p| p.is_finite()) {
            return None;
        }
        let (e1, e2) = (v[1] - v[0], v[2] - v[0]);
        if !(e1.is_finite() && e2.is_finite()) {
            return None;
        }
        let (a, b, c) = (v[0].as_dvec3(), v[1].as_dvec3(), v[2].as_dvec3());
        if (b - a).cross(c - a) == DVec3::ZERO {
            return None;
        }
        Some(Self { v0: v[0], e1, e2 })
    }
}

/// A segment prepared for the f32 traversal: origin `o = from`, direction `d = to - from`, and
/// the per-axis reciprocal the slab test multiplies by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub o: Vec3,
    pub d: Vec3,
    pub inv: Vec3,
}

impl Segment {
    /// `None` when `from`, `to` or `to - from` is not finite: such a segment is never blocked
    /// (NaN must not decide a hit).
    pub fn new(from: Vec3, to: Vec3) -> Option<Self> {
        let d = to - from;
        if !(from.is_finite() && to.is_finite() && d.is_finite()) {
            return None;
        }
        // A zero or tiny component becomes 1e-30, so `(min - o) * inv` is never 0 * inf = NaN.
        let recip = |c: f32| 1.0 / if c.abs() > 1e-30 { c } else { 1e-30 };
        Some(Self {
            o: from,
            d,
            inv: Vec3::new(recip(d.x), recip(d.y), recip(d.z)),
        })
    }

    /// The slab test: whether the segment's parameter range `(T_MIN, T_MAX)` meets the box.
    pub fn hits_box(&self, min: Vec3, max: Vec3) -> bool {
        let t0 = (min - self.o) * self.inv;
        let t1 = (max - self.o) * self.inv;
        let lo = t0.min(t1);
        let hi = t0.max(t1);
        let tnear = lo.x.max(lo.y).max(lo.z);
        let tfar = hi.x.min(hi.y).min(hi.z);
        tnear <= tfar && tfar > T_MIN && tnear < T_MAX
    }

    /// Möller–Trumbore, two-sided: whether `tri` meets the segment at a `t` in `(T_MIN, T_MAX)`.
    /// Each rejection is written as "not accepted" so that a NaN rejects.
    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "a NaN determinant must reject"
    )]
    pub fn hits_triangle(&self, tri: &Triangle) -> bool {
        let p = self.d.cross(tri.e2);
        let det = tri.e1.dot(p);
        if !(det.abs() >= DET_MIN) {
            return false;
        }
        let inv_det = 1.0 / det;
        let s = self.o - tri.v0;
        let u = s.dot(p) * inv_det;
        if !(0.0..=1.0).contains(&u) {
            return false;
        }
        let q = s.cross(tri.e1);
        let v = self.d.dot(q) * inv_det;
        if !(v >= 0.0 && u + v <= 1.0) {
            return false;
        }
        let t = tri.e2.dot(q) * inv_det;
        t > T_MIN && t < T_MAX
    }
}

/// The segment of [`Segment`] in f64, for the exact test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactSegment {
    pub o: DVec3,
    pub d: DVec3,
    pub inv: DVec3,
}

impl ExactSegment {
    /// `None` when `from` or `to` is not finite (the f64 difference of finite f32s is finite).
    pub fn new(from: Vec3, to: Vec3) -> Option<Self> {
        if !(from.is_finite() && to.is_finite()) {
            return None;
        }
        let (o, d) = (from.as_dvec3(), to.as_dvec3() - from.as_dvec3());
        let recip = |c: f64| 1.0 / if c.abs() > 1e-300 { c } else { 1e-300 };
        Some(Self {
            o,
            d,
            inv: DVec3::new(recip(d.x), recip(d.y), recip(d.z)),
        })
    }

    /// The slab test in f64 on a box widened by `pad` on every side.
    pub fn hits_box(&self, min: DVec3, max: DVec3, pad: f64) -> bool {
        let t0 = (min - pad - self.o) * self.inv;
        let t1 = (max + pad - self.o) * self.inv;
        let lo = t0.min(t1);
        let hi = t0.max(t1);
        let tnear = lo.x.max(lo.y).max(lo.z);
        let tfar = hi.x.min(hi.y).min(hi.z);
        tnear <= tfar && tfar > f64::from(T_MIN) && tnear < f64::from(T_MAX)
    }

    /// Möller–Trumbore in f64 from the f32 vertices `v` (edges formed in f64, not the stored f32
    /// edges); only an exactly zero determinant counts as parallel.
    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "a NaN determinant must reject"
    )]
    pub fn hits_triangle(&self, v: &[Vec3; 3]) -> bool {
        let v0 = v[0].as_dvec3();
        let e1 = v[1].as_dvec3() - v0;
        let e2 = v[2].as_dvec3() - v0;
        let p = self.d.cross(e2);
        let det = e1.dot(p);
        if !(det.abs() > 0.0) {
            return false;
        }
        let inv_det = 1.0 / det;
        let s = self.o - v0;
        let u = s.dot(p) * inv_det;
        if !(0.0..=1.0).contains(&u) {
            return false;
        }
        let q = s.cross(e1);
        let v = self.d.dot(q) * inv_det;
        if !(v >= 0.0 && u + v <= 1.0) {
            return false;
        }
        let t = e2.dot(q) * inv_det;
        t > f64::from(T_MIN) && t < f64::from(T_MAX)
    }
}

/// Whether the triangle of vertices `v` blocks the segment, by the f32 test the BVH runs on each
/// of its triangles: what [`crate::Bvh::occluded`] computes over all triangles, without the tree.
/// A skipped triangle (see [`Triangle::new`]) never blocks.
pub fn triangle_blocks(v: &[Vec3; 3], from: Vec3, to: Vec3) -> bool {
    match (Triangle::new(v), Segment::new(from, to)) {
        (Some(tri), Some(segment)) => segment.hits_triangle(&tri),
        _ => false,
    }
}

/// [`triangle_blocks`] by the f64 test of [`crate::Bvh::occluded_exact`].
pub fn triangle_blocks_exact(v: &[Vec3; 3], from: Vec3, to: Vec3) -> bool {
    match (Triangle::new(v), ExactSegment::new(from, to)) {
        (Some(_), Some(segment)) => segment.hits_triangle(v),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRI: [Vec3; 3] = [Vec3::ZERO, Vec3::X, Vec3::Y];

    #[test]
    fn a_segment_through_the_interior_is_blocked_from_either_side() {
        let (a, b) = (Vec3::new(0.25, 0.25, -1.0), Vec3::new(0.25, 0.25, 1.0));
        assert!(triangle_blocks(&TRI, a, b));
        assert!(triangle_blocks(&TRI, b, a));
        assert!(triangle_blocks_exact(&TRI, a, b));
        assert!(triangle_blocks_exact(&TRI, b, a));
    }

    #[test]
    fn a_segment_outside_the_triangle_or_short_of_it_is_not_blocked() {
        // Past the hypotenuse u + v = 1.
        let (a, b) = (Vec3::new(0.6, 0.6, -1.0), Vec3::new(0.6, 0.6, 1.0));
        assert!(!triangle_blocks(&TRI, a, b));
        assert!(!triangle_blocks_exact(&TRI, a, b));
        // Stops before the plane.
        let c = Vec3::new(0.25, 0.25, -0.1);
        assert!(!triangle_blocks(&TRI, a.with_x(0.25).with_y(0.25), c));
    }

    #[test]
    fn endpoints_on_the_surface_do_not_block() {
        let on = Vec3::new(0.3, 0.2, 0.0);
        for far in [Vec3::new(0.3, 0.2, 1.0), Vec3::new(2.0, -1.0, 3.0)] {
            assert!(!triangle_blocks(&TRI, on, far));
            assert!(!triangle_blocks(&TRI, far, on));
            assert!(!triangle_blocks_exact(&TRI, on, far));
            assert!(!triangle_blocks_exact(&TRI, far, on));
        }
    }

    #[test]
    fn degenerate_and_non_finite_triangles_are_skipped() {
        assert!(Triangle::new(&[Vec3::ZERO, Vec3::X, Vec3::X * 2.0]).is_none());
        assert!(Triangle::new(&[Vec3::ONE; 3]).is_none());
        assert!(Triangle::new(&[Vec3::NAN, Vec3::X, Vec3::Y]).is_none());
        assert!(Triangle::new(&[Vec3::ZERO, Vec3::INFINITY, Vec3::Y]).is_none());
        let huge = Vec3::new(f32::MAX, 0.0, 0.0);
        assert!(Triangle::new(&[-huge, huge, Vec3::Y]).is_none());
        assert!(Triangle::new(&TRI).is_some());
    }

    #[test]
    fn non_finite_segments_are_never_blocked() {
        let a = Vec3::new(0.25, 0.25, -1.0);
        for b in [Vec3::NAN, Vec3::new(0.25, 0.25, f32::INFINITY)] {
            assert!(!triangle_blocks(&TRI, a, b));
            assert!(!triangle_blocks_exact(&TRI, a, b));
        }
        // Finite ends whose f32 difference overflows.
        let far = Vec3::new(0.25, 0.25, f32::MAX);
        assert!(!triangle_blocks(&TRI, -far, far));
    }

    #[test]
    fn the_slab_test_keeps_the_open_parameter_range() {
        let segment = Segment::new(Vec3::ZERO, Vec3::X).expect("finite");
        let unit = (Vec3::splat(-0.5), Vec3::splat(0.5));
        assert!(segment.hits_box(unit.0 + Vec3::X * 0.9, unit.1 + Vec3::X * 0.9));
        // A box wholly behind the origin or past the end.
        assert!(!segment.hits_box(unit.0 - Vec3::X, unit.1 - Vec3::X));
        assert!(!segment.hits_box(unit.0 + Vec3::X * 2.0, unit.1 + Vec3::X * 2.0));
        // Off to the side, along an axis where d is exactly 0.
        assert!(!segment.hits_box(unit.0 + Vec3::Y * 2.0, unit.1 + Vec3::Y * 2.0));
    }
}
