// Which full-resolution pixels the grid cannot reconstruct (pipelines/converge.ron, with
// edge.enabled): those whose weighted grid samples (lib/grid.wgsl) are not all on the pixel's
// surface, the lines where a wall meets the floor or a block its background, where the indirect
// light changes fastest (about 1% of the pixels of the Cornell box at 640x360). Writes the pixel's
// G-buffer position there (w = 1) and zero elsewhere: a G-buffer position the lights' gathers
// read, so they gather those pixels alone at full resolution (the others read as background).

#import "lib/gbuffer.wgsl"
#import "lib/grid.wgsl"
#import "lib/image.wgsl"
#import "lib/camera.wgsl"

@group(0) @binding(5) var<uniform> camera: Camera;
@group(0) @binding(6) var<uniform> params: GridParams;
@group(0) @binding(3) var lo_normal: texture_2d<f32>;
@group(0) @binding(4) var lo_position: texture_2d<f32>;
@group(0) @binding(7) var out_mask: texture_storage_2d<rgba32float, write>;

fn mark(pixel: vec2<i32>) {
    let s = surface(pixel);
    var mask = vec4<f32>(0.0);
    if s.geometry {
        let taps = grid_taps(pixel, s.x, s.n, lo_normal, lo_position, params, camera.scene_diagonal);
        if taps.on_surface != taps.weighted {
            mask = vec4<f32>(s.x, 1.0);
        }
    }
    textureStore(out_mask, pixel, mask);
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_mask)) { mark(vec2<i32>(id.xy)); }
}
