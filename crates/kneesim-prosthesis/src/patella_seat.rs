//! [`PatellaSeat`]: stage 2 of the seating — the patella on the femoral trochlea with the
//! patellar tendon at its length, at the tilt where quadriceps, tendon and contact balance.

use std::cell::Cell;

use nalgebra::{Isometry3, Point3, Translation3, Vector3};

use crate::mesh_cast::{MeshCast, Touch};
use crate::mesh_distance::MeshDistance;
use crate::numerics::{refine, root, root_by_secant};
use crate::seating::{ROOT_TOLERANCE, SeatingShapes, rotation_about};
use crate::{Landmarks, PatellaBalance, Prosthesis, ProsthesisError, SeatingSettings};

/// How far the patella is backed off the femur before it is cast onto it (m); the cast
/// reaches twice as far.
const PATELLA_BACK_OFF_M: f64 = 0.03;

/// Bracket width at which the patella's equilibrium tilt is final (rad, 0.001°: 0.2 µm at
/// the dome's 10 mm, against the tenths of a millimetre the contact then presses in; was
/// 0.0001° until session 13).
const TILT_TOLERANCE: f64 = 2e-5;

/// Bracket width at which the rotation along the trochlea that gives the tendon its length is
/// final (rad: 4 nm at the patella's 40 mm from the knee centre). Each tilt the balance tries
/// solves it again, so it sets most of the seating's cost; the other seating roots keep
/// [`ROOT_TOLERANCE`].
const TENDON_TOLERANCE: f64 = 1e-7;

/// Equal intervals of the tilt range sampled for a restoring zero of the patella's moment.
const TILT_SCAN_STEPS: usize = 12;

/// Equal intervals of the range along the trochlea scanned for the untilted patella's tendon
/// length (10° each over the default ±90°).
const TROCHLEA_SCAN_TILT_SCAN_STEPS: usize = 18;

/// Step (degrees) of the search for the tendon's length near the last rotation found, once the
/// patella is tilted.
const TROCHLEA_NEAR_STEP_DEG: f64 = 2.0;

/// The patella seated on the femoral trochlea.
pub(crate) struct PatellaSeat {
    /// Patella pose.
    pub pose: Isometry3<f64>,
    /// Femur–patella distance (m).
    pub gap: f64,
    /// Patellar tendon length at this pose (m).
    pub tendon_length: f64,
    /// Equilibrium tilt about the dome apex (rad), 0 if none was found.
    pub tilt: f64,
    /// The patella's sagittal statics at this pose.
    pub balance: PatellaBalance,
}

/// The tilt in `[-range, range]` nearest 0 where the patella's moment vanishes with the
/// moment restoring (falling through zero as the tilt grows) and both the tendon and the
/// contact pushing/pulling the right way; `None` if there is none.
///
/// The range is cut into [`TILT_SCAN_STEPS`] equal intervals with 0 on a node, scanned from 0
/// outwards a pair at a time (the interval on the negative side first): a restoring zero in
/// the `k`-th pair lies within `k + 1` intervals of 0 and every later one beyond, so the scan
/// stops at the first pair that holds one, and the answer is the whole scan's. (Session 13:
/// the whole range was scanned first, 13 balances of the patella where 3 usually settle it.)
fn stable_balance(range: f64, balance: &dyn Fn(f64) -> Option<PatellaBalance>) -> Option<f64> {
    const HALF: usize = TILT_SCAN_STEPS / 2;
    const { assert!(TILT_SCAN_STEPS % 2 == 0, "0 must be a node of the scan") };
    let mut moment = |tilt: f64| {
        balance(tilt)
            .filter(PatellaBalance::is_physical)
            .map_or(f64::NAN, |b| b.moment_arm)
    };
    let width = 2.0 * range / TILT_SCAN_STEPS as f64;
    let node = |i: isize| i as f64 * width;
    let m0 = moment(0.0);
    // The moments at the pair's inner nodes: −k and +k intervals from 0.
    let (mut inner_negative, mut inner_positive) = (m0, m0);
    for k in 0..HALF as isize {
        let (outer_negative, outer_positive) = (moment(node(-k - 1)), moment(node(k + 1)));
        let restoring =
            |m0: f64, m1: f64| m0.is_finite() && m1.is_finite() && m0 >= 0.0 && m1 < 0.0;
        let mut best: Option<f64> = None;
        // Ascending tilt within each interval: [−k−1, −k], then [k, k+1].
        for (x0, f0, x1, f1) in [
            (node(-k - 1), outer_negative, node(-k), inner_negative),
            (node(k), inner_positive, node(k + 1), outer_positive),
        ] {
            if restoring(f0, f1) {
                let x = refine(x0, f0, x1, f1, TILT_TOLERANCE, &mut moment);
                if best.is_none_or(|b| x.abs() < b.abs()) {
                    best = Some(x);
                }
            }
        }
        if best.is_some() {
            return best;
        }
        (inner_negative, inner_positive) = (outer_negative, outer_positive);
    }
    None
}

/// The patella placed on the femur: carried with it, rotated about the femoral flexion axis
/// through the knee centre by `beta`, tilted about its dome apex by `tilt`, and cast onto the
/// femur towards the knee centre.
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

