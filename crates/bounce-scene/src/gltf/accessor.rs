//! Reading accessors ourselves rather than through the gltf crate's readers: every byte range is
//! checked against its buffer view and buffer (the crate's readers assert the element size and
//! return nothing on a short view, which would hide which accessor was wrong), and the
//! accessor's type is checked against what its use allows.

use ::gltf::accessor::{Accessor, DataType, Dimensions};

use super::Fail;

/// What a use of an accessor accepts.
pub struct Want {
    /// The number of components per element (VEC3: 3).
    pub dimensions: Dimensions,
    /// Float, or these integer types read normalised to [0, 1] (unsigned) or [-1, 1].
    pub normalised: &'static [DataType],
    /// For a use that reads integers ([`read_u32`]): the integer types allowed.
    pub integers: &'static [DataType],
    /// What the use is, for messages ("POSITION").
    pub what: &'static str,
}

fn components(d: Dimensions) -> usize {
    match d {
        Dimensions::Scalar => 1,
        Dimensions::Vec2 => 2,
        Dimensions::Vec3 => 3,
        Dimensions::Vec4 | Dimensions::Mat2 => 4,
        Dimensions::Mat3 => 9,
        Dimensions::Mat4 => 16,
    }
}

fn size(t: DataType) -> usize {
    match t {
        DataType::I8 | DataType::U8 => 1,
        DataType::I16 | DataType::U16 => 2,
        DataType::U32 | DataType::F32 => 4,
    }
}

fn pointer(accessor: &Accessor<'_>) -> String {
    format!("/accessors/{}", accessor.index())
}

/// One element's components as f32 (floats as they are, normalised integers scaled).
fn component(bytes: &[u8], t: DataType, normalised: bool) -> f32 {
    let b = |i: usize| bytes.get(i).copied().unwrap_or(0);
    let (value, scale) = match t {
        DataType::F32 => return f32::from_le_bytes([b(0), b(1), b(2), b(3)]),
        DataType::I8 => (f32::from(b(0) as i8), 127.0),
        DataType::U8 => (f32::from(b(0)), 255.0),
        DataType::I16 => (f32::from(i16::from_le_bytes([b(0), b(1)])), 32767.0),
        DataType::U16 => (f32::from(u16::from_le_bytes([b(0), b(1)])), 65535.0),
        DataType::U32 => (u32::from_le_bytes([b(0), b(1), b(2), b(3)]) as f32, 1.0),
    };
    if normalised {
        (value / scale).max(-1.0)
    } else {
        value
    }
}

fn integer(bytes: &[u8], t: DataType) -> u32 {
    let b = |i: usize| bytes.get(i).copied().unwrap_or(0);
    match t {
        DataType::U8 | DataType::I8 => u32::from(b(0)),
        DataType::U16 | DataType::I16 => u32::from(u16::from_le_bytes([b(0), b(1)])),
        DataType::U32 | DataType::F32 => u32::from_le_bytes([b(0), b(1), b(2), b(3)]),
    }
}

/// The bytes of `count` elements of `element` bytes each, `stride` apart, starting `offset` into
/// the view: checked against the view and the view against its buffer.
fn elements<'b>(
    at: &str,
    view: &::gltf::buffer::View<'_>,
    offset: usize,
    count: usize,
    element: usize,
    buffers: &'b [Vec<u8>],
) -> Result<(&'b [u8], usize), Fail> {
    let view_at = format!("/bufferViews/{}", view.index());
    let buffer = buffers.get(view.buffer().index()).ok_or_else(|| {
        Fail::at(
            view_at.clone(),
            "refers to a buffer that is not loaded".into(),
        )
    })?;
    let view_end = view.offset().checked_add(view.length());
    let view_bytes = view_end
        .and_then(|end| buffer.get(view.offset()..end))
        .ok_or_else(|| {
            Fail::at(
                view_at.clone(),
                format!(
                    "bytes {}..{} are past the end of buffer {} ({} bytes)",
                    view.offset(),
                    view.offset().saturating_add(view.length()),
                    view.buffer().index(),
                    buffer.len()
                ),
            )
        })?;
    let stride = view.stride().unwrap_or(element);
    if stride < element {
        return Err(Fail::at(
            view_at,
            format!("byteStride {stride} is smaller than the {element}-byte element of {at}"),
        ));
    }
    let needed = count
        .checked_sub(1)
        .and_then(|n| n.checked_mul(stride))
        .and_then(|n| n.checked_add(element))
        .and_then(|n| n.checked_add(offset))
        .unwrap_or(if count == 0 { offset } else { usize::MAX });
    let bytes = view_bytes.get(offset..needed.max(offset)).ok_or_else(|| {
        Fail::at(
            at.to_owned(),
            format!(
                "its {count} elements need {needed} bytes of buffer view {}, which has {}",
                view.index(),
                view_bytes.len()
            ),
        )
    })?;
    Ok((bytes, stride))
}

