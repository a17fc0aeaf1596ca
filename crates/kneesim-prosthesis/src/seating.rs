//! [`SeatedPose`]: the start pose of the squat — femur on tibia at the initial flexion with
//! both condyles touching, patella on the trochlea with the patellar tendon at its length, and
//! the hip above the ankle.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::shape::TriMesh;
use serde::{Deserialize, Serialize};

use crate::mesh_cast::{MeshCast, Touch};
use crate::mesh_distance::{Closest, MeshDistance};
use crate::numerics::{golden, refine, root, root_near};
use crate::parry_bridge::{to_point, to_trimesh};
use crate::{Compartment, ContactSurfaces, PatellaBalance, Prosthesis, ProsthesisError};

/// Settings of the seating search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SeatingSettings {
    /// Knee flexion of the start pose (degrees, at this boundary); the thesis starts at 20°.
    pub flexion_deg: f64,
    /// Gap left between touching surfaces (m): touching without penetration.
    pub contact_gap: f64,
    /// Antero-posterior search range of the femur on the tibia, ± (m).
    pub ap_range: f64,
    /// Varus–valgus search range, ± (degrees).
    pub roll_range_deg: f64,
    /// Search range of the patella along the trochlea, ± (degrees about the flexion axis).
    pub patella_range_deg: f64,
    /// Search range of the patella's equilibrium tilt about its dome apex, ± (degrees).
    pub patella_tilt_range_deg: f64,
}

impl Default for SeatingSettings {
    fn default() -> Self {
        Self {
            flexion_deg: 20.0,
            contact_gap: 1e-6,
            ap_range: 0.02,
            roll_range_deg: 4.0,
            patella_range_deg: 90.0,
            patella_tilt_range_deg: 80.0,
        }
    }
}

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

struct Shapes {
    femur: TriMesh,
    tibia: TriMesh,
    patella: TriMesh,
    femur_c: [TriMesh; 2],
    tibia_c: [TriMesh; 2],
}

