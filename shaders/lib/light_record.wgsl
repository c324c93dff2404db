// A light's Light block as a few texels (light_record.wgsl writes them each frame its light
// changes), so that a pass of a later frame can read the light as the previous frame had it
// through the record's history (`light.L.record@last_frame`): what the temporal gradients'
// re-shading (lib/reshade.wgsl) needs of the light last frame's VPLs were drawn under. The
// importer declares `light` (lib/light.wgsl's block).

const LIGHT_RECORD_TEXELS: i32 = 8;

// Texel i of the record of `light`: the view-projection's columns, the direction and kind, the
// position and texel area, the texel scale, the cone.
fn light_record_texel(i: i32) -> vec4<f32> {
    switch i {
        case 0, 1, 2, 3: {
            return light.view_proj[i];
        }
        case 4: {
            return vec4<f32>(light.direction.xyz, f32(light.kind));
        }
        case 5: {
            return vec4<f32>(light.position.xyz, light.texel_area);
        }
        case 6: {
            return vec4<f32>(light.texel_scale.rgb, light.texel_size);
        }
        default: {
            return light.cone;
        }
    }
}

// What the re-shading reads of the previous frame's light.
struct RecordedLight {
    view_proj: mat4x4<f32>,
    direction: vec3<f32>,
    kind: u32,
    position: vec3<f32>,
    texel_area: f32,
    texel_scale: vec3<f32>,
    texel_size: f32,
    cone: vec4<f32>,
    // Whether it is this frame's light to the bit (every texel of the record).
    same: bool,
}

fn recorded_light(record: texture_2d<f32>) -> RecordedLight {
    let t0 = textureLoad(record, vec2<i32>(0, 0), 0);
    let t1 = textureLoad(record, vec2<i32>(1, 0), 0);
    let t2 = textureLoad(record, vec2<i32>(2, 0), 0);
    let t3 = textureLoad(record, vec2<i32>(3, 0), 0);
    let t4 = textureLoad(record, vec2<i32>(4, 0), 0);
    let t5 = textureLoad(record, vec2<i32>(5, 0), 0);
    let t6 = textureLoad(record, vec2<i32>(6, 0), 0);
    let t7 = textureLoad(record, vec2<i32>(7, 0), 0);
    let same = all(t0 == light_record_texel(0)) && all(t1 == light_record_texel(1))
        && all(t2 == light_record_texel(2)) && all(t3 == light_record_texel(3))
        && all(t4 == light_record_texel(4)) && all(t5 == light_record_texel(5))
        && all(t6 == light_record_texel(6)) && all(t7 == light_record_texel(7));
    return RecordedLight(
        mat4x4<f32>(t0, t1, t2, t3), t4.xyz, u32(t4.w), t5.xyz, t5.w, t6.rgb, t6.w, t7, same,
    );
}
