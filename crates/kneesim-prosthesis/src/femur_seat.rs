//! [`FemurSeat`]: stage 1 of the seating — the femur flexed, dropped onto the tibia at the
//! antero-posterior shift of the lowest resting height and rolled until both condyles touch.

use nalgebra::{Isometry3, Point3, Translation3, Vector3};

use crate::mesh_cast::MeshCast;
use crate::mesh_distance::{Closest, MeshDistance};
use crate::numerics::{golden, root};
use crate::parry_bridge::to_point;
use crate::seating::{ROOT_TOLERANCE, SeatingShapes, rotation_about};
use crate::{Compartment, Prosthesis, ProsthesisError, SeatingSettings};

/// How far the flexed femur is raised above the tibia before it is dropped onto it (m): clear
/// of the insert at any antero-posterior shift and roll in the search ranges.
const FEMUR_LIFT_M: f64 = 0.03;

/// Depth of the varus–valgus roll's pivot below the knee centre (m): about where the condyles
/// meet the insert, so a roll barely lifts them.
const ROLL_PIVOT_DEPTH_M: f64 = 0.03;

/// Longest drop of the raised femur onto the tibia (m).
const FEMUR_DROP_MAX_M: f64 = 0.2;

/// Golden-section iterations of the antero-posterior search: the bracket shrinks by
/// 0.618²⁰ ≈ 6.6·10⁻⁵, to 2.6 µm of the default ±20 mm; the resting height there is within
/// (1.3 µm)²/2R ≈ 10⁻¹¹ m of the lowest on a 0.1 m relative radius. (28 iterations, to 0.06
/// µm, until session 13: 8 more drops of the femur.)
const AP_SEARCH_ITERATIONS: usize = 20;

/// Equal intervals of the roll range scanned for the sign change of the compartments' gap
/// difference (0.5° each over the default ±4°).
const ROLL_SCAN_STEPS: usize = 16;

/// Gap difference (in contact gaps) below which the femur is left unrolled: both condyles
/// already touch.
const UNROLLED_GAP_DIFFERENCE: f64 = 10.0;

/// Distance within which each compartment's contact point is looked for (m).
const CONTACT_SEARCH_M: f64 = 1e-3;

/// The femur seated on the tibia (model frame of the tibia, before the leg is stood up).
pub(crate) struct FemurSeat {
    /// Femur pose.
    pub pose: Isometry3<f64>,
    /// Antero-posterior shift found (m).
    pub ap_shift: f64,
    /// Varus–valgus roll found (rad).
    pub roll: f64,
    /// Femur–tibia distance, medial then lateral (m).
    pub gaps: [f64; 2],
    /// Where the femur touches each compartment, medial then lateral (m).
    pub contacts: [Point3<f64>; 2],
}

/// The femur flexed about the knee centre, raised, shifted and rolled, and dropped
/// vertically onto the tibia by a shape cast.
struct FemurDrop<'a> {
    cast: MeshCast<'a>,
    /// Knee centre (model frame).
    knee: Point3<f64>,
    /// The flexion about the knee centre.
    flex: Isometry3<f64>,
}

impl FemurDrop<'_> {
    /// Femur pose for an AP shift `dz` (m) and a roll (rad), lifted clear, before dropping.
    fn raised(&self, dz: f64, roll: f64) -> Isometry3<f64> {
        let contact = self.knee - Vector3::y() * ROLL_PIVOT_DEPTH_M;
        Translation3::new(0.0, FEMUR_LIFT_M, dz)
            * rotation_about(contact, Vector3::z(), roll)
            * self.flex
    }

    /// The femur at shift `dz` and `roll` dropped until it touches the tibia (leaving the
    /// contact gap); `None` if it does not land.
    fn dropped(&self, dz: f64, roll: f64) -> Option<Isometry3<f64>> {
        let down = -Vector3::y();
        let pose = self.raised(dz, roll);
        let t = self
            .cast
            .touch(&pose, down, FEMUR_DROP_MAX_M)
            .map(|t| t.distance)
            .filter(|&t| t > 0.0)?;
        Some(Translation3::from(down * t) * pose)
    }

    /// Height of the knee centre (m) resting on the tibia at shift `dz`, unrolled; infinite
    /// if the femur does not land.
    fn resting_height(&self, dz: f64) -> f64 {
        self.dropped(dz, 0.0)
            .map_or(f64::INFINITY, |q| (q * self.knee).y)
    }
}

/// The distances of the femoral to the tibial surface of each compartment.
struct CondyleGaps<'a> {
    compartments: [MeshDistance<'a>; 2],
}

