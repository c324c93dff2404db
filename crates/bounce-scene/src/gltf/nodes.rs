//! The default scene's node hierarchy flattened: every node reached from its roots, with its
//! world matrix (the product of its ancestors' local matrices and its own) and the chain of
//! nodes from its root down to it (what an animation of any of them moves).

use glam::{Mat4, Quat, Vec3};

use super::Fail;

/// One node as the scene reaches it (a node reached twice, which a valid file cannot have, is
/// refused rather than drawn twice).
pub struct Placed {
    pub node: usize,
    /// `/nodes/i`'s name, or `node{i}`.
    pub name: String,
    pub mesh: Option<usize>,
    pub light: Option<usize>,
    pub camera: Option<usize>,
    pub skinned: bool,
    pub world: Mat4,
    /// Node indices from the scene's root to this node, itself last.
    pub chain: Vec<usize>,
}

/// A node's local transform: its `matrix`, or `T · R · S` from its TRS.
pub fn local_matrix(node: &::gltf::Node<'_>) -> Mat4 {
    match node.transform() {
        ::gltf::scene::Transform::Matrix { matrix } => Mat4::from_cols_array_2d(&matrix),
        ::gltf::scene::Transform::Decomposed {
            translation,
            rotation,
            scale,
        } => Mat4::from_scale_rotation_translation(
            Vec3::from(scale),
            Quat::from_array(rotation).normalize(),
            Vec3::from(translation),
        ),
    }
}

/// The nodes of the document's default scene (its first, when it names none), depth first in
/// the order the file lists them.
pub fn flatten(document: &::gltf::Document) -> Result<Vec<Placed>, Fail> {
    let scene = document
        .default_scene()
        .or_else(|| document.scenes().next())
        .ok_or_else(|| Fail::file("the file has no scene to draw".into()))?;
    let mut seen = vec![false; document.nodes().len()];
    let mut out = Vec::new();
    // An explicit stack: a deep hierarchy in a hostile file must not overflow the call stack.
    let mut stack: Vec<(::gltf::Node<'_>, Mat4, Vec<usize>)> = scene
        .nodes()
        .map(|n| (n, Mat4::IDENTITY, Vec::new()))
        .collect();
    stack.reverse();
    while let Some((node, parent, mut chain)) = stack.pop() {
        let index = node.index();
        let Some(slot) = seen.get_mut(index) else {
            continue;
        };
        if *slot {
            return Err(Fail::at(
                format!("/nodes/{index}"),
                "the node is reached twice in the scene (a node has one parent; the hierarchy \
                 has a cycle or a shared child)"
                    .into(),
            ));
        }
        *slot = true;
        let world = parent * local_matrix(&node);
        if !world.is_finite() {
            return Err(Fail::at(
                format!("/nodes/{index}"),
                "its world matrix is not finite".into(),
            ));
        }
        chain.push(index);
        let mut children: Vec<_> = node.children().collect();
        children.reverse();
        for child in children {
            stack.push((child, world, chain.clone()));
        }
        out.push(Placed {
            node: index,
            name: node
                .name()
                .map_or_else(|| format!("node{index}"), str::to_owned),
            mesh: node.mesh().map(|m| m.index()),
            light: node.light().map(|l| l.index()),
            camera: node.camera().map(|c| c.index()),
            skinned: node.skin().is_some(),
            world,
            chain,
        });
    }
    Ok(out)
}