/// The patella kept at the tendon's length: for each tilt, the rotation along the trochlea at
/// which the tendon (patellar attachment to tibial tuberosity) has its length, searched near
/// the last one found (a small change of tilt moves the attachment by millimetres).
struct TendonSearch<'a> {
    cast: PatellaCast<'a>,
    landmarks: &'a Landmarks,
    /// The tendon's length (m).
    length: f64,
    /// Search range along the trochlea, ± (rad).
    range: f64,
    /// The last rotation along the trochlea found (rad); `None` if the untilted search failed.
    last_beta: Cell<Option<f64>>,
    /// The tendon length's slope against that rotation at the last search (m/rad), if known:
    /// where the next search's first secant step aims.
    last_slope: Cell<Option<f64>>,
}

impl<'a> TendonSearch<'a> {
    /// The search, started from the untilted patella's rotation.
    fn new(cast: PatellaCast<'a>, landmarks: &'a Landmarks, length: f64, range: f64) -> Self {
        let search = Self {
            cast,
            landmarks,
            length,
            range,
            last_beta: Cell::new(None),
            last_slope: Cell::new(None),
        };
        let untilted = root(
            -range,
            range,
            TROCHLEA_SCAN_TILT_SCAN_STEPS,
            ROOT_TOLERANCE,
            &mut |beta| search.residual(beta, 0.0),
        );
        search.last_beta.set(untilted);
        search
    }

    /// Tendon length (m) with the patella at `q`.
    fn tendon(&self, q: &Isometry3<f64>) -> f64 {
        let lm = self.landmarks;
        (q * lm.patella.tendon_attachment - lm.tibia.tuberosity).norm()
    }

    /// Tendon length less its length (m) with the patella placed at `beta`, `tilt`; NaN if it
    /// does not touch.
    fn residual(&self, beta: f64, tilt: f64) -> f64 {
        self.cast
            .place(beta, tilt)
            .map_or(f64::NAN, |(q, _)| self.tendon(&q) - self.length)
    }

    /// The patella at `tilt` on the trochlea with the tendon at its length, and its touch.
    fn on_tendon(&self, tilt: f64) -> Option<(Isometry3<f64>, Touch)> {
        let (beta, slope) = root_by_secant(
            self.last_beta.get()?,
            self.last_slope.get(),
            (TROCHLEA_NEAR_STEP_DEG.to_radians(), TENDON_TOLERANCE),
            -self.range,
            self.range,
            &mut |beta| self.residual(beta, tilt),
        )?;
        self.last_beta.set(Some(beta));
        self.last_slope.set(slope.or(self.last_slope.get()));
        self.cast.place(beta, tilt)
    }

    /// The patella's statics at `tilt` on the tendon; the quadriceps pulls towards where its
    /// path leaves the femur.
    fn balance(&self, tilt: f64) -> Option<PatellaBalance> {
        let (lm, femur) = (self.landmarks, self.cast.femur);
        self.on_tendon(tilt).map(|(q, touch)| {
            PatellaBalance::of(
                q * lm.patella.quadriceps_attachment,
                femur * lm.quadriceps_path(&femur, &q).departure,
                q * lm.patella.tendon_attachment,
                lm.tibia.tuberosity,
                touch.point,
                touch.normal,
            )
        })
    }
}

impl PatellaSeat {
    /// Stage 2: the patella carried with the femur, rotated along the trochlea about the
    /// flexion axis and tilted about its dome apex, cast onto the femur; for each tilt the
    /// tendon length fixes the rotation, and the tilt is the one where quadriceps, tendon and
    /// contact balance.
    pub(crate) fn find(
        p: &Prosthesis,
        sh: &SeatingShapes,
        s: &SeatingSettings,
        femur: &Isometry3<f64>,
    ) -> Result<Self, ProsthesisError> {
        let err = |m: String| ProsthesisError::Seating(format!("{}: {m}", p.name));
        let lm = &p.landmarks;
        let femur = *femur;
        let length = p.anthropometry.patellar_tendon_length;
        let cast = PatellaCast {
            p,
            mesh: MeshCast::new(&sh.patella, &sh.femur, s.contact_gap),
            femur,
            knee_w: femur * lm.femur.knee_centre(),
        };
        let search = TendonSearch::new(cast, lm, length, s.patella_range_deg.to_radians());
        let untilted = search.balance(0.0).ok_or_else(|| {
            err(format!(
                "the patellar tendon cannot reach its length {:.1} mm with the patella on the trochlea: set [segments] patellar_tendon_length_m or the tibial tuberosity landmark",
                length * 1e3
            ))
        })?;
        let tilt_range = s.patella_tilt_range_deg.to_radians();
        let tilt = stable_balance(tilt_range, &|t| search.balance(t)).unwrap_or(0.0);
        let (patella, _) = search
            .on_tendon(tilt)
            .ok_or_else(|| err("patella lost the trochlea".into()))?;
        let balance = search.balance(tilt).unwrap_or(untilted);
        let tendon_length = search.tendon(&patella);
        let gap = MeshDistance::new(&sh.patella, &sh.femur).distance(&(femur.inverse() * patella));
        Ok(Self {
            pose: patella,
            gap,
            tendon_length,
            tilt,
            balance,
        })
    }
}