impl CondyleGaps<'_> {
    /// Femur–tibia distance, medial then lateral (m), with the femur at `pose`.
    fn gaps(&self, pose: &Isometry3<f64>) -> [f64; 2] {
        [0, 1].map(|c| self.compartments[c].distance(pose))
    }

    /// Medial less lateral gap (m) of the femur dropped at `dz` and `roll`; NaN if it does not
    /// land.
    fn roll_residual(&self, drop: &FemurDrop<'_>, dz: f64, roll: f64) -> f64 {
        drop.dropped(dz, roll).map_or(f64::NAN, |q| {
            let g = self.gaps(&q);
            g[0] - g[1]
        })
    }
}

/// Midpoint of the closest points of the moving mesh of `meshes` (at `pose`) and its fixed
/// mesh (at identity), if within `max`.
///
/// Where parry's closest-points query reports an intersection, the contact query gives the
/// points instead: on nearly parallel triangle pairs a micrometre apart (conforming open
/// surfaces of real implants) GJK can misreport touching as intersecting, while the contact
/// query (measured on the CAMS insert: 1.000 µm at the seated pose) does not.
fn closest_midpoint(meshes: &MeshDistance, pose: &Isometry3<f64>, max: f64) -> Option<Point3<f64>> {
    match meshes.closest_points(pose, max) {
        Closest::Within(p1, p2) => Some(nalgebra::center(&p1, &p2)),
        Closest::Intersecting => match meshes.contact(pose, max) {
            Some(c) if c.dist > -max => {
                Some(nalgebra::center(&to_point(c.point1), &to_point(c.point2)))
            }
            _ => None,
        },
        Closest::Beyond => None,
    }
}

impl FemurSeat {
    /// Stage 1: the femur flexed about the knee centre, dropped onto the tibia at the AP shift
    /// of the lowest resting height, rolled in varus–valgus until both compartments touch.
    pub(crate) fn find(
        p: &Prosthesis,
        sh: &SeatingShapes,
        s: &SeatingSettings,
    ) -> Result<Self, ProsthesisError> {
        let err = |m: String| ProsthesisError::Seating(format!("{}: {m}", p.name));
        let knee = p.landmarks.femur.knee_centre();
        let drop = FemurDrop {
            cast: MeshCast::new(&sh.femur, &sh.tibia, s.contact_gap),
            knee,
            flex: rotation_about(knee, Vector3::x(), -s.flexion_deg.to_radians()),
        };
        let dz = golden(-s.ap_range, s.ap_range, AP_SEARCH_ITERATIONS, &mut |dz| {
            drop.resting_height(dz)
        });
        if !drop.resting_height(dz).is_finite() {
            return Err(err(
                "the femur does not land on the tibia when dropped: check the frame".into(),
            ));
        }
        let condyles = CondyleGaps {
            compartments: [0, 1].map(|c| MeshDistance::new(&sh.femur_c[c], &sh.tibia_c[c])),
        };
        let roll = Self::roll(&drop, &condyles, dz, s).ok_or_else(|| {
            err(format!(
                "no varus–valgus roll within ±{}° lets both condyles touch",
                s.roll_range_deg
            ))
        })?;
        let femur = drop
            .dropped(dz, roll)
            .ok_or_else(|| err("femur lost the tibia after rolling".into()))?;
        let gaps = condyles.gaps(&femur);
        let mut contacts = [Point3::origin(); 2];
        for (c, contact) in contacts.iter_mut().enumerate() {
            *contact = closest_midpoint(&condyles.compartments[c], &femur, CONTACT_SEARCH_M)
                .ok_or_else(|| {
                    err(format!(
                        "the {} compartment does not touch",
                        Compartment::BOTH[c].name()
                    ))
                })?;
        }
        Ok(Self {
            pose: femur,
            ap_shift: dz,
            roll,
            gaps,
            contacts,
        })
    }

    /// The varus–valgus roll (rad) at which both compartments touch: 0 if they already do,
    /// else the root of the gap difference within the roll range; `None` if there is none.
    fn roll(
        drop: &FemurDrop<'_>,
        condyles: &CondyleGaps<'_>,
        dz: f64,
        s: &SeatingSettings,
    ) -> Option<f64> {
        let mut residual = |roll: f64| condyles.roll_residual(drop, dz, roll);
        if residual(0.0).abs() <= UNROLLED_GAP_DIFFERENCE * s.contact_gap {
            return Some(0.0);
        }
        let roll_range = s.roll_range_deg.to_radians();
        root(
            -roll_range,
            roll_range,
            ROLL_SCAN_STEPS,
            ROOT_TOLERANCE,
            &mut residual,
        )
    }
}
