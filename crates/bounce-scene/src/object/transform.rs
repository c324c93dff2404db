//! An object's placement: translation, rotation and per-axis scale, applied as `T · R · S` (the
//! scale in the mesh's own axes, then the rotation, then the translation).

use glam::{Mat3, Mat4, Quat, Vec3};

/// Translation, rotation and scale. Kept as its three parts rather than a matrix so that
/// animations can interpolate each part (lerp, slerp) and compose them without shear.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    pub translation: Vec3,
    /// Unit length.
    pub rotation: Quat,
    /// Per axis, in the mesh's own axes; never zero on any axis (the loader refuses it). A
    /// negative axis mirrors the mesh, see [`Transform::mirrors`].
    pub scale: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Transform {
    pub const IDENTITY: Transform = Transform {
        translation: Vec3::ZERO,
        rotation: Quat::IDENTITY,
        scale: Vec3::ONE,
    };

    /// Bit-for-bit the identity: a mesh placed with it is used as it is, untouched by any
    /// arithmetic (what keeps a scene's single `mesh:` byte-identical to before objects).
    pub fn is_identity(&self) -> bool {
        *self == Self::IDENTITY
    }

    /// The model matrix, `T · R · S`.
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }

    /// The matrix that takes normals to world space: the inverse transpose of the model matrix's
    /// linear part. For `R · S` that is `R · S⁻¹`; under non-uniform scale it differs from the
    /// model matrix, which would tilt normals off their surfaces. The result is not unit length
    /// per normal: callers renormalise.
    pub fn normal_matrix(&self) -> Mat3 {
        Mat3::from_quat(self.rotation) * Mat3::from_diagonal(self.scale.recip())
    }

    /// An odd number of negative scale axes turns the mesh inside out: its triangles' winding
    /// must be reversed for their front faces (and geometric normals) to stay outside.
    pub fn mirrors(&self) -> bool {
        self.scale.x * self.scale.y * self.scale.z < 0.0
    }

    /// `self` followed by `motion`, as an animation moves an object: translations add, the
    /// motion's rotation comes after the object's own (about the object's origin, in world
    /// axes) and scales multiply per axis (in the mesh's axes). The result is again a plain
    /// translation-rotation-scale, which a product of matrices would not be.
    pub fn then(&self, motion: &Transform) -> Transform {
        Transform {
            translation: self.translation + motion.translation,
            rotation: (motion.rotation * self.rotation).normalize(),
            scale: self.scale * motion.scale,
        }
    }

    pub fn is_finite(&self) -> bool {
        self.translation.is_finite() && self.rotation.is_finite() && self.scale.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normals_stay_perpendicular_under_non_uniform_scale() {
        let transform = Transform {
            translation: Vec3::new(5.0, -2.0, 1.0),
            rotation: Quat::from_euler(glam::EulerRot::ZYX, 0.3, 1.1, -0.4),
            scale: Vec3::new(3.0, 0.25, -2.0),
        };
        let linear = Mat3::from_mat4(transform.matrix());
        // A tilted surface: its normal and two tangents spanning it.
        let normal = Vec3::new(1.0, 2.0, 0.5).normalize();
        let t1 = normal.any_orthonormal_vector();
        let t2 = normal.cross(t1);
        let world_normal = (transform.normal_matrix() * normal).normalize();
        for tangent in [t1, t2] {
            let world_tangent = linear * tangent;
            assert!(
                world_normal.dot(world_tangent).abs() < 1e-5 * world_tangent.length(),
                "{world_normal} . {world_tangent}"
            );
        }
        // The model matrix itself would not do: with this scale it tilts the normal.
        let naive = (linear * normal).normalize();
        assert!(naive.dot(linear * t1).abs() > 1e-2);
    }

    #[test]
    fn the_identity_is_recognised_and_its_matrix_is_exact() {
        assert!(Transform::IDENTITY.is_identity());
        assert_eq!(Transform::IDENTITY.matrix(), Mat4::IDENTITY);
        assert!(!Transform::IDENTITY.mirrors());
        let mirrored = Transform {
            scale: Vec3::new(-1.0, 1.0, 1.0),
            ..Transform::IDENTITY
        };
        assert!(mirrored.mirrors() && !mirrored.is_identity());
    }

    #[test]
    fn then_adds_translations_composes_rotations_and_multiplies_scales() {
        let base = Transform {
            translation: Vec3::new(1.0, 0.0, 0.0),
            rotation: Quat::from_rotation_x(0.5),
            scale: Vec3::new(2.0, 1.0, 1.0),
        };
        let motion = Transform {
            translation: Vec3::new(0.0, 3.0, 0.0),
            rotation: Quat::from_rotation_y(0.25),
            scale: Vec3::splat(0.5),
        };
        let moved = base.then(&motion);
        assert_eq!(moved.translation, Vec3::new(1.0, 3.0, 0.0));
        assert_eq!(moved.scale, Vec3::new(1.0, 0.5, 0.5));
        let expected = Quat::from_rotation_y(0.25) * Quat::from_rotation_x(0.5);
        assert!(moved.rotation.abs_diff_eq(expected, 1e-6));
    }
}
