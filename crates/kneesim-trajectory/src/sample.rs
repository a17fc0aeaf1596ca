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

impl Sample {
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
