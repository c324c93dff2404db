// Constants every shader means the same by.

const PI: f32 = 3.14159265358979;

// The largest finite half float: a 16-bit float texel stores anything above it as infinity (a
// surface beside a bright point light can send more radiance than that).
const HALF_MAX: f32 = 65504.0;

// `v` rounded to the nearest half float (ties to even) within the finite ones: what a value bound
// for a 16-bit float texel goes through first, so that the store keeps it exactly whichever way
// the device converts. Vulkan lets the conversion round towards zero, and lavapipe does: a moving
// average stored that way loses half a unit in the last place a frame on average, which the
// colour history compounds into a darker image (docs/converging.md#memory measures it).
fn half_nearest(v: vec4<f32>) -> vec4<f32> {
    let c = clamp(v, vec4<f32>(-HALF_MAX), vec4<f32>(HALF_MAX));
    // c = fract 2^exp with |fract| in [0.5, 1): a half keeps 11 significant bits, and below its
    // smallest normal value (2^-14) steps of 2^-24.
    let step = max(frexp(c).exp, vec4<i32>(-13)) - 11;
    return ldexp(round(ldexp(c, -step)), step);
}

// (k / d, k % d) for d > 0 without an integer division, which llvmpipe (lavapipe, and OpenGL on
// llvmpipe) runs lane by lane, several times the cost of a texture load. The f32 quotient is
// within a few units of the true one (exact operands below 2^24, within 4 of them below 2^26),
// and the remainder's range corrects it.
fn div_rem(k: u32, d: u32) -> vec2<u32> {
    let di = i32(d);
    var q = i32(floor(f32(k) / f32(d)));
    var r = i32(k) - q * di;
    while r < 0 {
        q -= 1;
        r += di;
    }
    while r >= di {
        q += 1;
        r -= di;
    }
    return vec2<u32>(u32(q), u32(r));
}
