// The `map` sampler's strategies (lib/rsm_map.wgsl for a 2D map, lib/rsm_cube.wgsl for a cube,
// whose six faces it sees as one map of 6 res x res texels, face after face): where each draws a
// texel, and the balance heuristic's density of a texel over all of them. A texel p drawn by
// block k counts f(p) / sum_l n_l pdf_l(p), n_l the block sizes: the whole map's sum without
// bias, whatever the blocks and the importance (the whole map is always one of them).
//
// Blocks: 0 the whole map, uniformly; 1 to 3 squares of half-side 2, 8 and 32 texels around the
// receiver's own texel, where 1/d^2 makes the integrand peak (when it has one); and the
// importance strategy, when its clusters are there.

#import "sampling.wgsl"

const MAP_WINDOWS: u32 = 3u;

fn window_half(l: u32) -> i32 {
    return i32(2u << (2u * (l - 1u)));
}

// The importance strategy's clusters (rsm_importance.wgsl): the map in IMPORTANCE_SIDE^2
// rectangles, the inclusive sums of their probabilities, and the probabilities. The entry points
// that read a light's importance (lib/frame_entries.wgsl's `main` and `main_candidates`) copy
// them into each invocation with `load_importance` and set `importance_ready`; elsewhere the
// strategy is absent. A copy per invocation rather than one per workgroup: a workgroup barrier
// makes llvmpipe run the whole gather as coroutines, far slower than 16 loads of a texture that
// stays in cache.
const IMPORTANCE_SIDE: i32 = 8;
const IMPORTANCE_CLUSTERS: u32 = 64u;
var<private> importance_cdf: array<f32, 64>;
var<private> importance_probability: array<f32, 64>;
var<private> importance_ready: bool;

// The side of a cluster in texels (the last row and column may reach past the map).
fn cluster_side(size: vec2<i32>) -> vec2<i32> {
    return (size + vec2<i32>(IMPORTANCE_SIDE - 1)) / IMPORTANCE_SIDE;
}

// The texel the importance strategy draws for uniform numbers xi: a cluster by its probability
// (the first whose inclusive sum exceeds xi.x), then uniformly within it.
fn importance_texel(xi: vec2<f32>, m: MapSampler) -> vec2<i32> {
    var lo = 0u;
    var hi = IMPORTANCE_CLUSTERS - 1u;
    while lo < hi {
        let mid = (lo + hi) / 2u;
        if importance_cdf[mid] > xi.x {
            hi = mid;
        } else {
            lo = mid + 1u;
        }
    }
    let p = importance_probability[lo];
    let before = importance_cdf[lo] - p;
    let u = clamp((xi.x - before) / max(p, 1e-30), 0.0, 0.99999994);
    let origin = vec2<i32>(i32(lo % 8u), i32(lo / 8u)) * m.cluster;
    return origin + min(vec2<i32>(floor(vec2<f32>(u, xi.y) * vec2<f32>(m.cluster))), m.cluster - 1);
}

// The importance strategy's probability of texel p of the map, per texel of its cluster's area
// (folded into `importance_count`). Its cluster by a product with the side's reciprocal: exact,
// as (p + 0.5) / side lies at least 0.5 / side from an integer, far more than f32's error.
fn importance_density(p: vec2<i32>, m: MapSampler) -> f32 {
    let c = vec2<i32>((vec2<f32>(p) + 0.5) * m.inv_cluster);
    return importance_probability[u32(c.y * IMPORTANCE_SIDE + c.x)];
}

// One receiver's `map` sampler: which strategies it runs (the whole map, block 0; the squares
// around the receiver's texel when it has one; the importance strategy when its clusters are
// there), and what the balance heuristic needs of each, worked out once per receiver so that a
// sample costs no integer division (llvmpipe runs those lane by lane).
struct MapSampler {
    size: vec2<i32>,
    centre: vec2<i32>,
    strategies: u32,
    windows: u32,
    importance: bool,
    // The first sample index of blocks 1 to 4 (past the last sample for blocks not run).
    starts: vec4<u32>,
    // n_l / (texels of block l's support): the whole map's, and each square's (0 when not run).
    whole_density: f32,
    window_density: vec3<f32>,
    // The importance block's n_l per texel of a cluster, the clusters' side in texels and its
    // reciprocal.
    importance_count: f32,
    cluster: vec2<i32>,
    inv_cluster: vec2<f32>,
}

