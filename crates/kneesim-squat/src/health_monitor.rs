//! [`HealthMonitor`]: stops a run with a typed [`HealthProblem`] instead of producing wrong
//! numbers.

use kneesim_prosthesis::{Compartment, Landmarks};
use kneesim_trajectory::{BodyMasses, HealthProblem, Sample};

use crate::{Drive, SquatSettings};

/// Kinetic energy (J) always allowed on top of the fraction of the load's work, so that the
/// first steps (no work done yet) do not stop the run.
pub const ENERGY_ALLOWANCE_J: f64 = 1.0;

/// Indices of `HealthMonitor::lost_since`.
const MEDIAL: usize = 0;
const LATERAL: usize = 1;
const PATELLA: usize = 2;

/// Window over which the flexion rate is averaged for the collapse check (s).
pub const FLEXION_RATE_WINDOW_S: f64 = 0.01;

/// The collapse check's limit is never below this flexion rate (°/s), however slow the
/// drive: the settling of the seated knee under the load ramp moves it by up to 17 °/s over
/// 10 ms (measured on the shipped designs at a 2 °/s drive, whose 4 × 2 = 8 °/s limit stopped
/// three of the five as "collapsed" at 0.02–0.04 s), while a knee giving way runs at hundreds
/// of °/s. 50 °/s is the default drive's rate, so the default limit (200 °/s) is unchanged.
pub const MIN_FLEXION_RUNAWAY_DEG_S: f64 = 50.0;

/// Checks every step: finite state, penetration, sustained loss of a condyle's or the patella's
/// contact once the load is on, femur leaving the tibia, patellar dislocation (medio-lateral
/// offset from the femoral mid-plane), a controlled knee collapsing (flexion rate over 10 ms
/// above `health.max_flexion_rate_ratio` × the drive's), and kinetic energy growing beyond the
/// work of the load.
pub struct HealthMonitor {
    settings: SquatSettings,
    /// Contact checks start after this time (s): the end of the load ramp.
    loaded_after: f64,
    /// Since when (s) the medial condyle, the lateral condyle and the patella carry no load.
    lost_since: [Option<f64>; 3],
    /// Start (time s, flexion rad) of the current flexion-rate window.
    rate_window: Option<(f64, f64)>,
    /// Thickness of the compliant contacts' elastic layer (m; infinite: no relative limit).
    layer_thickness_m: f64,
}

impl HealthMonitor {
    /// A monitor for a run with these settings.
    pub fn new(settings: &SquatSettings) -> Self {
        Self {
            settings: *settings,
            loaded_after: settings.load_ramp_s,
            lost_since: [None; 3],
            rate_window: None,
            layer_thickness_m: f64::INFINITY,
        }
    }

    /// The same monitor for compliant contacts whose elastic layer is `thickness_m` (m)
    /// thick (`[contact] thickness_m`): their depth limit is then also
    /// `health.max_compliant_strain` × `thickness_m`.
    pub fn with_layer_thickness(mut self, thickness_m: f64) -> Self {
        self.layer_thickness_m = thickness_m;
        self
    }

    /// The compliant contacts' depth limit (m): the smaller of `health.max_compliant_depth_m`
    /// and `health.max_compliant_strain` × the layer's thickness.
    pub fn compliant_depth_limit_m(&self) -> f64 {
        let h = &self.settings.health;
        h.max_compliant_depth_m
            .min(h.max_compliant_strain * self.layer_thickness_m)
    }

    /// Checks one sample; `flexion` in rad, `work` = work done by the load so far (J).
    ///
    /// # Errors
    /// The first [`HealthProblem`] found, in this order: non-finite state, penetration, lost
    /// contact (both condyles, one condyle, the patella), patellar dislocation, collapse,
    /// energy growth.
    pub fn check(
        &mut self,
        s: &Sample,
        flexion: f64,
        work: f64,
        masses: &BodyMasses,
        lm: &Landmarks,
    ) -> Result<(), HealthProblem> {
        if !Self::is_finite(s) || !flexion.is_finite() {
            return Err(HealthProblem::NonFiniteState);
        }
        self.check_penetration(s)?;
        if s.time_s > self.loaded_after {
            self.check_contact(s)?;
        }
        self.check_patella_tracking(s, lm)?;
        self.check_flexion_rate(s.time_s, flexion)?;
        self.check_energy(s, work, masses)
    }

    fn is_finite(s: &Sample) -> bool {
        [&s.femur, &s.tibia, &s.patella].iter().all(|b| {
            b.pose.translation.vector.iter().all(|v| v.is_finite())
                && b.pose.rotation.coords.iter().all(|v| v.is_finite())
                && b.linvel.iter().all(|v| v.is_finite())
                && b.angvel.iter().all(|v| v.is_finite())
        })
    }

