// Constants every shader means the same by.

const PI: f32 = 3.14159265358979;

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
