//! [`ContactHook`]: one-sided contact normals and slip-speed-dependent Coulomb friction.

use rapier3d_f64::prelude::*;

use crate::AdamsStep;

/// Rapier's contact hook for the squat, run on every contact manifold before the solver.
///
/// **One-sided normals.** Trimesh–trimesh contact makes one manifold per pair of nearby
/// triangles, each with the normal GJK/EPA finds for that pair. Between two conforming
/// surfaces (a femoral condyle in a tibial dish) many pairs overlap slightly and report normals
/// pointing the wrong way, so neighbouring contacts push in opposite directions, squeeze the
/// femur and lock the knee. This hook replaces each manifold's normal by the face normal of the
/// *reference* triangle — the tibial one for femur–tibia pairs, the femoral (trochlear) one for
/// femur–patella pairs — and recomputes each contact's separation along it, so the reference
/// surface acts one-sidedly, like a height field.
///
/// **Friction.** Each manifold's Coulomb coefficient is set from the slip speed at its first
/// contact, like MSC.ADAMS's contact friction: `µ = STEP(v, v_s, µs, 2·v_s, µd)` — static up to
/// the stiction transition velocity `v_s`, dynamic from `2·v_s`, a cubic blend between (see
/// [`AdamsStep`]). Rapier's friction is per manifold since 0.36.
#[derive(Debug, Clone)]
pub struct ContactHook {
    blend: AdamsStep,
    /// Colliders whose triangles give the normal when they take part in a pair.
    reference: Vec<ColliderHandle>,
    /// The patella's collider: in its pairs the other collider (the femur) is the reference.
    patella: Option<ColliderHandle>,
}

impl ContactHook {
    /// Friction with static `mu_s`, dynamic `mu_d` and stiction transition velocity `v_s`
    /// (m/s); no one-sided surfaces yet.
    pub fn new(mu_s: f64, mu_d: f64, v_s: f64) -> Self {
        Self {
            blend: AdamsStep::new(v_s, mu_s, 2.0 * v_s, mu_d),
            reference: Vec::new(),
            patella: None,
        }
    }

    /// Makes the tibial colliders `tibia` the reference in their pairs, and the femur the
    /// reference in pairs with the `patella` collider (if the patella has one).
    pub fn with_reference_surfaces(
        mut self,
        tibia: Vec<ColliderHandle>,
        patella: Option<ColliderHandle>,
    ) -> Self {
        self.reference = tibia;
        self.patella = patella;
        self
    }

    /// Friction coefficient at slip speed `v` (m/s).
    pub fn coefficient(&self, v: f64) -> f64 {
        self.blend.value(v.abs())
    }

    /// Which side of the pair is the reference: `Some(true)` for collider 1.
    fn reference_side(&self, c1: ColliderHandle, c2: ColliderHandle) -> Option<bool> {
        if self.reference.contains(&c1) {
            Some(true)
        } else if self.reference.contains(&c2) {
            Some(false)
        } else if self.patella == Some(c2) {
            Some(true)
        } else if self.patella == Some(c1) {
            Some(false)
        } else {
            None
        }
    }
}

impl PhysicsHooks for ContactHook {
    fn modify_solver_contacts(&self, ctx: &mut ContactModificationContext) {
        let (c1, c2, b1, b2, bodies, colliders) = (
            ctx.collider1,
            ctx.collider2,
            ctx.rigid_body1,
            ctx.rigid_body2,
            ctx.bodies,
            ctx.colliders,
        );
        let side = self.reference_side(c1, c2);
        let Some(m) = ctx.rigid_mut() else { return };
        if let Some(first_is_ref) = side {
            let (rc, sub) = if first_is_ref {
                (c1, m.manifold.subshape1)
            } else {
                (c2, m.manifold.subshape2)
            };
            let face = colliders.get(rc).and_then(|c| {
                let n = c.shape().as_trimesh()?.triangle(sub).normal()?;
                Some(c.position().rotation * n)
            });
            if let Some(n_ref) = face {
                // The manifold normal points out of collider 1.
                let n = if first_is_ref { n_ref } else { -n_ref };
                *m.normal = n;
                for sc in m.solver_contacts.iter_mut() {
                    sc.dist = (sc.anchor2 - sc.anchor1).dot(n);
                }
            }
        }
        let Some(sc) = m.solver_contacts.first() else {
            return;
        };
        let p = sc.anchor1; // world space inside the hook
        let v = |h: Option<RigidBodyHandle>| {
            h.and_then(|h| bodies.get(h))
                .map_or(Vector::ZERO, |b| b.velocity_at_point(p))
        };
        let dv = v(b1) - v(b2);
        let n = *m.normal;
        let slip = (dv - n * dv.dot(n)).length();
        *m.friction = self.coefficient(slip);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn static_below_and_dynamic_above_the_transition() {
        let f = ContactHook::new(0.003, 0.001, 1e-3);
        assert_eq!(f.coefficient(0.0), 0.003);
        assert_eq!(f.coefficient(1e-3), 0.003);
        assert!((f.coefficient(1.5e-3) - 0.002).abs() < 1e-12);
        assert_eq!(f.coefficient(0.1), 0.001);
    }
}
