//! A glTF mesh (its primitives) as one bounce [`Mesh`]: the primitives' vertices back to back,
//! one draw per primitive with its material. Triangle lists, strips and fans are drawn; points
//! and lines are not surfaces and are skipped (the caller warns once).

use ::gltf::accessor::{DataType, Dimensions};
use ::gltf::mesh::Mode;

use super::Fail;
use super::accessor::{Want, read_floats, read_u32};
use crate::mesh::{Draw, LoadStats, Mesh};
use crate::obj::{geometry::is_degenerate, normals};

const POSITION: Want = Want {
    dimensions: Dimensions::Vec3,
    normalised: &[],
    integers: &[],
    what: "POSITION",
};
const NORMAL: Want = Want {
    dimensions: Dimensions::Vec3,
    normalised: &[],
    integers: &[],
    what: "NORMAL",
};
const TEXCOORD: Want = Want {
    dimensions: Dimensions::Vec2,
    normalised: &[DataType::U8, DataType::U16],
    integers: &[],
    what: "TEXCOORD_0",
};
const INDICES: Want = Want {
    dimensions: Dimensions::Scalar,
    normalised: &[],
    integers: &[DataType::U8, DataType::U16, DataType::U32],
    what: "indices",
};

/// One mesh converted, with what was left out of it.
pub struct Converted {
    pub mesh: Mesh,
    pub stats: LoadStats,
    /// Pointers of primitives skipped for not being triangles (or having no positions).
    pub skipped: Vec<String>,
    /// Whether a primitive has morph targets (drawn without them).
    pub morphed: bool,
}

/// Converts mesh `mesh`; `default_material` is the index primitives without a material use.
pub fn convert(
    mesh: &::gltf::Mesh<'_>,
    buffers: &[Vec<u8>],
    default_material: usize,
) -> Result<Converted, Fail> {
    let mut out = Converted {
        mesh: Mesh::default(),
        stats: LoadStats::default(),
        skipped: Vec::new(),
        morphed: false,
    };
    for primitive in mesh.primitives() {
        let at = format!("/meshes/{}/primitives/{}", mesh.index(), primitive.index());
        let Some(triangles) = triangulate(&primitive, &at, buffers)? else {
            out.skipped.push(at);
            continue;
        };
        out.morphed |= primitive.morph_targets().next().is_some();
        let material = primitive.material().index().unwrap_or(default_material);
        append(&mut out, &primitive, &at, &triangles, buffers, material)?;
    }
    Ok(out)
}

/// The primitive's triangles as vertex indices (checked against the vertex count), or `None`
/// for a primitive that is not made of triangles or has no positions.
fn triangulate(
    primitive: &::gltf::Primitive<'_>,
    at: &str,
    buffers: &[Vec<u8>],
) -> Result<Option<Vec<[u32; 3]>>, Fail> {
    let Some(positions) = primitive.get(&::gltf::Semantic::Positions) else {
        return Ok(None);
    };
    let vertices = positions.count();
    let indices: Vec<u32> = match primitive.indices() {
        Some(accessor) => {
            let indices = read_u32(&accessor, &INDICES, buffers)?;
            if let Some((i, &bad)) = indices
                .iter()
                .enumerate()
                .find(|&(_, &v)| v as usize >= vertices)
            {
                return Err(Fail::at(
                    format!("{at}/indices"),
                    format!(
                        "index {i} of accessor {} is {bad}, past the primitive's {vertices} \
                         vertices",
                        accessor.index()
                    ),
                ));
            }
            indices
        }
        None => (0..u32::try_from(vertices).map_err(|_| too_many(at))?).collect(),
    };
    let triangles = match primitive.mode() {
        Mode::Triangles => indices
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]])
            .collect(),
        // Every other strip triangle is wound the other way round; flip it back.
        Mode::TriangleStrip => indices
            .windows(3)
            .enumerate()
            .map(|(i, t)| {
                if i % 2 == 0 {
                    [t[0], t[1], t[2]]
                } else {
                    [t[1], t[0], t[2]]
                }
            })
            .collect(),
        Mode::TriangleFan => match indices.split_first() {
            Some((&centre, rest)) => rest.windows(2).map(|t| [centre, t[0], t[1]]).collect(),
            None => Vec::new(),
        },
        Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip => return Ok(None),
    };
    Ok(Some(triangles))
}

fn too_many(at: &str) -> Fail {
    Fail::at(
        at.to_owned(),
        "the mesh has more vertices than 32-bit indices reach".into(),
    )
}

/// A primitive's vertex attributes, each one per vertex.
struct Attributes {
    positions: Vec<[f32; 3]>,
    uvs: Option<Vec<[f32; 2]>>,
    normals: Option<Vec<[f32; 3]>>,
}