/// Checks the accessor's type against `want`: its component count and component type.
fn check(accessor: &Accessor<'_>, want: &Want, integers: bool) -> Result<(), Fail> {
    let t = accessor.data_type();
    let allowed = if integers {
        want.integers.contains(&t) && !accessor.normalized()
    } else {
        t == DataType::F32 || (accessor.normalized() && want.normalised.contains(&t))
    };
    if accessor.dimensions() != want.dimensions || !allowed {
        return Err(Fail::at(
            pointer(accessor),
            format!(
                "{} must be {:?} of {}, but accessor {} is {:?} of {:?}{}",
                want.what,
                want.dimensions,
                if integers {
                    "unsigned integers"
                } else {
                    "floats (or normalised integers where allowed)"
                },
                accessor.index(),
                accessor.dimensions(),
                t,
                if accessor.normalized() {
                    " (normalised)"
                } else {
                    ""
                }
            ),
        ));
    }
    Ok(())
}

/// Accessors without a buffer view (zeros plus sparse values) larger than this are refused:
/// their count alone would make the loader allocate, and no real file has one.
const MAX_VIEWLESS_ELEMENTS: usize = 1 << 24;

/// The accessor's element bytes, `element` each, back to back: zeros without a buffer view (as
/// the specification says), then its sparse substitutions.
fn element_bytes(accessor: &Accessor<'_>, buffers: &[Vec<u8>]) -> Result<Vec<u8>, Fail> {
    let at = pointer(accessor);
    let element = size(accessor.data_type()) * components(accessor.dimensions());
    let count = accessor.count();
    let mut out: Vec<u8> = match accessor.view() {
        Some(view) => {
            let (bytes, stride) = elements(&at, &view, accessor.offset(), count, element, buffers)?;
            if stride == element {
                bytes.to_vec()
            } else {
                (0..count)
                    .flat_map(|i| bytes.get(i * stride..i * stride + element).unwrap_or(&[]))
                    .copied()
                    .collect()
            }
        }
        None if count > MAX_VIEWLESS_ELEMENTS => {
            return Err(Fail::at(
                at,
                format!("{count} elements without a buffer view is more than bounce allows"),
            ));
        }
        None => vec![0; count * element],
    };
    if let Some(sparse) = accessor.sparse() {
        let n = sparse.count();
        let indices = sparse.indices();
        let index_type = match indices.index_type() {
            ::gltf::accessor::sparse::IndexType::U8 => DataType::U8,
            ::gltf::accessor::sparse::IndexType::U16 => DataType::U16,
            ::gltf::accessor::sparse::IndexType::U32 => DataType::U32,
        };
        let sparse_at = format!("{at}/sparse");
        let (index_bytes, index_stride) = elements(
            &sparse_at,
            &indices.view(),
            indices.offset(),
            n,
            size(index_type),
            buffers,
        )?;
        let values = sparse.values();
        let (value_bytes, value_stride) = elements(
            &sparse_at,
            &values.view(),
            values.offset(),
            n,
            element,
            buffers,
        )?;
        for k in 0..n {
            let i = integer(
                index_bytes.get(k * index_stride..).unwrap_or(&[]),
                index_type,
            );
            let slot = (i as usize)
                .checked_mul(element)
                .and_then(|start| out.get_mut(start..start + element))
                .ok_or_else(|| {
                    Fail::at(
                        sparse_at.clone(),
                        format!("sparse index {i} is past the accessor's {count} elements"),
                    )
                })?;
            let start = k * value_stride;
            if let Some(value) = value_bytes.get(start..start + element) {
                slot.copy_from_slice(value);
            }
        }
    }
    Ok(out)
}

/// The accessor as `N`-component float vectors.
pub fn read_floats<const N: usize>(
    accessor: &Accessor<'_>,
    want: &Want,
    buffers: &[Vec<u8>],
) -> Result<Vec<[f32; N]>, Fail> {
    check(accessor, want, false)?;
    let t = accessor.data_type();
    let s = size(t);
    let normalised = accessor.normalized();
    Ok(element_bytes(accessor, buffers)?
        .chunks_exact(s * N)
        .map(|e| std::array::from_fn(|c| component(e.get(c * s..).unwrap_or(&[]), t, normalised)))
        .collect())
}

/// The accessor as unsigned integers (indices).
pub fn read_u32(
    accessor: &Accessor<'_>,
    want: &Want,
    buffers: &[Vec<u8>],
) -> Result<Vec<u32>, Fail> {
    check(accessor, want, true)?;
    let t = accessor.data_type();
    Ok(element_bytes(accessor, buffers)?
        .chunks_exact(size(t))
        .map(|e| integer(e, t))
        .collect())
}
