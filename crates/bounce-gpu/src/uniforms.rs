//! Uniform blocks, written member by member at the offsets naga reflected, so a shader may
//! declare any subset of a block's fields in any order.

use bounce_graph::{OrderedMap, ParamValue, ParamValues, Parameter};
use bounce_shader::contract::member_name;
use bounce_shader::{FieldType, Member};
use glam::{Mat4, Vec4};

/// A value the engine can put in a uniform member.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum UniformValue {
    F32(f32),
    I32(i32),
    U32(u32),
    Vec4(Vec4),
    Mat4(Mat4),
}

/// Encodes `value` as a member of type `ty`; `None` if it does not fit (the shader crate
/// rejects such shaders at load, so this is a safety net).
pub fn encode(ty: FieldType, value: UniformValue) -> Option<Vec<u8>> {
    let bytes = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    Some(match (ty, value) {
        (FieldType::F32, UniformValue::F32(x)) => bytes(&[x]),
        (FieldType::I32, UniformValue::I32(x)) => x.to_le_bytes().to_vec(),
        (FieldType::U32, UniformValue::U32(x)) => x.to_le_bytes().to_vec(),
        (FieldType::I32, UniformValue::U32(x)) => i32::try_from(x).ok()?.to_le_bytes().to_vec(),
        (FieldType::U32, UniformValue::I32(x)) => u32::try_from(x).ok()?.to_le_bytes().to_vec(),
        (FieldType::Vec2, UniformValue::Vec4(v)) => bytes(&v.to_array()[..2]),
        (FieldType::Vec3, UniformValue::Vec4(v)) => bytes(&v.to_array()[..3]),
        (FieldType::Vec4, UniformValue::Vec4(v)) => bytes(&v.to_array()),
        (FieldType::Mat4, UniformValue::Mat4(m)) => bytes(&m.to_cols_array()),
        _ => return None,
    })
}

/// Fills a block of `size` bytes from `lookup(member name)`.
pub fn fill_block(
    size: u32,
    members: &[Member],
    mut lookup: impl FnMut(&str) -> Option<UniformValue>,
) -> Vec<u8> {
    let mut data = vec![0u8; size as usize];
    for m in members {
        if let Some(bytes) = lookup(&m.name).and_then(|v| encode(m.ty, v)) {
            let start = m.offset as usize;
            if let Some(slot) = data.get_mut(start..start + bytes.len()) {
                slot.copy_from_slice(&bytes);
            }
        }
    }
    data
}

/// The uniform value of the parameter a block member names (`light_sample_count` ->
/// `light.sample_count`).
pub fn parameter_value(
    params: &ParamValues,
    decls: &OrderedMap<Parameter>,
    block_params: &[String],
    member: &str,
) -> Option<UniformValue> {
    let name = block_params.iter().find(|p| member_name(p) == member)?;
    decls.get(name)?;
    Some(match params.get(name)? {
        ParamValue::Bool(b) => UniformValue::U32(u32::from(*b)),
        ParamValue::Int(i) => UniformValue::I32(i32::try_from(*i).ok()?),
        ParamValue::Float(x) => UniformValue::F32(*x as f32),
        ParamValue::Vec3([x, y, z]) => UniformValue::Vec4(Vec4::new(*x, *y, *z, 1.0)),
        ParamValue::Enum(_, index) => UniformValue::U32(*index),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn members_land_at_their_reflected_offsets() {
        let members = vec![
            Member {
                name: "b".into(),
                ty: FieldType::U32,
                offset: 16,
            },
            Member {
                name: "a".into(),
                ty: FieldType::Vec3,
                offset: 0,
            },
        ];
        let data = fill_block(32, &members, |name| match name {
            "a" => Some(UniformValue::Vec4(Vec4::new(1.0, 2.0, 3.0, 4.0))),
            "b" => Some(UniformValue::U32(7)),
            _ => None,
        });
        assert_eq!(&data[0..4], &1.0f32.to_le_bytes());
        assert_eq!(&data[8..12], &3.0f32.to_le_bytes());
        assert_eq!(&data[12..16], &[0; 4], "vec3 writes 12 bytes, not 16");
        assert_eq!(&data[16..20], &7u32.to_le_bytes());
    }

    #[test]
    fn mismatched_values_are_not_written() {
        assert_eq!(encode(FieldType::F32, UniformValue::U32(1)), None);
        assert_eq!(encode(FieldType::U32, UniformValue::I32(-1)), None);
    }
}
