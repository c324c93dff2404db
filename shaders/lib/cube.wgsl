// A cube map's texels: the direction of each, the texel each direction reads, and each's solid
// angle. Shared by the cube's gathers (lib/rsm_cube.wgsl) and its importance
// (rsm_importance_cube.wgsl).

#import "math.wgsl"

// The direction of the centre of texel t (xy texel, z face) of a res x res cube face: the inverse
// of `cube_texel`'s table, (sc, tc) = (s, t) in [-1, 1] across the face.
fn texel_direction(t: vec3<i32>, res: i32) -> vec3<f32> {
    let st = (vec2<f32>(t.xy) + 0.5) / f32(res) * 2.0 - 1.0;
    let s = st.x;
    let u = st.y;
    switch t.z {
        case 1: { return vec3<f32>(-1.0, -u, s); }
        case 2: { return vec3<f32>(s, 1.0, u); }
        case 3: { return vec3<f32>(s, -1.0, -u); }
        case 4: { return vec3<f32>(s, -u, 1.0); }
        case 5: { return vec3<f32>(-s, -u, -1.0); }
        default: { return vec3<f32>(1.0, -u, -s); }
    }
}

// The layer and the texel a texture_cube lookup in direction `d` reads: the face of d's major
// axis and (s, t) = ((sc / |ma| + 1) / 2, (tc / |ma| + 1) / 2), exactly
// bounce_scene::light::cube::cube_face_uv (ties to x, then y, then z). (face, texel) in xyz;
// a zero or non-finite direction gives w = 0.
fn cube_texel(d: vec3<f32>, res: i32) -> vec4<i32> {
    let a = abs(d);
    // The major axis k, its sign and its magnitude.
    var k = 2;
    if a.x >= a.y && a.x >= a.z {
        k = 0;
    } else if a.y >= a.z {
        k = 1;
    }
    let positive = d[k] > 0.0;
    let s = select(-1.0, 1.0, positive);
    let ma = a[k];
    let face = 2 * k + select(1, 0, positive);
    // (sc, tc) of the table: +-x (-+z, -y), +-y (x, +-z), +-z (+-x, -y).
    var sc = s * d.x;
    var tc = -d.y;
    if k == 0 {
        sc = -s * d.z;
    } else if k == 1 {
        sc = d.x;
        tc = s * d.z;
    }
    if !(ma > 0.0 && ma < 3.0e38) {
        return vec4<i32>(0);
    }
    let st = vec2<f32>(0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0)) * f32(res);
    let texel = clamp(vec2<i32>(floor(st)), vec2<i32>(0), vec2<i32>(res - 1));
    return vec4<i32>(texel, face, 1);
}

// The solid angle of texel (tx, ty) of a res x res face.
fn texel_solid_angle(t: vec2<i32>, res: i32) -> f32 {
    let delta = 2.0 / f32(res);
    let u = (f32(t.x) + 0.5) * delta - 1.0;
    let v = 1.0 - (f32(t.y) + 0.5) * delta;
    let r2 = 1.0 + u * u + v * v;
    return delta * delta / (r2 * sqrt(r2));
}

// Texel p of the six faces seen as one strip of 6 res x res texels, face after face, as a cube
// texel (xy texel, z face).
fn strip_texel(p: vec2<i32>, res: i32) -> vec3<i32> {
    let face_x = div_rem(u32(p.x), u32(res));
    return vec3<i32>(i32(face_x.y), p.y, i32(face_x.x));
}
