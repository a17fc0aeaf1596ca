//! [`read_contacts`]: turning rapier's solver contacts into a recorded [`ContactSet`].

use kneesim_prosthesis::parry_bridge::{to_point, to_vector};
use kneesim_trajectory::{ContactPoint, ContactSet};
use rapier3d_f64::prelude::*;

/// The contacts of the last step between any of the `femur` colliders and the `other`
/// collider, as forces on the femur: one [`ContactPoint`] per loaded solver contact, with the
/// normal (pointing from the other body to the femur), normal force = impulse / dt, friction
/// force from the world-space friction impulse, penetration, and the surface points in each
/// body's local frame (colliders sit at their bodies' origins). Impulses are read from the
/// solver manifolds (clustered or not).
pub fn read_contacts(
    world: &PhysicsWorld,
    femur: &[ColliderHandle],
    other: ColliderHandle,
) -> ContactSet {
    let dt = world.integration_parameters.dt;
    let mut set = ContactSet::default();
    for pair in world.narrow_phase.contact_pairs_with(other) {
        let femur_is_1 = femur.contains(&pair.collider1);
        if !femur_is_1 && !femur.contains(&pair.collider2) {
            continue;
        }
        let s = if femur_is_1 { 1.0 } else { -1.0 };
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
                set.points.push(ContactPoint {
                    world: nalgebra::center(&to_point(w1), &to_point(w2)),
                    on_femur,
                    on_other,
                    normal: -n * s,
                    normal_force: pt.data.impulse / dt,
                    friction_force: to_vector(pt.data.warmstart_tangent_world) * (s / dt),
                    penetration: -pt.dist,
                });
            }
        }
    }
    set
}
