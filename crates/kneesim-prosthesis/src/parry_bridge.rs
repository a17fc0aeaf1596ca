//! Conversions between the project's nalgebra types and parry's/rapier's glam types — the one
//! place where they meet.

use kneesim_mesh::SurfaceMesh;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::shape::{TriMesh, TriMeshFlags};

use crate::ProsthesisError;

/// nalgebra point → glam vector (parry has no point type).
pub fn to_glam_point(p: &Point3<f64>) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

/// nalgebra vector → glam vector.
pub fn to_glam_vector(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// glam vector → nalgebra point.
pub fn to_point(v: Vector) -> Point3<f64> {
    Point3::new(v.x, v.y, v.z)
}

/// glam vector → nalgebra vector.
pub fn to_vector(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// nalgebra isometry → parry/rapier pose.
pub fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        to_glam_vector(&iso.translation.vector),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// parry/rapier pose → nalgebra isometry.
pub fn to_isometry(pose: &Pose) -> Isometry3<f64> {
    let r = pose.rotation;
    let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(r.w, r.x, r.y, r.z));
    Isometry3::from_parts(Translation3::from(to_vector(pose.translation)), q)
}

/// The mesh as a parry triangle mesh (vertices in the mesh's frame), with internal-edge
/// fixing so contacts from behind a triangle are dropped.
pub fn to_trimesh(mesh: &SurfaceMesh) -> Result<TriMesh, ProsthesisError> {
    let vertices = mesh.vertices.iter().map(to_glam_point).collect();
    TriMesh::with_flags(
        vertices,
        mesh.triangles.clone(),
        TriMeshFlags::FIX_INTERNAL_EDGES,
    )
    .map_err(|e| ProsthesisError::Seating(format!("cannot build a collision mesh: {e:?}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_round_trip_and_action_agree() {
        let iso = Isometry3::new(Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.3, -0.5, 0.7));
        let pose = to_pose(&iso);
        let p = Point3::new(0.01, 0.02, -0.03);
        let a = iso * p;
        let b = to_point(pose * to_glam_point(&p));
        assert!((a - b).norm() < 1e-14);
        let back = to_isometry(&pose);
        assert!((back * p - a).norm() < 1e-14);
    }
}