    /// Rigid contacts (no compliant patch) may not penetrate deeper than
    /// `health.max_penetration_m`; the elastic layer of compliant contacts may not be pressed
    /// deeper than [`compliant_depth_limit_m`](Self::compliant_depth_limit_m).
    fn check_penetration(&self, s: &Sample) -> Result<(), HealthProblem> {
        let sets = [&s.medial, &s.lateral, &s.cam_post, &s.patellofemoral];
        let deepest = |compliant: bool| {
            sets.iter()
                .filter(|c| c.patch.is_some() == compliant)
                .map(|c| c.max_penetration())
                .fold(0.0, f64::max)
        };
        let health = &self.settings.health;
        let (depth_m, limit_m) = (deepest(false), health.max_penetration_m);
        if depth_m > limit_m {
            return Err(HealthProblem::Penetration { depth_m, limit_m });
        }
        let (depth_m, limit_m) = (deepest(true), self.compliant_depth_limit_m());
        if depth_m > limit_m {
            return Err(HealthProblem::ElasticLayerOverloaded { depth_m, limit_m });
        }
        Ok(())
    }

    /// The flexion rate over consecutive [`FLEXION_RATE_WINDOW_S`] windows may not exceed
    /// `health.max_flexion_rate_ratio` times a controlled drive's rate, nor
    /// [`MIN_FLEXION_RUNAWAY_DEG_S`] (load-driven runs have no rate to compare with; their
    /// collapse is the energy check's).
    fn check_flexion_rate(&mut self, time: f64, flexion: f64) -> Result<(), HealthProblem> {
        let Drive::Controlled {
            flexion_rate_deg_s, ..
        } = self.settings.drive
        else {
            return Ok(());
        };
        let Some((t0, a0)) = self.rate_window else {
            self.rate_window = Some((time, flexion));
            return Ok(());
        };
        if time - t0 < FLEXION_RATE_WINDOW_S {
            return Ok(());
        }
        self.rate_window = Some((time, flexion));
        let rate_deg_s = (flexion - a0).to_degrees() / (time - t0);
        let limit_deg_s = (self.settings.health.max_flexion_rate_ratio * flexion_rate_deg_s)
            .max(MIN_FLEXION_RUNAWAY_DEG_S);
        if rate_deg_s.abs() > limit_deg_s {
            return Err(HealthProblem::FlexionRunaway {
                rate_deg_s,
                window_s: time - t0,
                limit_deg_s,
            });
        }
        Ok(())
    }

    /// Tracks how long each condyle and the patella have carried no load and fails once one
    /// has been unloaded for longer than `health.max_contact_loss_s`.
    fn check_contact(&mut self, s: &Sample) -> Result<(), HealthProblem> {
        let limit_s = self.settings.health.max_contact_loss_s;
        let loads = [
            s.medial.normal_force(),
            s.lateral.normal_force(),
            s.patellofemoral.normal_force(),
        ];
        for (since, &force_n) in self.lost_since.iter_mut().zip(&loads) {
            if force_n > 0.0 {
                *since = None;
            } else if since.is_none() {
                *since = Some(s.time_s);
            }
        }
        let lost = |i: usize| self.lost_since[i].is_some_and(|t0| s.time_s - t0 > limit_s);
        if lost(MEDIAL) && lost(LATERAL) {
            return Err(HealthProblem::FemurLeftTibia);
        }
        for (i, compartment) in [
            (MEDIAL, Compartment::Medial),
            (LATERAL, Compartment::Lateral),
        ] {
            if lost(i) {
                return Err(HealthProblem::CondyleContactLost {
                    compartment,
                    limit_s,
                });
            }
        }
        if lost(PATELLA) {
            return Err(HealthProblem::PatellaContactLost { limit_s });
        }
        Ok(())
    }

    /// The patellar dome apex, in the femur's frame, may not leave the knee centre's
    /// medio-lateral position by more than `health.max_patella_offset_m`.
    fn check_patella_tracking(&self, s: &Sample, lm: &Landmarks) -> Result<(), HealthProblem> {
        let apex = s.patella.pose * lm.patella.dome_apex;
        let in_femur = s.femur.pose.inverse_transform_point(&apex);
        let offset_m = in_femur.x - lm.femur.knee_centre().x;
        let limit_m = self.settings.health.max_patella_offset_m;
        if offset_m.abs() > limit_m {
            return Err(HealthProblem::PatellaDislocated { offset_m, limit_m });
        }
        Ok(())
    }

    /// The kinetic energy may not exceed `health.max_kinetic_to_work` times the load's work
    /// plus [`ENERGY_ALLOWANCE_J`].
    fn check_energy(
        &self,
        s: &Sample,
        work_j: f64,
        masses: &BodyMasses,
    ) -> Result<(), HealthProblem> {
        let kinetic_energy_j = s.kinetic_energy(masses.mass_kg, masses.inertia_kg_m2);
        if kinetic_energy_j > self.settings.health.max_kinetic_to_work * work_j + ENERGY_ALLOWANCE_J
        {
            return Err(HealthProblem::EnergyGrowth {
                kinetic_energy_j,
                work_j,
            });
        }
        Ok(())
    }
}
