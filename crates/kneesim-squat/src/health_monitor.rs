//! [`HealthMonitor`]: stops a run with a clear message instead of producing wrong numbers.

use kneesim_prosthesis::Landmarks;
use kneesim_trajectory::{BodyMasses, Sample};

use crate::SquatSettings;

/// Checks every step: finite state, penetration, sustained loss of a condyle's or the patella's
/// contact once the load is on, femur leaving the tibia, patellar dislocation (medio-lateral
/// offset from the femoral mid-plane), and kinetic energy growing beyond the work of the load.
pub struct HealthMonitor {
    settings: SquatSettings,
    loaded_after: f64,
    lost_since: [Option<f64>; 3],
}

impl HealthMonitor {
    /// A monitor for a run with these settings.
    pub fn new(settings: &SquatSettings) -> Self {
        Self {
            settings: *settings,
            loaded_after: settings.load_ramp_s,
            lost_since: [None; 3],
        }
    }

    /// Checks one sample; `flexion` in rad, `work` = work done by the load so far (J).
    pub fn check(
        &mut self,
        s: &Sample,
        flexion: f64,
        work: f64,
        masses: &BodyMasses,
        lm: &Landmarks,
    ) -> Result<(), String> {
        let h = &self.settings.health;
        let finite = [&s.femur, &s.tibia, &s.patella].iter().all(|b| {
            b.pose.translation.vector.iter().all(|v| v.is_finite())
                && b.pose.rotation.coords.iter().all(|v| v.is_finite())
                && b.linvel.iter().all(|v| v.is_finite())
                && b.angvel.iter().all(|v| v.is_finite())
        });
        if !finite || !flexion.is_finite() {
            return Err("non-finite body state (the solver diverged): reduce solver.dt_s".into());
        }
        let sets = [&s.medial, &s.lateral, &s.cam_post, &s.patellofemoral];
        let deepest = |compliant: bool| {
            sets.iter()
                .filter(|c| c.patch.is_some() == compliant)
                .map(|c| c.max_penetration())
                .fold(0.0, f64::max)
        };
        let pen = deepest(false);
        if pen > h.max_penetration_m {
            return Err(format!(
                "penetration {:.3} mm exceeds {:.3} mm: reduce solver.dt_s or raise solver.contact_natural_frequency_hz",
                pen * 1e3,
                h.max_penetration_m * 1e3
            ));
        }
        let depth = deepest(true);
        if depth > h.max_compliant_depth_m {
            return Err(format!(
                "the elastic layer is pressed {:.3} mm deep, beyond {:.3} mm: the contact is overloaded, or the layer is too thin (check [contact] thickness_m)",
                depth * 1e3,
                h.max_compliant_depth_m * 1e3
            ));
        }
        if s.time > self.loaded_after {
            let loads = [
                s.medial.normal_force(),
                s.lateral.normal_force(),
                s.patellofemoral.normal_force(),
            ];
            for (i, &f) in loads.iter().enumerate() {
                if f > 0.0 {
                    self.lost_since[i] = None;
                } else if self.lost_since[i].is_none() {
                    self.lost_since[i] = Some(s.time);
                }
            }
            let lost =
                |i: usize| self.lost_since[i].is_some_and(|t0| s.time - t0 > h.max_contact_loss_s);
            if lost(0) && lost(1) {
                return Err("the femur left the tibia (no load on either condyle)".into());
            }
            for (i, name) in [(0, "medial condyle"), (1, "lateral condyle")] {
                if lost(i) {
                    return Err(format!(
                        "the {name} lost contact for more than {:.3} s",
                        h.max_contact_loss_s
                    ));
                }
            }
            if lost(2) {
                return Err(format!(
                    "the patella lost the trochlea for more than {:.3} s",
                    h.max_contact_loss_s
                ));
            }
        }
        let apex = s.patella.pose * lm.patella.dome_apex;
        let in_femur = s.femur.pose.inverse_transform_point(&apex);
        let offset = in_femur.x - lm.femur.knee_centre().x;
        if offset.abs() > h.max_patella_offset_m {
            return Err(format!(
                "the patella dislocated ({:.1} mm medio-lateral offset from the trochlea)",
                offset * 1e3
            ));
        }
        let ke = s.kinetic_energy(masses.mass, masses.inertia);
        if ke > h.max_kinetic_to_work * work + 1.0 {
            return Err(format!(
                "kinetic energy {ke:.2} J grows beyond the work of the load ({work:.2} J): the run is not quasi-static or the solver injects energy"
            ));
        }
        Ok(())
    }
}