fn rotation_about(point: Point3<f64>, axis: Vector3<f64>, angle: f64) -> Isometry3<f64> {
    let r = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
    Translation3::from(point.coords) * r * Translation3::from(-point.coords)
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

/// Bracket width at which the seating's roots are final (rad of rotation, or m): 1 nm at the
/// 0.45 m of a segment.
const ROOT_TOLERANCE: f64 = 2e-9;

/// How far the patella is backed off the femur before it is cast onto it (m).
const PATELLA_BACK_OFF_M: f64 = 0.03;

/// Bracket width at which the patella's equilibrium tilt is final (rad, 0.0001°).
const TILT_TOLERANCE: f64 = 2e-6;

/// The tilt in `[-range, range]` nearest 0 where the patella's moment vanishes with the
/// moment restoring (falling through zero as the tilt grows) and both the tendon and the
/// contact pushing/pulling the right way; `None` if there is none.
fn stable_balance(range: f64, balance: &dyn Fn(f64) -> Option<PatellaBalance>) -> Option<f64> {
    const STEPS: usize = 12;
    let mut moment = |tilt: f64| {
        balance(tilt)
            .filter(PatellaBalance::is_physical)
            .map_or(f64::NAN, |b| b.moment_arm)
    };
    let xs: Vec<f64> = (0..=STEPS)
        .map(|i| -range + 2.0 * range * i as f64 / STEPS as f64)
        .collect();
    let ms: Vec<f64> = xs.iter().map(|&x| moment(x)).collect();
    let mut best: Option<f64> = None;
    for i in 0..STEPS {
        let (m0, m1) = (ms[i], ms[i + 1]);
        if m0.is_finite() && m1.is_finite() && m0 >= 0.0 && m1 < 0.0 {
            let x = refine(xs[i], m0, xs[i + 1], m1, TILT_TOLERANCE, &mut moment);
            if best.is_none_or(|b| x.abs() < b.abs()) {
                best = Some(x);
            }
        }
    }
    best
}

/// The femur seated on the tibia (model frame of the tibia, before the leg is stood up).
struct FemurSeat {
    pose: Isometry3<f64>,
    ap_shift: f64,
    roll: f64,
    gaps: [f64; 2],
    contacts: [Point3<f64>; 2],
}

/// The patella seated on the femoral trochlea.
struct PatellaSeat {
    pose: Isometry3<f64>,
    gap: f64,
    tendon_length: f64,
    tilt: f64,
    balance: PatellaBalance,
}

impl Shapes {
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
        let sh = Shapes::new(p, surfaces)?;
        let femur = Self::seat_femur(p, &sh, s)?;
        let patella = Self::seat_patella(p, &sh, s, &femur.pose)?;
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

    /// Stage 1: the femur flexed about the knee centre, dropped onto the tibia at the AP shift
    /// of the lowest resting height, rolled in varus–valgus until both compartments touch.
    fn seat_femur(
        p: &Prosthesis,
        sh: &Shapes,
        s: &SeatingSettings,
    ) -> Result<FemurSeat, ProsthesisError> {
        let err = |m: String| ProsthesisError::Seating(format!("{}: {m}", p.name));
        let lm = &p.landmarks;
        let flexion = s.flexion_deg.to_radians();
        let knee = lm.femur.knee_centre();
        let flex = rotation_about(knee, Vector3::x(), -flexion);
        let lift = 0.03;
        let down = -Vector3::y();
        // Femur pose for an AP shift and a roll, lifted clear, before dropping.
        let raised = |dz: f64, roll: f64| {
            let contact = knee - Vector3::y() * 0.03;
            Translation3::new(0.0, lift, dz) * rotation_about(contact, Vector3::z(), roll) * flex
        };
        let femur_cast = MeshCast::new(&sh.femur, &sh.tibia, s.contact_gap);
        let drop = |pose: Isometry3<f64>| -> Option<Isometry3<f64>> {
            let t = femur_cast
                .touch(&pose, down, 0.2)
                .map(|t| t.distance)
                .filter(|&t| t > 0.0)?;
            Some(Translation3::from(down * t) * pose)
        };
        let height = |pose: &Isometry3<f64>| (pose * knee).y;
        let mut resting = |dz: f64| drop(raised(dz, 0.0)).map_or(f64::INFINITY, |q| height(&q));
        let dz = golden(-s.ap_range, s.ap_range, 28, &mut resting);
        if !resting(dz).is_finite() {
            return Err(err(
                "the femur does not land on the tibia when dropped: check the frame".into(),
            ));
        }
        let compartments = [0, 1].map(|c| MeshDistance::new(&sh.femur_c[c], &sh.tibia_c[c]));
        let gaps = |pose: &Isometry3<f64>| [0, 1].map(|c| compartments[c].distance(pose));
        let mut roll_residual = |roll: f64| {
            drop(raised(dz, roll)).map_or(f64::NAN, |q| {
                let g = gaps(&q);
                g[0] - g[1]
            })
        };
        let roll_range = s.roll_range_deg.to_radians();
        let roll = if roll_residual(0.0).abs() <= 10.0 * s.contact_gap {
            0.0
        } else {
            root(
                -roll_range,
                roll_range,
                16,
                ROOT_TOLERANCE,
                &mut roll_residual,
            )
            .ok_or_else(|| {
                err(format!(
                    "no varus–valgus roll within ±{}° lets both condyles touch",
                    s.roll_range_deg
                ))
            })?
        };
        let femur = drop(raised(dz, roll))
            .ok_or_else(|| err("femur lost the tibia after rolling".into()))?;
        let compartment_gaps = gaps(&femur);
        let mut contacts = [Point3::origin(); 2];
        for (c, contact) in contacts.iter_mut().enumerate() {
            *contact = closest_midpoint(&compartments[c], &femur, 1e-3).ok_or_else(|| {
                err(format!(
                    "the {} compartment does not touch",
                    Compartment::BOTH[c].name()
                ))
            })?;
        }

        Ok(FemurSeat {
            pose: femur,
            ap_shift: dz,
            roll,
            gaps: compartment_gaps,
            contacts,
        })
    }

    /// Stage 2: the patella carried with the femur, rotated along the trochlea about the
    /// flexion axis and tilted about its dome apex, cast onto the femur; for each tilt the
    /// tendon length fixes the rotation, and the tilt is the one where quadriceps, tendon and
    /// contact balance.
    fn seat_patella(
        p: &Prosthesis,
        sh: &Shapes,
        s: &SeatingSettings,
        femur: &Isometry3<f64>,
    ) -> Result<PatellaSeat, ProsthesisError> {
        let err = |m: String| ProsthesisError::Seating(format!("{}: {m}", p.name));
        let lm = &p.landmarks;
        let femur = *femur;
        let knee = lm.femur.knee_centre();
        // Patella: carried with the femur, rotated about the femoral flexion axis, tilted about
        // its dome apex, cast onto the femur; for each tilt the tendon fixes the rotation, and
        // the tilt is the one where quadriceps, tendon and contact force balance.
        let knee_w = femur * knee;
        let length = p.anthropometry.patellar_tendon_length;
        let cast = PatellaCast {
            p,
            mesh: MeshCast::new(&sh.patella, &sh.femur, s.contact_gap),
            femur,
            knee_w,
        };
        let place = |beta: f64, tilt: f64| cast.place(beta, tilt);
        let tendon =
            |q: &Isometry3<f64>| (q * lm.patella.tendon_attachment - lm.tibia.tuberosity).norm();
        let range = s.patella_range_deg.to_radians();
        let residual =
            |beta: f64, tilt: f64| place(beta, tilt).map_or(f64::NAN, |(q, _)| tendon(&q) - length);
        let untilted_beta = root(-range, range, 18, ROOT_TOLERANCE, &mut |beta| {
            residual(beta, 0.0)
        });
        // A small change of tilt moves the tendon attachment by millimetres: the root is
        // searched near the last one found.
        let last_beta = std::cell::Cell::new(untilted_beta);
        let on_tendon = |tilt: f64| -> Option<(Isometry3<f64>, Touch)> {
            let beta = root_near(
                last_beta.get()?,
                (2f64.to_radians(), ROOT_TOLERANCE),
                -range,
                range,
                &mut |beta| residual(beta, tilt),
            )?;
            last_beta.set(Some(beta));
            place(beta, tilt)
        };
        let balance = |tilt: f64| {
            on_tendon(tilt).map(|(q, touch)| {
                // The quadriceps pulls towards where its path leaves the femur.
                PatellaBalance::of(
                    q * lm.patella.quadriceps_attachment,
                    femur * lm.quadriceps_path(&femur, &q).departure,
                    q * lm.patella.tendon_attachment,
                    lm.tibia.tuberosity,
                    touch.point,
                    touch.normal,
                )
            })
        };
        let untilted = balance(0.0).ok_or_else(|| {
            err(format!(
                "the patellar tendon cannot reach its length {:.1} mm with the patella on the trochlea: set [segments] patellar_tendon_length_m or the tibial tuberosity landmark",
                length * 1e3
            ))
        })?;
        let tilt_range = s.patella_tilt_range_deg.to_radians();
        let patella_tilt = stable_balance(tilt_range, &balance).unwrap_or(0.0);
        let (patella, _) =
            on_tendon(patella_tilt).ok_or_else(|| err("patella lost the trochlea".into()))?;
        let patella_balance = balance(patella_tilt).unwrap_or(untilted);
        let tendon_length = tendon(&patella);
        let patella_gap =
            MeshDistance::new(&sh.patella, &sh.femur).distance(&(femur.inverse() * patella));
        Ok(PatellaSeat {
            pose: patella,
            gap: patella_gap,
            tendon_length,
            tilt: patella_tilt,
            balance: patella_balance,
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

/// The patella of stage 2 placed on the femur: carried with it, rotated about the femoral
/// flexion axis through the knee centre by `beta`, tilted about its dome apex by `tilt`, and
/// cast onto the femur towards the knee centre.
struct PatellaCast<'a> {
    p: &'a Prosthesis,
    mesh: MeshCast<'a>,
    femur: Isometry3<f64>,
    knee_w: Point3<f64>,
}

impl PatellaCast<'_> {
    /// The patella's pose touching the femur and the touch (world), if it touches.
    fn place(&self, beta: f64, tilt: f64) -> Option<(Isometry3<f64>, Touch)> {
        let lm = &self.p.landmarks;
        let (femur, knee_w) = (self.femur, self.knee_w);
        let carried = rotation_about(knee_w, Vector3::x(), beta) * femur;
        let pose = rotation_about(carried * lm.patella.dome_apex, Vector3::x(), tilt) * carried;
        let apex = pose * lm.patella.dome_apex;
        let dir_w = (knee_w - apex).try_normalize(1e-12)?;
        // Backed off far enough to clear the femur whatever the tilt (the dome's rim moves
        // by at most its radius).
        let back_w = Translation3::from(-dir_w * PATELLA_BACK_OFF_M) * pose;
        let dir_f = femur.inverse_transform_vector(&dir_w);
        // `cast_touch` holds `fixed` at identity, so the patella is cast in the femur's frame.
        let touch = self
            .mesh
            .touch(&(femur.inverse() * back_w), dir_f, 2.0 * PATELLA_BACK_OFF_M)
            .filter(|t| t.distance > 0.0)?;
        let touch_w = Touch {
            point: femur * touch.point,
            normal: femur * touch.normal,
            ..touch
        };
        Some((Translation3::from(dir_w * touch.distance) * back_w, touch_w))
    }
}
