// G-buffer from the camera: linear albedo, world normal (facing the viewer), world position.

#import "lib/raster.wgsl"
#import "lib/camera.wgsl"

@group(0) @binding(0) var<uniform> camera: Camera;

@vertex
fn vs_main(v: VertexIn, i: Instance) -> VertexOut {
    return scene_vertex(v, i, camera.view_proj);
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> Targets {
    let albedo = material_albedo(in.uv);
    // The interpolated normal, or the triangle's own where it has none (lib/raster.wgsl). The
    // geometric normal is taken in uniform control flow (derivatives need it), oriented like the
    // interpolated one would be: towards the front side.
    let geometric = cross(dpdx(in.world), dpdy(in.world));
    let to_eye = camera.position.xyz - in.world;
    let n_geo = normalize(select(geometric, -geometric, dot(geometric, to_eye) < 0.0));
    let normal = vertex_normal(in.normal, n_geo);
    var n = normal.n;
    // Surfaces are two-sided: a single-sided quad seen from behind still shades sensibly.
    if normal.interpolated && !front {
        n = -n;
    }
    return targets(albedo, n, in.world);
}
