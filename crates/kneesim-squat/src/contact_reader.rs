//! [`read_contacts`]: turning rapier's solver contacts into a recorded [`ContactSet`].

use kneesim_prosthesis::parry_bridge::{to_point, to_vector};
use kneesim_trajectory::{ContactPoint, ContactSet};
use rapier3d_f64::parry::query::PointQueryWithLocation;
use rapier3d_f64::prelude::*;

/// Which surface of a femur–other pair is the reference that penetration is measured against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactReference {
    /// The other body's surface (the tibial insert for femur–tibia contact).
    Other,
    /// The femoral surface (the trochlea for femur–patella contact).
    Femur,
}

/// How far below the reference surface a contact point may be looked for (m); deeper points
/// are reported at this depth.
const MAX_DEPTH_SEARCH_M: f64 = 5e-3;

/// Depth of `x` (world) below the surface of `reference` (m, positive inside): the distance to
/// its projection on the nearest triangle, signed by that triangle's outward normal. This is
/// the geometric penetration of one surface into the other; the per-triangle-pair depth of
/// the narrow phase is not, because two intersecting triangles report how far one would have
/// to move to clear the other, which grows with the triangle size while they slide across
/// each other.
fn depth_below(reference: &Collider, x: Vector) -> Option<f64> {
    let mesh = reference.shape().as_trimesh()?;
    let pose = reference.position();
    let local = pose.inverse_transform_point(x);
    let (proj, (triangle, _)) =
        mesh.project_local_point_and_get_location_with_max_dist(local, false, MAX_DEPTH_SEARCH_M)?;
    let n = mesh.triangle(triangle).normal()?;
    Some((proj.point - local).dot(n))
}

/// The contacts of the last step between any of the `femur` colliders and the `other`
/// collider, as forces on the femur, with penetration measured against the `other` surface:
/// see [`read_contacts_against`].
pub fn read_contacts(
    world: &PhysicsWorld,
    femur: &[ColliderHandle],
    other: ColliderHandle,
) -> ContactSet {
    read_contacts_against(world, femur, other, ContactReference::Other)
}

/// The contacts of the last step between any of the `femur` colliders and the `other`
/// collider, as forces on the femur: one [`ContactPoint`] per loaded solver contact, with the
/// normal (pointing from the other body to the femur), normal force = impulse / dt, friction
/// force from the world-space friction impulse, the surface points in each body's local frame
/// (colliders sit at their bodies' origins), and the penetration: the depth of the contact's
/// point on the non-reference body below the `reference` surface (see [`ContactReference`];
/// negative is a gap), measured on the meshes. Impulses are read from the solver manifolds
/// (clustered or not).
pub fn read_contacts_against(
    world: &PhysicsWorld,
    femur: &[ColliderHandle],
    other: ColliderHandle,
    reference: ContactReference,
) -> ContactSet {
    let dt = world.integration_parameters.dt;
    let mut set = ContactSet::default();
    for pair in world.narrow_phase.contact_pairs_with(other) {
        let femur_is_1 = femur.contains(&pair.collider1);
        if !femur_is_1 && !femur.contains(&pair.collider2) {
            continue;
        }
        let s = if femur_is_1 { 1.0 } else { -1.0 };
        let (femur_c, other_c) = if femur_is_1 {
            (pair.collider1, pair.collider2)
        } else {
            (pair.collider2, pair.collider1)
        };
        let reference_c = match reference {
            ContactReference::Other => other_c,
            ContactReference::Femur => femur_c,
        };
        let reference_collider = world.colliders.get(reference_c);
        for m in pair.solver_manifolds() {
            let n = to_vector(m.data.normal);
            for sc in &m.data.solver_contacts {
                let Some(pt) = m.points.get(sc.contact_indices()[0] as usize) else {
                    continue;
                };
                if pt.data.impulse <= 0.0 {
                    continue;
                }
                let (w1, w2) = m.data.solver_contact_world_points(sc, &world.bodies);
                // `impulse` acts on collider 1 along −n (n points out of collider 1).
                let (on_femur, on_other) = if femur_is_1 {
                    (to_point(pt.local_p1), to_point(pt.local_p2))
                } else {
                    (to_point(pt.local_p2), to_point(pt.local_p1))
                };
                // The point of the non-reference body, in the world.
                let probe = if reference_c == pair.collider1 {
                    w2
                } else {
                    w1
                };
                let penetration = reference_collider
                    .and_then(|c| depth_below(c, probe))
                    .unwrap_or(-pt.dist);
                set.points.push(ContactPoint {
                    world: nalgebra::center(&to_point(w1), &to_point(w2)),
                    on_femur,
                    on_other,
                    normal: -n * s,
                    normal_force_n: pt.data.impulse / dt,
                    friction_force_n: to_vector(pt.data.warmstart_tangent_world) * (s / dt),
                    penetration_m: penetration,
                });
            }
        }
    }
    set
}
