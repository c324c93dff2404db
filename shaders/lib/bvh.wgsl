// Visibility against the scene's triangles: an any-hit traversal of the BVH the engine builds
// from the geometry (a `SceneBvh` resource, bound at binding 17). The layout and the algorithm are
// the `bounce-bvh` crate's (its docs are the contract; its `occluded_packed` is this function in
// Rust, tested against a brute-force test of every triangle):
//   word 0: (node count, triangle count, first triangle word, 0) as u32 bits;
//   node n: words 1 + 2n, 2 + 2n: (min, first), (max, count); count 0: interior, children n + 1
//     and `first`; else a leaf of triangles first .. first + count;
//   triangle t: words tri + 3t .. tri + 3t + 2: v0, v1 - v0, v2 - v0.

@group(0) @binding(17) var<storage, read> scene_bvh: array<vec4<f32>>;

// The open segment's parametric range: the endpoints lie on surfaces (a VPL, a receiver), whose
// own triangles must not block it.
const BVH_T_MIN: f32 = 1e-4;
const BVH_T_MAX: f32 = 1.0 - 1e-4;
const BVH_STACK: u32 = 32u;

fn bvh_word_u32(i: u32) -> vec4<u32> {
    return bitcast<vec4<u32>>(scene_bvh[i]);
}

// Whether the slab test finds the box [lo, hi] on the segment o + t d, t in (T_MIN, T_MAX).
fn bvh_box_hit(lo: vec3<f32>, hi: vec3<f32>, o: vec3<f32>, inv: vec3<f32>) -> bool {
    let t0 = (lo - o) * inv;
    let t1 = (hi - o) * inv;
    let near = min(t0, t1);
    let far = max(t0, t1);
    let t_near = max(max(near.x, near.y), near.z);
    let t_far = min(min(far.x, far.y), far.z);
    return t_near <= t_far && t_far > BVH_T_MIN && t_near < BVH_T_MAX;
}

// Moller-Trumbore, two-sided, with the edges stored. Rejections are written as "not accepted".
fn bvh_triangle_hit(word: u32, o: vec3<f32>, d: vec3<f32>) -> bool {
    let v0 = scene_bvh[word].xyz;
    let e1 = scene_bvh[word + 1u].xyz;
    let e2 = scene_bvh[word + 2u].xyz;
    let p = cross(d, e2);
    let det = dot(e1, p);
    if !(abs(det) >= 1e-30) {
        return false;
    }
    let inv_det = 1.0 / det;
    let s = o - v0;
    let u = dot(s, p) * inv_det;
    if !(u >= 0.0 && u <= 1.0) {
        return false;
    }
    let q = cross(s, e1);
    let v = dot(d, q) * inv_det;
    if !(v >= 0.0 && u + v <= 1.0) {
        return false;
    }
    let t = dot(e2, q) * inv_det;
    return t > BVH_T_MIN && t < BVH_T_MAX;
}

fn bvh_finite(v: vec3<f32>) -> bool {
    return all(abs(v) <= vec3<f32>(3.4028235e38));
}

// Whether a triangle lies on the segment from `origin` to `end` (not at its ends): bounce-bvh's
// `occluded_packed`, line for line. Non-finite endpoints are never occluded (WGSL promises no
// NaN semantics, so no NaN may decide a hit). The visit bound only guards a malformed buffer.
fn occluded(origin: vec3<f32>, end: vec3<f32>) -> bool {
    let header = bitcast<vec4<u32>>(scene_bvh[0]);
    let node_count = header.x;
    let tri_off = header.z;
    let d = end - origin;
    if node_count == 0u || !(bvh_finite(origin) && bvh_finite(end) && bvh_finite(d)) {
        return false;
    }
    let tiny = vec3<f32>(1e-30);
    let inv = 1.0 / select(tiny, d, abs(d) > tiny);
    var stack: array<u32, BVH_STACK>;
    stack[0] = 0u;
    var len = 1u;
    var visits = 0u;
    while len > 0u && visits < node_count {
        visits += 1u;
        len -= 1u;
        let n = stack[len];
        let a = scene_bvh[1u + 2u * n];
        let b = scene_bvh[2u + 2u * n];
        if !bvh_box_hit(a.xyz, b.xyz, origin, inv) {
            continue;
        }
        let first = bitcast<u32>(a.w);
        let count = bitcast<u32>(b.w);
        if count > 0u {
            for (var t = first; t < first + count; t += 1u) {
                if bvh_triangle_hit(tri_off + 3u * t, origin, d) {
                    return true;
                }
            }
        } else if len + 2u <= BVH_STACK {
            // The right child below the left, so the left is visited next.
            stack[len] = first;
            stack[len + 1u] = n + 1u;
            len += 2u;
        }
    }
    return false;
}
