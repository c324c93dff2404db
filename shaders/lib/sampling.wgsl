// The sample sequences of the RSM gathers (indirect.wgsl, indirect_point.wgsl), in 24-bit
// fixed point per dimension: the CPU reference (crates/bounce-reference) computes the same
// values, bit for bit.

#import "math.wgsl"

const MASK_24: u32 = 0xFFFFFFu;

// PCG hash (Jarzynski & Olano 2020); the CPU reference uses the same, bit for bit.
fn pcg_hash(v: u32) -> u32 {
    let state = v * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// A 24-bit integer as a number in [0, 1), exactly representable in f32.
fn unit(bits: u32) -> f32 {
    return f32(bits) * (1.0 / 16777216.0);
}

// The sequence's 24-bit values: xi(i, dim) = unit(pcg_hash(2i + dim) >> 8).
fn sequence_bits(i: u32) -> vec2<u32> {
    return vec2<u32>(pcg_hash(2u * i) >> 8u, pcg_hash(2u * i + 1u) >> 8u);
}

// Cranley-Patterson rotation of the pixel (rotated, hammersley), 24 bits per dimension.
fn pixel_rotation(pixel: vec2<u32>) -> vec2<u32> {
    let seed = pcg_hash(pixel.x + pcg_hash(pixel.y));
    return vec2<u32>(pcg_hash(seed) >> 8u, pcg_hash(seed + 1u) >> 8u);
}

// Point i of the N-point Hammersley set: floor((i + 0.5) / N * 2^24) exactly, with q = 2^23 / N
// and m = 2^23 % N, and the base-2 radical inverse of i.
fn hammersley_bits(i: u32, count: u32, q: u32, m: u32) -> vec2<u32> {
    let odd = 2u * i + 1u;
    return vec2<u32>(odd * q + div_rem(odd * m, count).x, reverseBits(i) >> 8u);
}

// The N points one pixel's gather takes: the pcg sequence or the Hammersley set, rotated by a
// hash of the pixel or not (the rotation is then 0), and by the frame's shift.
struct Pattern {
    count: u32,
    hammersley: bool,
    rotation: vec2<u32>,
    // 2^23 / count and 2^23 % count, for hammersley_bits
    q: u32,
    m: u32,
}

// `shift` is a further rotation of every pixel's pattern (a new one per frame when frames are
// accumulated, zero for a frame on its own).
fn pattern(pixel: vec2<u32>, count: u32, hammersley: bool, per_pixel: bool, shift: vec2<u32>) -> Pattern {
    let rotation = select(vec2<u32>(0u), pixel_rotation(pixel), per_pixel) + shift;
    return Pattern(count, hammersley, rotation, 8388608u / count, 8388608u % count);
}

// The frame's rotation of the sample patterns, from the Frame block's seed: 24 bits per dimension.
fn frame_shift(seed: u32) -> vec2<u32> {
    return vec2<u32>(pcg_hash(seed) >> 8u, pcg_hash(seed ^ 0x9E3779B9u) >> 8u);
}

// Sample i of the pattern: 24 bits per dimension, each read as a number in [0, 1) by `unit`.
fn pattern_bits(p: Pattern, i: u32) -> vec2<u32> {
    var bits = sequence_bits(i);
    if p.hammersley {
        bits = hammersley_bits(i, p.count, p.q, p.m);
    }
    return (bits + p.rotation) & vec2<u32>(MASK_24);
}
