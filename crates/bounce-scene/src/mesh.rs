//! The scene's geometry in the shape the GPU wants it: one vertex buffer, one index buffer, and
//! one draw per material range of that index buffer.

use crate::bounds::Bounds;

/// A range of `Mesh::indices` drawn with one material.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Draw {
    pub first_index: u32,
    pub index_count: u32,
    /// Index into the materials list that came with the mesh.
    pub material: usize,
}

/// Every vertex attribute array has one entry per vertex (`uvs` is zero-filled when the file has
/// none); `indices` is a triangle list.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    pub uvs: Vec<[f32; 2]>,
    pub indices: Vec<u32>,
    pub draws: Vec<Draw>,
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// The bounds of the vertices its triangles use (a dangling index, possible in a mesh built
    /// in code, counts nothing); `None` without triangles.
    pub fn bounds(&self) -> Option<Bounds> {
        Bounds::from_points(
            self.indices
                .iter()
                .filter_map(|&i| self.positions.get(i as usize))
                .map(|&p| glam::Vec3::from(p)),
        )
    }

    /// The triangles of one draw, as vertex indices.
    pub fn draw_triangles(&self, draw: &Draw) -> impl Iterator<Item = [u32; 3]> + '_ {
        let start = draw.first_index as usize;
        let end = start + draw.index_count as usize;
        self.indices
            .get(start..end)
            .unwrap_or(&[])
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]])
    }

    /// Every triangle with its material index, in index-buffer order.
    pub fn triangles(&self) -> impl Iterator<Item = ([u32; 3], usize)> + '_ {
        self.draws
            .iter()
            .flat_map(move |d| self.draw_triangles(d).map(move |t| (t, d.material)))
    }
}

/// What the loader found and fixed, so tools can report it instead of logging.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LoadStats {
    /// Triangles kept (after dropping degenerate ones).
    pub triangles: usize,
    /// Zero-area (or NaN-area) triangles dropped.
    pub degenerate_skipped: usize,
    /// Some or all of the file had no normals, so area-weighted vertex normals were computed.
    pub normals_generated: bool,
    /// Normals in the file that were zero-length or not finite, replaced by geometric ones.
    pub normals_repaired: usize,
    /// Normals in the file that were finite but not unit length, normalised.
    pub normals_normalised: usize,
    /// Texture coordinates in the file that were not finite, set to (0, 0).
    pub uvs_repaired: usize,
    /// A material library named by `mtllib` does not exist: the default material was used.
    pub missing_materials: bool,
    /// Material channels outside [0, 1] clamped (an albedo above 1 would create energy).
    pub albedo_clamped: usize,
    /// What a tool should say once (a glTF's skipped primitives, a blended material drawn
    /// opaque, ...), each a whole sentence naming the file.
    pub warnings: Vec<String>,
    /// What a tool should say only when asked to be verbose (parts of a file that bounce reads
    /// past by design: metallic-roughness, normal and emissive maps, ...).
    pub notes: Vec<String>,
}
