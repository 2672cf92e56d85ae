//! Conversions between the core crates' types (glam 0.34 `DVec3`, `DQuat`, blast-core's
//! [`Pose`] and [`MassProperties`](blast_core::mesh::MassProperties)) and rapier3d-f64 0.36's
//! (glam 0.33 through `glamx`).
//!
//! The two glam versions are different types, so values cross by value, as arrays: three or
//! four `f64`s per call, bit for bit. The core crates' public types stay free of any physics
//! engine's release cycle.

use blast_core::body::Pose;
use glam::{DQuat, DVec3};
use rapier3d_f64::dynamics::{MassProperties, RigidBody};
use rapier3d_f64::math::{Matrix, Rotation, Vector};

/// A glam `DVec3` as rapier's vector.
pub fn to_rapier(v: DVec3) -> Vector {
    Vector::from_array(v.to_array())
}

/// Rapier's vector as a glam `DVec3`.
pub fn from_rapier(v: Vector) -> DVec3 {
    DVec3::from_array(v.to_array())
}

/// A unit quaternion as rapier's rotation (the same four components).
pub fn rotation_to_rapier(q: DQuat) -> Rotation {
    Rotation::from_xyzw(q.x, q.y, q.z, q.w)
}

/// Rapier's rotation as a glam `DQuat` (the same four components).
pub fn rotation_from_rapier(r: Rotation) -> DQuat {
    DQuat::from_array(r.to_array())
}

/// A blast-core pose as rapier's pose (translation and rotation).
pub fn pose_to_rapier(pose: &Pose) -> rapier3d_f64::math::Pose {
    rapier3d_f64::math::Pose::from_parts(
        to_rapier(pose.position),
        rotation_to_rapier(pose.rotation),
    )
}

/// Rapier's pose as a blast-core pose.
pub fn pose_from_rapier(pose: &rapier3d_f64::math::Pose) -> Pose {
    Pose::new(
        from_rapier(pose.translation),
        rotation_from_rapier(pose.rotation),
    )
}

/// The pose of a rapier body (its frame, not its centre of mass) as a blast-core pose.
pub fn pose_of(body: &RigidBody) -> Pose {
    Pose::new(
        from_rapier(body.translation()),
        rotation_from_rapier(*body.rotation()),
    )
}

/// Blast-core's (or a fracture shard's) mass properties as rapier's: mass, centre of mass
/// and the full inertia tensor about it, all in the body frame, with the principal axes right
/// at every scale.
///
/// Rapier 0.36 diagonalises an inertia tensor (`MassProperties::with_inertia_matrix`, glamx
/// 0.3's `SymmetricEigen3`) with an absolute threshold: when the squared cross products of the
/// tensor's columns are all under 1e-20 it takes the x axis as the first principal axis. Every
/// tensor under about 1e-5 kg·m² (a shard of a few grams) then gets principal axes that are
/// not its own (the principal moments stay right). This conversion hands rapier the tensor
/// scaled by a power of two to a largest entry in [1, 2) and scales the principal moments
/// back: exact in binary, so a tensor that rapier diagonalises right gives the same bits as
/// [`mass_properties_to_rapier_direct`].
pub fn mass_properties_to_rapier(m: &blast_core::mesh::MassProperties) -> MassProperties {
    let largest = m
        .inertia
        .to_cols_array()
        .iter()
        .fold(0.0_f64, |a, &b| a.max(b.abs()));
    // The binary exponent of the largest entry; 2^-e is exact for normal numbers.
    let e = ((largest.to_bits() >> 52) & 0x7ff) as i64 - 1023;
    if !largest.is_normal() || !(-1000..=1000).contains(&e) {
        return mass_properties_to_rapier_direct(m);
    }
    let down = f64::from_bits(((1023 - e) as u64) << 52);
    let mut scaled = MassProperties::with_inertia_matrix(
        to_rapier(m.center_of_mass),
        m.mass,
        Matrix::from_cols_array(&m.inertia.to_cols_array()) * down,
    );
    // inv(λ·2^-e) = inv(λ)·2^e: back to the tensor's own scale.
    scaled.inv_principal_inertia *= down;
    scaled
}

/// [`mass_properties_to_rapier`] without the rescaling: the tensor as it is to rapier's
/// `MassProperties::with_inertia_matrix`, whose principal axes are wrong for tensors under
/// about 1e-5 kg·m² (see [`mass_properties_to_rapier`]). What blast-fracture's bakes use, so
/// that their committed digests stay what they are ([`crate::InertiaConversion::Direct`]).
pub fn mass_properties_to_rapier_direct(m: &blast_core::mesh::MassProperties) -> MassProperties {
    MassProperties::with_inertia_matrix(
        to_rapier(m.center_of_mass),
        m.mass,
        Matrix::from_cols_array(&m.inertia.to_cols_array()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_round_trip_bit_for_bit() {
        let v = DVec3::new(0.1, -2.5e-7, 3.0e9);
        assert_eq!(from_rapier(to_rapier(v)), v);
        let q = DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -1.2, 2.9);
        assert_eq!(rotation_from_rapier(rotation_to_rapier(q)), q);
        let pose = Pose::new(v, q);
        let back = pose_from_rapier(&pose_to_rapier(&pose));
        assert_eq!(
            (back.position, back.rotation),
            (pose.position, pose.rotation)
        );
        // The same point through either pose.
        let p = DVec3::new(0.2, 0.7, -0.4);
        let r = from_rapier(pose_to_rapier(&pose).transform_point(to_rapier(p)));
        assert!((r - pose.transform_point(p)).length() < 1e-6 * v.length());
    }

    /// A 10 g shard's tensor (a few 1e-7 kg·m²) with in-plane axes 30° off x and y: rapier's
    /// own diagonalisation puts its principal axes on x and y (this test fails once rapier
    /// fixes that, and the bakes can then drop `InertiaConversion::Direct`); the rescaled
    /// conversion keeps the tensor. A 2 kg brick's tensor gives the same bits either way.
    #[test]
    fn small_tensors_keep_their_principal_axes() {
        let tensor = |scale: f64| {
            let r = glam::DMat3::from_rotation_z(30f64.to_radians());
            let d = glam::DMat3::from_diagonal(DVec3::new(0.9, 1.7, 2.6) * scale);
            blast_core::mesh::MassProperties {
                mass: 0.01,
                center_of_mass: DVec3::new(1e-3, 0.0, 0.0),
                inertia: r * d * r.transpose(),
            }
        };
        let error = |m: &blast_core::mesh::MassProperties, r: MassProperties| {
            let back = r.reconstruct_inertia_matrix().to_cols_array();
            let exact = m.inertia.to_cols_array();
            back.iter()
                .zip(exact)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
                / m.inertia.z_axis.z
        };
        let shard = tensor(1e-7);
        assert!(error(&shard, mass_properties_to_rapier(&shard)) < 1e-12);
        assert!(error(&shard, mass_properties_to_rapier_direct(&shard)) > 0.1);
        let brick = tensor(1e-2);
        let (a, b) = (
            mass_properties_to_rapier(&brick),
            mass_properties_to_rapier_direct(&brick),
        );
        assert!(error(&brick, a) < 1e-12);
        assert_eq!(a.inv_principal_inertia, b.inv_principal_inertia);
        assert_eq!(
            a.principal_inertia_local_frame,
            b.principal_inertia_local_frame
        );
        assert_eq!((a.local_com, a.inv_mass), (b.local_com, b.inv_mass));
    }
}
