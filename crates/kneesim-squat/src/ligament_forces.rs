//! [`LigamentForces`]: the ligaments of the squat and how their tensions enter the rapier
//! bodies.

use kneesim_prosthesis::parry_bridge::{to_glam_point, to_glam_vector};
use kneesim_prosthesis::{Landmarks, SeatedPose};
use kneesim_trajectory::ForceElementState;
use rapier3d_f64::prelude::*;

use crate::SquatSettings;
use crate::ligament::Ligament;

/// The ligaments between femur and tibia, applied as explicit forces every step (today the
/// medial and lateral collaterals when `settings.ligaments`), and their states of the last
/// step.
#[derive(Debug, Clone, Default)]
pub(crate) struct LigamentForces {
    ligaments: Vec<Ligament>,
    /// States of the last [`apply`](Self::apply), in the order of `ligaments`.
    states: Vec<ForceElementState>,
}

impl LigamentForces {
    /// The collateral ligaments if `settings.ligaments` (MCL then LCL: epicondyle to tibial
    /// insertion, stiffness `mcl_stiffness_n_per_mm` / `lcl_stiffness_n_per_mm`, damping
    /// `tendon_damping_ns_per_mm`, slack at the seated length); none otherwise.
    pub(crate) fn collaterals(
        landmarks: &Landmarks,
        seated: &SeatedPose,
        settings: &SquatSettings,
    ) -> Self {
        if !settings.ligaments {
            return Self::default();
        }
        let c = settings.tendon_damping_ns_per_mm * 1e3;
        let (femur, tibia) = (&landmarks.femur, &landmarks.tibia);
        let ligament = |attachments, k_n_per_mm: f64| {
            Ligament::slack_at(seated, attachments, k_n_per_mm * 1e3, c)
        };
        Self {
            ligaments: vec![
                ligament(
                    (femur.medial_epicondyle, tibia.mcl_insertion),
                    settings.mcl_stiffness_n_per_mm,
                ),
                ligament(
                    (femur.lateral_epicondyle, tibia.lcl_insertion),
                    settings.lcl_stiffness_n_per_mm,
                ),
            ],
            states: Vec::new(),
        }
    }

    /// Applies the ligaments' tensions (Blankevoort 1991) to `femur` and `tibia` along each
    /// ligament's line at the current state, and keeps the states.
    pub(crate) fn apply(
        &mut self,
        world: &mut PhysicsWorld,
        (femur, tibia): (RigidBodyHandle, RigidBodyHandle),
    ) {
        let states: Vec<_> = self
            .ligaments
            .iter()
            .map(|l| l.state(world, (femur, tibia)))
            .collect();
        self.states.clear();
        for st in states {
            let dir = (st.to - st.from) / st.length_m.max(f64::MIN_POSITIVE); // femur → tibia
            if let Some(f) = world.bodies.get_mut(femur) {
                f.add_force_at_point(
                    to_glam_vector(&(dir * st.force_n)),
                    to_glam_point(&st.from),
                    true,
                );
            }
            if let Some(t) = world.bodies.get_mut(tibia) {
                t.add_force_at_point(
                    to_glam_vector(&(-dir * st.force_n)),
                    to_glam_point(&st.to),
                    true,
                );
            }
            self.states.push(st);
        }
    }

    /// The ligaments' states of the last step (empty without ligaments).
    pub(crate) fn states(&self) -> &[ForceElementState] {
        &self.states
    }
}
