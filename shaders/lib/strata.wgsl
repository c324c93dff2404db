// The temporal gradients' strata (gradient.wgsl): the grid in blocks, each of which re-evaluates
// one texel's previous sample under this frame's light (A-SVGF, Schied, Peters and Dachsbacher,
// HPG 2018). `gradient.shade` holds one texel per block (pipelines/converge.ron sizes it by
// gradient.strata_divisor: 3x3 grid texels at the default interp.factor 2), so the passes on it
// run one invocation per block, not one per grid texel with most of them idle (on a SIMD
// device an idle lane beside a busy one costs as much). The texel moves within its block from
// frame to frame (the same place in every block), so over a few frames of a moving light every
// texel of the grid is measured.

#import "sampling.wgsl"

// The grid texels of a block on each axis, for a grid of `grid` texels and `strata` blocks.
fn stratum_block(grid: vec2<i32>, strata: vec2<i32>) -> vec2<i32> {
    return max((grid + strata - vec2<i32>(1)) / max(strata, vec2<i32>(1)), vec2<i32>(1));
}

// The grid texel stratum `s` re-evaluates in the frame of `seed`.
fn stratum_texel(s: vec2<i32>, block: vec2<i32>, seed: u32) -> vec2<i32> {
    let h = pcg_hash(seed ^ 0x5bd1e995u) % u32(block.x * block.y);
    return s * block + vec2<i32>(i32(h) % block.x, i32(h) / block.x);
}
