// Where a light's map sends its light this frame (rsm_importance.wgsl for a 2D map,
// rsm_importance_cube.wgsl for a point light's cube, as lib/map_sampler.wgsl sees it: one map
// of 6 res x res texels): the map in 8 x 8 clusters, each weighed by the light its texels send
// to a set of the frame's receivers (the grid's G-buffer), stored as the inclusive sums of the
// clusters' probabilities (four to a texel), which lib/map_sampler.wgsl's importance strategy draws from. Most of
// a map may face away from everything the camera sees (an interior lit through an opening: the
// roof); the whole-map strategy spends its samples there, this one where the receivers' cosines
// and distances say the light comes from.
//
// The weights are only a density: any weights leave the gather unbiased, because the whole map
// stays one of its strategies (multiple importance sampling). So they are cheap: 32 receivers at
// jittered places of an 8 x 4 lattice of the grid, and 8 x 8 jittered texels of each cluster,
// new each frame; the distance in the geometry term is clamped at IMPORTANCE_CLAMP of the scene's
// diagonal, so that no one receiver near a cluster decides for all (the squares around each
// receiver's own texel take the near field). All zero (no receiver sees any of the map's light):
// every sum is 0 and the gathers go without the strategy.
//
// One workgroup of 64 invocations, one per cluster. Its bindings (30 to 35) are its own; the
// importer declares its map at 0 to 2 (and a cube's sampler at 9). The importer defines
// `texel_vpl(p: vec2<i32>) -> Vpl`: texel p of its map as a VPL whose `emitted` is the luminance
// of its flux (its solid angle's share for a cube), zero where the map holds nothing.

#import "light.wgsl"
#import "camera.wgsl"
#import "frame.wgsl"
#import "sampling.wgsl"
#import "reservoir.wgsl"

@group(0) @binding(30) var g_normal: texture_2d<f32>;
@group(0) @binding(31) var g_position: texture_2d<f32>;
@group(0) @binding(32) var<uniform> light: Light;
@group(0) @binding(33) var<uniform> camera: Camera;
@group(0) @binding(34) var<uniform> frame: Frame;
@group(0) @binding(35) var out_importance: texture_storage_2d<rgba32float, write>;

const SIDE: u32 = 8u;
const RECEIVERS: u32 = 32u;
const TEXELS: u32 = 8u;
const IMPORTANCE_CLAMP: f32 = 0.05;

// xyz the receiver, w 1 where there is one.
var<workgroup> receiver_x: array<vec4<f32>, 32>;
var<workgroup> receiver_n: array<vec3<f32>, 32>;
var<workgroup> weights: array<f32, 64>;

fn load_receiver(i: u32) {
    let grid = vec2<f32>(textureDimensions(g_position));
    let h = pcg_hash(i ^ pcg_hash(frame.seed ^ 0x27d4eb2du));
    let jitter = vec2<f32>(unit(h >> 8u), unit(pcg_hash(h) >> 8u));
    let cell = vec2<f32>(f32(i % 8u), f32(i / 8u));
    let q = vec2<i32>(min((cell + jitter) / vec2<f32>(8.0, 4.0) * grid, grid - 1.0));
    receiver_x[i] = textureLoad(g_position, q, 0);
    receiver_n[i] = textureLoad(g_normal, q, 0).xyz;
}

// The light of cluster c's sampled texels (of a map of `size` texels) at the receivers, in
// luminance.
fn cluster_weight(c: vec2<u32>, size: vec2<i32>) -> f32 {
    let side = (size + vec2<i32>(i32(SIDE) - 1)) / i32(SIDE);
    let clamp_d = IMPORTANCE_CLAMP * camera.scene_diagonal;
    var h = pcg_hash(c.x ^ pcg_hash(c.y ^ pcg_hash(frame.seed)));
    var sum = 0.0;
    for (var t = 0u; t < TEXELS * TEXELS; t++) {
        h = pcg_hash(h);
        let cell = vec2<f32>(f32(t % TEXELS), f32(t / TEXELS));
        let jitter = vec2<f32>(unit(h >> 8u), unit(pcg_hash(h) >> 8u));
        let p = vec2<i32>(c) * side + vec2<i32>((cell + jitter) / f32(TEXELS) * vec2<f32>(side));
        if any(p >= size) {
            continue;
        }
        var vpl = texel_vpl(p);
        vpl.clamp2 = clamp_d * clamp_d;
        for (var r = 0u; r < RECEIVERS; r++) {
            if receiver_x[r].w > 0.5 {
                sum += vpl.emitted.x * vpl_geometry(vpl, receiver_x[r].xyz, receiver_n[r]);
            }
        }
    }
    return select(0.0, sum, sum >= 0.0 && sum < 3.0e38);
}

// The clusters' weights of a map of `size` texels, as inclusive sums of their probabilities.
fn store_importance(lid: vec3<u32>, i: u32, size: vec2<i32>) {
    if i < RECEIVERS {
        load_receiver(i);
    }
    workgroupBarrier();
    weights[i] = cluster_weight(lid.xy, size);
    workgroupBarrier();
    if i == 0u {
        var total = 0.0;
        for (var c = 0u; c < SIDE * SIDE; c++) {
            total += weights[c];
            weights[c] = total;
        }
        let scale = select(0.0, 1.0 / total, total > 0.0 && total < 3.0e38);
        for (var c = 0u; c < SIDE * SIDE; c++) {
            // The last sum is exactly 1 (or 0), whatever the rounding.
            weights[c] = select(weights[c] * scale, select(0.0, 1.0, scale > 0.0), c == SIDE * SIDE - 1u);
        }
        // Four consecutive sums a texel, so that a gather loads them in a quarter of the loads.
        for (var t = 0u; t < SIDE * SIDE / 4u; t++) {
            let sums = vec4<f32>(weights[4u * t], weights[4u * t + 1u], weights[4u * t + 2u], weights[4u * t + 3u]);
            textureStore(out_importance, vec2<i32>(i32(t), 0), sums);
        }
    }
}