/// Reads POSITION (all finite), TEXCOORD_0 and NORMAL, checking they have as many elements.
fn read_attributes(
    primitive: &::gltf::Primitive<'_>,
    at: &str,
    buffers: &[Vec<u8>],
) -> Result<Attributes, Fail> {
    let positions_accessor = primitive
        .get(&::gltf::Semantic::Positions)
        .ok_or_else(|| Fail::at(at.to_owned(), "has no POSITION".into()))?;
    let positions: Vec<[f32; 3]> = read_floats(&positions_accessor, &POSITION, buffers)?;
    if let Some((i, p)) = positions
        .iter()
        .enumerate()
        .find(|(_, p)| !p.iter().all(|c| c.is_finite()))
    {
        return Err(Fail::at(
            format!("/accessors/{}", positions_accessor.index()),
            format!(
                "POSITION {i} is not finite ({}, {}, {}) (used by {at})",
                p[0], p[1], p[2]
            ),
        ));
    }
    let uvs: Option<Vec<[f32; 2]>> = primitive
        .get(&::gltf::Semantic::TexCoords(0))
        .map(|a| read_floats(&a, &TEXCOORD, buffers))
        .transpose()?;
    let file_normals: Option<Vec<[f32; 3]>> = primitive
        .get(&::gltf::Semantic::Normals)
        .map(|a| read_floats(&a, &NORMAL, buffers))
        .transpose()?;
    for (what, count) in [
        ("TEXCOORD_0", uvs.as_ref().map(Vec::len)),
        ("NORMAL", file_normals.as_ref().map(Vec::len)),
    ] {
        if count.is_some_and(|n| n != positions.len()) {
            return Err(Fail::at(
                format!("{at}/attributes/{what}"),
                format!(
                    "has {} elements, but POSITION has {}",
                    count.unwrap_or(0),
                    positions.len()
                ),
            ));
        }
    }
    Ok(Attributes {
        positions,
        uvs,
        normals: file_normals,
    })
}

/// Appends the primitive's kept triangles as one draw. Without
/// normals every triangle gets its own three vertices with its face's normal (flat shading,
/// as the specification asks).
fn append(
    out: &mut Converted,
    primitive: &::gltf::Primitive<'_>,
    at: &str,
    triangles: &[[u32; 3]],
    buffers: &[Vec<u8>],
    material: usize,
) -> Result<(), Fail> {
    let Attributes {
        positions,
        uvs,
        normals: file_normals,
    } = read_attributes(primitive, at, buffers)?;
    let kept: Vec<[u32; 3]> = triangles
        .iter()
        .copied()
        .filter(|t| {
            let p = |i: u32| positions[i as usize];
            !is_degenerate(p(t[0]), p(t[1]), p(t[2]))
        })
        .collect();
    out.stats.degenerate_skipped += triangles.len() - kept.len();
    // glTF puts v = 0 at the image's top row, OBJ (and bounce's sampling) at its bottom.
    let uv = |i: u32| {
        uvs.as_ref().map_or([0.0, 0.0], |uvs| {
            let [u, v] = uvs[i as usize];
            if u.is_finite() && v.is_finite() {
                [u, 1.0 - v]
            } else {
                [0.0, 0.0]
            }
        })
    };
    let mesh = &mut out.mesh;
    let base = u32::try_from(mesh.positions.len()).map_err(|_| too_many(at))?;
    let first_index = u32::try_from(mesh.indices.len()).map_err(|_| too_many(at))?;
    match file_normals {
        Some(file) => {
            let normals = normals::resolve(&positions, &kept, Some(file), &mut out.stats);
            mesh.uvs.extend((0..positions.len() as u32).map(uv));
            mesh.positions.extend_from_slice(&positions);
            mesh.normals.extend(normals);
            for t in &kept {
                for v in t {
                    mesh.indices
                        .push(base.checked_add(*v).ok_or_else(|| too_many(at))?);
                }
            }
        }
        None => {
            out.stats.normals_generated |= !kept.is_empty();
            let mut next = base;
            for t in &kept {
                let p = t.map(|i| glam::Vec3::from(positions[i as usize]));
                let n = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
                for &v in t {
                    mesh.positions.push(positions[v as usize]);
                    mesh.normals.push(n.to_array());
                    mesh.uvs.push(uv(v));
                    mesh.indices.push(next);
                    next = next.checked_add(1).ok_or_else(|| too_many(at))?;
                }
            }
        }
    }
    let index_count = u32::try_from(kept.len() * 3).map_err(|_| too_many(at))?;
    if index_count > 0 {
        mesh.draws.push(Draw {
            first_index,
            index_count,
            material,
        });
    }
    out.stats.triangles += kept.len();
    Ok(())
}
