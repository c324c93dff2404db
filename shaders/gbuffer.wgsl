// G-buffer from the camera: linear albedo, world normal (facing the viewer), world position.
// `vs_motion`/`fs_motion` add a fourth target, where each surface point was in the previous
// frame (pipelines/converge.ron, whose temporal passes reproject it); rsm.ron's pass keeps the
// three targets of `vs_main`/`fs_main`, and its vertex stage does not read last frame's
// transforms, so it does not rerun when only those change.

#import "lib/raster.wgsl"
#import "lib/camera.wgsl"
#import "lib/math.wgsl"

@group(0) @binding(0) var<uniform> camera: Camera;

@vertex
fn vs_main(v: VertexIn, i: Instance) -> VertexOut {
    return scene_vertex(v, i, camera.view_proj);
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> Targets {
    return shade(in, front);
}

// The three targets of a fragment. Called from the fragment entry points alone: the derivatives
// below need the fragment stage's uniform control flow.
fn shade(in: VertexOut, front: bool) -> Targets {
    let texel = material_texel(in.uv);
    let albedo = texel_albedo(texel);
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
    cut_out(texel);
    return targets(albedo, n, in.world);
}

// The vertex of `vs_main` and where it stood in the previous frame.
struct MotionOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) previous: vec3<f32>,
}

// `Targets` and, at location 3, where the surface point stood in the previous frame, as its
// displacement since (lib/grid.wgsl's `previous_position`; w = 1 on geometry, the clear value 0
// marks background, as in the position target).
struct MotionTargets {
    @location(0) colour: vec4<f32>,
    @location(1) normal: vec4<f32>,
    @location(2) position: vec4<f32>,
    @location(3) previous: vec4<f32>,
}

@vertex
fn vs_motion(v: VertexIn, i: Instance) -> MotionOut {
    let out = scene_vertex(v, i, camera.view_proj);
    return MotionOut(out.clip, out.world, out.normal, out.uv, previous_world_position(v, i));
}

@fragment
fn fs_motion(in: MotionOut, @builtin(front_facing) front: bool) -> MotionTargets {
    let t = shade(VertexOut(in.clip, in.world, in.normal, in.uv), front);
    let motion = half_nearest(vec4<f32>(in.previous - in.world, 1.0));
    return MotionTargets(t.colour, t.normal, t.position, motion);
}
