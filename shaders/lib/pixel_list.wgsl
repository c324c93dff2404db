// A list of pixels kept in a texture (pipelines/converge.ron's `edge.list`, which edge_list.wgsl
// writes): texel 0 holds the count n in x (and in y the pixels that found no room), texels 1 to
// n the pixels, (x, y) in xy, in row-major texel order. A pass that runs once per entry
// dispatches `PerTexel` over the list texture: invocation (x, y) takes entry k = y * width + x,
// whose texel is k + 1, and a texture of the list's size ("list space") holds entry k's values
// at that texel. So the passes on a list of a few thousand pixels run a few thousand times, not
// once per pixel of the frame; an invocation past the count costs little (on lavapipe about as
// much as the shader's code run once with no lane active), which is what the list's room costs.
//
// A texture rather than a storage buffer with an indirect dispatch: the graph's passes write
// textures, whose lifetimes, change tracking and histories the graph keeps.

#import "math.wgsl"

@group(0) @binding(24) var pixel_list: texture_2d<f32>;

struct ListEntry {
    valid: bool,
    // k: the entry's place in the list
    index: u32,
    // the pixel in the frame
    pixel: vec2<i32>,
    // the entry's texel in list space
    texel: vec2<i32>,
}

fn list_texel(k: u32, width: u32) -> vec2<i32> {
    let yx = div_rem(k, width);
    return vec2<i32>(i32(yx.y), i32(yx.x));
}

fn list_count(list: texture_2d<f32>) -> u32 {
    return u32(textureLoad(list, vec2<i32>(0), 0).x);
}

// The entry of invocation `id`, if the list has one for it.
fn list_entry(id: vec3<u32>) -> ListEntry {
    let size = textureDimensions(pixel_list);
    let k = id.y * size.x + id.x;
    if id.x >= size.x || k >= list_count(pixel_list) {
        return ListEntry(false, 0u, vec2<i32>(0), vec2<i32>(0));
    }
    let texel = list_texel(k + 1u, size.x);
    return ListEntry(true, k, vec2<i32>(textureLoad(pixel_list, texel, 0).xy), texel);
}

// Where pixel `pixel` is in `list`, given the entry `index` an index texture holds for it
// (edge_index.wgsl): its texel in list space, or -1 when the pixel is not on the list (the
// index is left from an earlier list, or the pixel found no room).
fn list_find(list: texture_2d<f32>, index: f32, pixel: vec2<i32>) -> vec2<i32> {
    let k = u32(max(index, 0.0));
    if !(index >= 0.0) || k >= list_count(list) {
        return vec2<i32>(-1);
    }
    let texel = list_texel(k + 1u, textureDimensions(list).x);
    if any(vec2<i32>(textureLoad(list, texel, 0).xy) != pixel) {
        return vec2<i32>(-1);
    }
    return texel;
}
