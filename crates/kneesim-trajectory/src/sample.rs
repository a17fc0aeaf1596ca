//! [`Sample`]: everything recorded at one instant of the squat.

use kneesim_anatomy::Compartment;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::{BodyState, ContactSet, ForceElementState};

/// The state of the squat at one instant; world frame, SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Simulated time (s).
    #[serde(alias = "time")]
    pub time_s: f64,
    /// Femur state.
    pub femur: BodyState,
    /// Tibia state.
    pub tibia: BodyState,
    /// Patella state.
    pub patella: BodyState,
    /// Femur–tibia contact in the medial compartment.
    pub medial: ContactSet,
    /// Femur–tibia contact in the lateral compartment.
    pub lateral: ContactSet,
    /// Femoral cam on tibial post (posterior-stabilised designs).
    pub cam_post: ContactSet,
    /// Femur–patella contact.
    pub patellofemoral: ContactSet,
    /// Quadriceps spring.
    pub quadriceps: ForceElementState,
    /// Patellar tendon.
    pub patellar_tendon: ForceElementState,
    /// Medial collateral ligament, when modelled.
    pub mcl: Option<ForceElementState>,
    /// Lateral collateral ligament, when modelled.
    pub lcl: Option<ForceElementState>,
    /// The ligament bundles (`[squat] ligaments = "full"`), in the order of
    /// [`Trajectory::ligament_bundles`](crate::Trajectory::ligament_bundles): `from` the
    /// first path point and `to` the last (world, m), the path's length (m), lengthening
    /// speed (m/s), slack length (m) and tension (N), at the start of the step (the state
    /// whose tension the step applied: the previous sample's poses). Strain is
    /// `length/rest_length − 1`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub ligaments: Vec<ForceElementState>,
    /// Applied body-weight load at the hip (N, world).
    pub applied_load: Vector3<f64>,
    /// Force of the hip line constraint on the femur (N, world).
    pub hip_reaction: Vector3<f64>,
    /// Force of the ankle joint on the tibia (N, world).
    pub ankle_reaction: Vector3<f64>,
}

/// The largest force a recorded sample may carry, in body weights: far above any squat (peak
/// tibiofemoral forces are 3–9 BW) and far below where sums and ratios overflow.
pub const MAX_SAMPLE_FORCE_BW: f64 = 1e3;

/// The deepest penetration a recorded contact point may report (m).
const MAX_PENETRATION_M: f64 = 0.1;

impl Sample {
    /// Checks that the forces the post-processor sums are physical: every force finite and
    /// within [`MAX_SAMPLE_FORCE_BW`] × `body_weight_n` (N), contact normal forces not
    /// negative (a contact only pushes), penetrations finite and below 0.1 m.
    ///
    /// # Errors
    /// The first bad value, with its place in the sample.
    pub fn check_forces(&self, body_weight_n: f64) -> Result<(), String> {
        let limit = MAX_SAMPLE_FORCE_BW * body_weight_n;
        let within = |what: &str, v: f64| {
            if v.is_finite() && v.abs() <= limit {
                Ok(())
            } else {
                Err(format!(
                    "{what} = {v:e} N, beyond {MAX_SAMPLE_FORCE_BW} body weights ({limit:e} N)"
                ))
            }
        };
        let vector = |what: &str, v: &Vector3<f64>| v.iter().try_for_each(|c| within(what, *c));
        let sets = [
            ("medial", &self.medial),
            ("lateral", &self.lateral),
            ("cam_post", &self.cam_post),
            ("patellofemoral", &self.patellofemoral),
        ];
        for (name, set) in sets {
            for p in &set.points {
                within(&format!("{name} normal_force_n"), p.normal_force_n)?;
                if p.normal_force_n < 0.0 {
                    return Err(format!(
                        "{name} normal_force_n = {} N is negative: a contact only pushes",
                        p.normal_force_n
                    ));
                }
                vector(&format!("{name} friction_force_n"), &p.friction_force_n)?;
                if !(p.penetration_m.is_finite() && p.penetration_m.abs() <= MAX_PENETRATION_M) {
                    return Err(format!(
                        "{name} penetration_m = {} m (at most {MAX_PENETRATION_M} m)",
                        p.penetration_m
                    ));
                }
            }
        }
        let elements = [
            Some(("quadriceps", &self.quadriceps)),
            Some(("patellar_tendon", &self.patellar_tendon)),
            self.mcl.as_ref().map(|m| ("mcl", m)),
            self.lcl.as_ref().map(|l| ("lcl", l)),
        ];
        for (name, e) in elements.into_iter().flatten() {
            within(&format!("{name} force_n"), e.force_n)?;
        }
        for (i, l) in self.ligaments.iter().enumerate() {
            within(&format!("ligament bundle {i} force_n"), l.force_n)?;
        }
        vector("applied_load", &self.applied_load)?;
        vector("hip_reaction", &self.hip_reaction)?;
        vector("ankle_reaction", &self.ankle_reaction)
    }

    /// The femur–tibia contact of a compartment.
    pub fn compartment(&self, c: Compartment) -> &ContactSet {
        match c {
            Compartment::Medial => &self.medial,
            Compartment::Lateral => &self.lateral,
        }
    }

    /// Total femur–tibia force on the femur (both compartments and cam–post; N, world).
    pub fn tibiofemoral_force(&self) -> Vector3<f64> {
        self.medial.total_force() + self.lateral.total_force() + self.cam_post.total_force()
    }

    /// Largest femur–tibia or femur–patella penetration (m).
    pub fn max_penetration(&self) -> f64 {
        [
            &self.medial,
            &self.lateral,
            &self.cam_post,
            &self.patellofemoral,
        ]
        .iter()
        .map(|c| c.max_penetration())
        .fold(0.0, f64::max)
    }

    /// Kinetic energy of the three bodies (J), given their masses (kg) and body-frame
    /// principal inertias (kg·m², model axes).
    pub fn kinetic_energy(&self, masses: [f64; 3], inertias: [Vector3<f64>; 3]) -> f64 {
        [&self.femur, &self.tibia, &self.patella]
            .iter()
            .zip(masses.iter().zip(inertias.iter()))
            .map(|(b, (m, i))| {
                let w = b.pose.rotation.inverse() * b.angvel;
                0.5 * m * b.linvel.norm_squared()
                    + 0.5 * (i.x * w.x * w.x + i.y * w.y * w.y + i.z * w.z * w.z)
            })
            .sum()
    }
}
