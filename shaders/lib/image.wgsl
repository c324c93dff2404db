// Per-pixel compute kernels over whole images. They run in 8x8 workgroups and the dispatch
// rounds the image up to whole workgroups, so an invocation may lie outside the image.

// Whether invocation `id` is a pixel of an image of `size`.
fn inside(id: vec3<u32>, size: vec2<u32>) -> bool {
    return id.x < size.x && id.y < size.y;
}

// Light added to light: the radiances add up; alpha is the coverage (1 where there is geometry,
// 0 on the background), so a sum keeps the alpha of a single term.
fn add_light(a: vec4<f32>, b: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(a.rgb + b.rgb, max(a.a, b.a));
}

// What a sum over the lights so far (the compiler's NAME@previous chain) holds at `pixel`. The
// first light's is the chain's start, one cleared texel rather than a cleared image (the
// compiler's `start_of`), so the load is clamped to the texture: every pixel reads that zero.
fn load_sum(sum: texture_2d<f32>, pixel: vec2<i32>) -> vec4<f32> {
    return textureLoad(sum, min(pixel, vec2<i32>(textureDimensions(sum)) - 1), 0);
}

// `own` plus what `previous` holds at invocation `id`: how one light's template instance adds
// its share to the sum over the lights. (naga stores only to a global storage texture, so the
// caller stores the result.)
fn accumulated(previous: texture_2d<f32>, id: vec3<u32>, own: vec4<f32>) -> vec4<f32> {
    return add_light(load_sum(previous, vec2<i32>(id.xy)), own);
}

// The kernel of a pass whose output is the sum of two images, composite (direct plus indirect)
// and interp_merge (the interpolated plus the recomputed indirect light): their sum at `id`.
fn added(a: texture_2d<f32>, b: texture_2d<f32>, id: vec3<u32>) -> vec4<f32> {
    let pixel = vec2<i32>(id.xy);
    return add_light(textureLoad(a, pixel, 0), textureLoad(b, pixel, 0));
}
