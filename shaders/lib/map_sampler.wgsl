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
// rectangles, and the inclusive sums of their probabilities. The entry points that read a
// light's importance (lib/frame_entries.wgsl's `main` and `main_candidates`) copy them into each invocation with
// `load_importance` and set `importance_ready`; elsewhere the strategy is absent. A copy per
// invocation rather than one per workgroup: a workgroup barrier makes llvmpipe run the whole
// gather as coroutines, far slower than 64 loads of a texture that stays in cache.
const IMPORTANCE_SIDE: i32 = 8;
const IMPORTANCE_CLUSTERS: u32 = 64u;
var<private> importance_cdf: array<f32, 64>;
var<private> importance_ready: bool;

fn cluster_probability(c: u32) -> f32 {
    let below = select(0.0, importance_cdf[max(c, 1u) - 1u], c > 0u);
    return max(importance_cdf[c] - below, 0.0);
}

// The side of a cluster in texels (the last row and column may reach past the map).
fn cluster_side(size: vec2<i32>) -> vec2<i32> {
    return (size + vec2<i32>(IMPORTANCE_SIDE - 1)) / IMPORTANCE_SIDE;
}

// The texel the importance strategy draws for uniform numbers xi: a cluster by its probability
// (the first whose inclusive sum exceeds xi.x), then uniformly within it.
fn importance_texel(xi: vec2<f32>, size: vec2<i32>) -> vec2<i32> {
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
    let p = cluster_probability(lo);
    let before = importance_cdf[lo] - p;
    let u = clamp((xi.x - before) / max(p, 1e-30), 0.0, 0.99999994);
    let side = cluster_side(size);
    let origin = vec2<i32>(i32(lo) % IMPORTANCE_SIDE, i32(lo) / IMPORTANCE_SIDE) * side;
    return origin + min(vec2<i32>(floor(vec2<f32>(u, xi.y) * vec2<f32>(side))), side - 1);
}

// The importance strategy's probability of texel p (0 off the map).
fn importance_density(p: vec2<i32>, size: vec2<i32>) -> f32 {
    if any(p < vec2<i32>(0)) || any(p >= size) {
        return 0.0;
    }
    let side = cluster_side(size);
    let c = p / side;
    return cluster_probability(u32(c.y * IMPORTANCE_SIDE + c.x)) / f32(side.x * side.y);
}

// Which strategies the `map` sampler runs for a receiver: the whole map (block 0), the squares
// around the receiver's texel when it has one, and the importance strategy when its clusters are
// there.
struct MapStrategies {
    count: u32,
    windows: u32,
    importance: bool,
}

fn map_strategies(has_coordinate: bool) -> MapStrategies {
    let windows = select(0u, MAP_WINDOWS, has_coordinate);
    // The last sum is 1 when the importance pass found light (0 when not).
    let importance = importance_ready && importance_cdf[IMPORTANCE_CLUSTERS - 1u] > 0.5
        && importance_cdf[IMPORTANCE_CLUSTERS - 1u] < 1.5;
    return MapStrategies(1u + windows + select(0u, 1u, importance), windows, importance);
}

// Texel p drawn by block k of the `map` sampler from uniform numbers xi (block 0: the whole map).
fn map_draw(k: u32, xi: vec2<f32>, centre: vec2<i32>, size: vec2<i32>, st: MapStrategies) -> vec2<i32> {
    if k == 0u {
        return min(vec2<i32>(floor(xi * vec2<f32>(size))), size - 1);
    }
    if k <= st.windows {
        let h = window_half(k);
        return centre - vec2<i32>(h) + min(vec2<i32>(floor(xi * f32(2 * h + 1))), vec2<i32>(2 * h));
    }
    return importance_texel(xi, size);
}

// sum_l n_l pdf_l(p): the balance heuristic's density of texel p over every block.
fn map_density(p: vec2<i32>, count: u32, centre: vec2<i32>, size: vec2<i32>, st: MapStrategies) -> f32 {
    let size_f = vec2<f32>(size);
    var density = f32(block_size(0u, count, st.count)) / (size_f.x * size_f.y);
    for (var l = 1u; l <= st.windows; l++) {
        let h = window_half(l);
        if all(abs(p - centre) <= vec2<i32>(h)) {
            let side = f32(2 * h + 1);
            density += f32(block_size(l, count, st.count)) / (side * side);
        }
    }
    if st.importance {
        density += f32(block_size(st.count - 1u, count, st.count)) * importance_density(p, size);
    }
    return density;
}

// How many of the N sample indices fall in block l of S: those i with floor(i S / N) = l.
fn block_size(l: u32, count: u32, strategies: u32) -> u32 {
    let ceil_div = count * (l + 1u) + strategies - 1u;
    return ceil_div / strategies - (count * l + strategies - 1u) / strategies;
}


// Sample i of the sampler's `count` from its Hammersley bits: its texel, and its weight
// 1 / sum_l n_l pdf_l (a texel off the map has weight 0: it brings nothing).
struct MapSample {
    p: vec2<i32>,
    weight: f32,
}

fn map_sample(i: u32, count: u32, bits: vec2<u32>, centre: vec2<i32>, size: vec2<i32>, st: MapStrategies) -> MapSample {
    let k = (i * st.count) / count;
    // Block k's first coordinates span [k / S, (k + 1) / S): spread them over [0, 1).
    let xi = vec2<f32>(fract(f32(st.count) * unit(bits.x)), unit(bits.y));
    let p = map_draw(k, xi, centre, size, st);
    if any(p < vec2<i32>(0)) || any(p >= size) {
        return MapSample(p, 0.0);
    }
    return MapSample(p, 1.0 / map_density(p, count, centre, size, st));
}

// A light's importance (rsm_importance.wgsl's output, IMPORTANCE_SIDE^2 texels) into this
// invocation's copy.
@group(0) @binding(26) var rsm_importance: texture_2d<f32>;

fn load_importance() {
    for (var c = 0u; c < IMPORTANCE_CLUSTERS; c++) {
        let at = vec2<i32>(i32(c) % IMPORTANCE_SIDE, i32(c) / IMPORTANCE_SIDE);
        importance_cdf[c] = textureLoad(rsm_importance, at, 0).x;
    }
    importance_ready = true;
}
