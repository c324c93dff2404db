// The temporal gradients' strata (gradient.wgsl): the grid in blocks of STRATUM x STRATUM texels,
// each of which re-evaluates one texel's previous sample under this frame's light (A-SVGF,
// Schied, Peters and Dachsbacher, HPG 2018). The texel moves within its block from frame to
// frame (the same place in every block), so over a few frames of a moving light every texel
// of the grid is measured.

#import "sampling.wgsl"

const STRATUM: i32 = 3;

// The texel stratum `s` re-evaluates in the frame of `seed`.
fn stratum_texel(s: vec2<i32>, seed: u32) -> vec2<i32> {
    let h = pcg_hash(seed ^ 0x5bd1e995u) % u32(STRATUM * STRATUM);
    return s * STRATUM + vec2<i32>(i32(h) % STRATUM, i32(h) / STRATUM);
}

fn is_stratum_texel(texel: vec2<i32>, seed: u32) -> bool {
    return all(stratum_texel(texel / STRATUM, seed) == texel);
}
