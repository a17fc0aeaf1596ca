//! [`SeatedPose`]: the start pose of the squat — femur on tibia at the initial flexion with
//! both condyles touching, patella on the trochlea with the patellar tendon at its length, and
//! the hip above the ankle. The stages: [`FemurSeat`](crate::femur_seat::FemurSeat),
//! [`PatellaSeat`](crate::patella_seat::PatellaSeat), then the leg stood up.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::shape::TriMesh;
use serde::{Deserialize, Serialize};

use crate::femur_seat::FemurSeat;
use crate::parry_bridge::to_trimesh;
use crate::patella_seat::PatellaSeat;
use crate::{
    Compartment, ContactSurfaces, PatellaBalance, Prosthesis, ProsthesisError, SeatingSettings,
};

/// Poses mapping each body's model-frame coordinates to the world frame (x medio-lateral,
/// y vertical up, z anterior; the world origin is the model origin, so the ankle stays where
/// the model puts it), plus what the seating measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SeatedPose {
    /// Knee flexion (rad): rotation of the femur relative to the tibia about x.
    pub flexion: f64,
    /// Femur pose.
    pub femur: Isometry3<f64>,
    /// Tibia pose.
    pub tibia: Isometry3<f64>,
    /// Patella pose.
    pub patella: Isometry3<f64>,
    /// Femur–tibia distance per compartment, medial then lateral (m).
    pub compartment_gaps: [f64; 2],
    /// Where the femur touches each compartment, medial then lateral (world, m).
    pub compartment_contacts: [Point3<f64>; 2],
    /// Femur–patella distance (m).
    pub patella_gap: f64,
    /// Patellar tendon length at this pose (m).
    pub tendon_length: f64,
    /// Rotation of the patella about the medio-lateral axis through its dome apex (rad) that
    /// puts it in equilibrium under the quadriceps, the tendon and the patellofemoral contact;
    /// 0 if no stable equilibrium was found within [`SeatingSettings::patella_tilt_range_deg`].
    pub patella_tilt: f64,
    /// The patella's sagittal statics at this pose (per unit quadriceps force).
    pub patella_balance: PatellaBalance,
    /// Forward tilt of the tibia from vertical (rad), putting the hip above the ankle.
    pub tibia_tilt: f64,
    /// Antero-posterior shift of the femur on the tibia found by the search (m).
    pub femur_ap_shift: f64,
    /// Varus–valgus roll of the femur found by the search (rad).
    pub femur_roll: f64,
}

/// The collision meshes of the seating search: the femoral, tibial and patellar articular
/// surfaces, and the femoral and tibial ones per compartment (medial, lateral).
pub(crate) struct SeatingShapes {
    /// All femoral surfaces.
    pub femur: TriMesh,
    /// All tibial surfaces.
    pub tibia: TriMesh,
    /// The patellar dome.
    pub patella: TriMesh,
    /// Femoral medial and lateral compartments.
    pub femur_c: [TriMesh; 2],
    /// Tibial medial and lateral compartments.
    pub tibia_c: [TriMesh; 2],
}

/// The rotation by `angle` (rad) about `axis` through `point`.
pub(crate) fn rotation_about(point: Point3<f64>, axis: Vector3<f64>, angle: f64) -> Isometry3<f64> {
    let r = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
    Translation3::from(point.coords) * r * Translation3::from(-point.coords)
}

/// Bracket width at which the seating's roots are final (rad of rotation, or m): 1 nm at the
/// 0.45 m of a segment.
pub(crate) const ROOT_TOLERANCE: f64 = 2e-9;

impl SeatingShapes {
    /// Checks the surfaces and builds their collision meshes.
    fn new(p: &Prosthesis, surfaces: &ContactSurfaces) -> Result<Self, ProsthesisError> {
        let err = |m: String| ProsthesisError::Seating(format!("{}: {m}", p.name));
        for (name, m) in [
            ("medial femoral", &surfaces.femur_medial),
            ("lateral femoral", &surfaces.femur_lateral),
            ("medial tibial", &surfaces.tibia_medial),
            ("lateral tibial", &surfaces.tibia_lateral),
            ("patellar", &surfaces.patella),
        ] {
            if m.is_empty() {
                return Err(err(format!(
                    "the {name} articular surface is empty: check the frame and the side"
                )));
            }
        }
        Ok(Self {
            femur: to_trimesh(&surfaces.femur_all())?,
            tibia: to_trimesh(&surfaces.tibia_all())?,
            patella: to_trimesh(&surfaces.patella)?,
            femur_c: [
                to_trimesh(&surfaces.femur_medial)?,
                to_trimesh(&surfaces.femur_lateral)?,
            ],
            tibia_c: [
                to_trimesh(&surfaces.tibia_medial)?,
                to_trimesh(&surfaces.tibia_lateral)?,
            ],
        })
    }
}

impl SeatedPose {
    /// Seats the prosthesis: the femur is flexed by `flexion_deg` about the flexion axis
    /// through the knee centre, dropped vertically onto the tibia (shape casts, leaving
    /// `contact_gap`), moved antero-posteriorly to the lowest resting height (the equilibrium
    /// under a vertical load) and rolled in varus–valgus until both compartments touch; the
    /// patella is rotated along the trochlea about the flexion axis and cast onto the femur
    /// until the patellar tendon has its length; finally the whole leg is rotated about the
    /// ankle so the hip is vertically above it.
    pub fn seat(
        p: &Prosthesis,
        surfaces: &ContactSurfaces,
        s: &SeatingSettings,
    ) -> Result<Self, ProsthesisError> {
        if !(s.flexion_deg.is_finite() && (0.0..=160.0).contains(&s.flexion_deg)) {
            return Err(ProsthesisError::Parameter {
                path: p.source.clone(),
                name: "seating.flexion_deg",
                value: s.flexion_deg,
                reason: "initial flexion must be within 0°–160°".into(),
            });
        }
        let sh = SeatingShapes::new(p, surfaces)?;
        let femur = FemurSeat::find(p, &sh, s)?;
        let patella = PatellaSeat::find(p, &sh, s, &femur.pose)?;
        let (g, tilt) = Self::stand_leg(p, &femur.pose);
        Ok(Self {
            flexion: s.flexion_deg.to_radians(),
            femur: g * femur.pose,
            tibia: g,
            patella: g * patella.pose,
            compartment_gaps: femur.gaps,
            compartment_contacts: femur.contacts.map(|p| g * p),
            patella_gap: patella.gap,
            tendon_length: patella.tendon_length,
            patella_tilt: patella.tilt,
            patella_balance: patella.balance,
            tibia_tilt: tilt,
            femur_ap_shift: femur.ap_shift,
            femur_roll: femur.roll,
        })
    }

    /// Stage 3: the rotation of the whole leg about the ankle (about x) that puts the hip
    /// vertically above it, and its angle (rad).
    fn stand_leg(p: &Prosthesis, femur: &Isometry3<f64>) -> (Isometry3<f64>, f64) {
        let lm = &p.landmarks;
        // Whole leg about the ankle so the hip is vertically above it.
        let ankle = lm.tibia.ankle;
        let hip = *femur * lm.femur.hip;
        let v = hip - ankle;
        let tilt = (-v.z).atan2(v.y);
        let g = rotation_about(ankle, Vector3::x(), tilt);
        (g, tilt)
    }

    /// Femur–tibia gap of one compartment (m).
    pub fn gap(&self, c: Compartment) -> f64 {
        self.compartment_gaps[c as usize]
    }
}