fn map_sampler(count: u32, centre: vec2<i32>, size: vec2<i32>, has_coordinate: bool) -> MapSampler {
    let windows = select(0u, MAP_WINDOWS, has_coordinate);
    // The last sum is 1 when the importance pass found light (0 when not).
    let importance = importance_ready && importance_cdf[IMPORTANCE_CLUSTERS - 1u] > 0.5
        && importance_cdf[IMPORTANCE_CLUSTERS - 1u] < 1.5;
    let strategies = 1u + windows + select(0u, 1u, importance);
    var starts = vec4<u32>(count);
    var window_density = vec3<f32>(0.0);
    for (var l = 1u; l < strategies; l++) {
        starts[l - 1u] = block_start(l, count, strategies);
        if l <= windows {
            let side = f32(2 * window_half(l) + 1);
            window_density[l - 1u] = f32(block_size(l, count, strategies)) / (side * side);
        }
    }
    let size_f = vec2<f32>(size);
    let cluster = cluster_side(size);
    return MapSampler(
        size, centre, strategies, windows, importance, starts,
        f32(block_size(0u, count, strategies)) / (size_f.x * size_f.y),
        window_density,
        f32(block_size(strategies - 1u, count, strategies)) / f32(cluster.x * cluster.y),
        cluster,
        1.0 / vec2<f32>(cluster),
    );
}

// The first of the N sample indices in block l of S: the least i with floor(i S / N) = l.
fn block_start(l: u32, count: u32, strategies: u32) -> u32 {
    return (count * l + strategies - 1u) / strategies;
}

// How many of the N sample indices fall in block l of S.
fn block_size(l: u32, count: u32, strategies: u32) -> u32 {
    return block_start(l + 1u, count, strategies) - block_start(l, count, strategies);
}

// Texel p drawn by block k of the `map` sampler from uniform numbers xi (block 0: the whole map).
fn map_draw(k: u32, xi: vec2<f32>, m: MapSampler) -> vec2<i32> {
    if k == 0u {
        return min(vec2<i32>(floor(xi * vec2<f32>(m.size))), m.size - 1);
    }
    if k <= m.windows {
        let h = window_half(k);
        return m.centre - vec2<i32>(h) + min(vec2<i32>(floor(xi * f32(2 * h + 1))), vec2<i32>(2 * h));
    }
    return importance_texel(xi, m);
}

// sum_l n_l pdf_l(p): the balance heuristic's density of texel p (on the map) over every block.
fn map_density(p: vec2<i32>, m: MapSampler) -> f32 {
    let d = abs(p - m.centre);
    let reach = max(d.x, d.y);
    var density = m.whole_density
        + select(0.0, m.window_density.x, reach <= window_half(1u))
        + select(0.0, m.window_density.y, reach <= window_half(2u))
        + select(0.0, m.window_density.z, reach <= window_half(3u));
    if m.importance {
        density += m.importance_count * importance_density(p, m);
    }
    return density;
}

// Sample i of the sampler's N from its Hammersley bits: its texel, and its weight
// 1 / sum_l n_l pdf_l (a texel off the map has weight 0: it brings nothing).
struct MapSample {
    p: vec2<i32>,
    weight: f32,
}

fn map_sample(i: u32, bits: vec2<u32>, m: MapSampler) -> MapSample {
    // Block k = floor(i S / N), counted against the blocks' first indices.
    let k = dot(select(vec4<u32>(0u), vec4<u32>(1u), vec4<u32>(i) >= m.starts), vec4<u32>(1u));
    // Block k's first coordinates span [k / S, (k + 1) / S): spread them over [0, 1).
    let xi = vec2<f32>(fract(f32(m.strategies) * unit(bits.x)), unit(bits.y));
    let p = map_draw(k, xi, m);
    if any(p < vec2<i32>(0)) || any(p >= m.size) {
        return MapSample(p, 0.0);
    }
    return MapSample(p, 1.0 / map_density(p, m));
}

// A light's importance (rsm_importance.wgsl's output: IMPORTANCE_CLUSTERS / 4 texels of four
// consecutive sums each) into this invocation's copy.
@group(0) @binding(26) var rsm_importance: texture_2d<f32>;

fn load_importance() {
    var below = 0.0;
    for (var t = 0u; t < IMPORTANCE_CLUSTERS / 4u; t++) {
        let sums = textureLoad(rsm_importance, vec2<i32>(i32(t), 0), 0);
        for (var j = 0u; j < 4u; j++) {
            let c = 4u * t + j;
            importance_cdf[c] = sums[j];
            importance_probability[c] = max(sums[j] - below, 0.0);
            below = sums[j];
        }
    }
    importance_ready = true;
}
