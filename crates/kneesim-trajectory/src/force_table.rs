//! [`ForceRow`]: the forces of a recorded squat per body weight, against flexion.

use serde::{Deserialize, Serialize};

use crate::{Sample, Trajectory};

/// Forces of one sample over body weight, with the flexion they go with.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceRow {
    /// Time (s).
    pub time_s: f64,
    /// Knee flexion (°): angle of the femoral long axis to the tibial one in the tibia's
    /// sagittal plane.
    pub flexion_deg: f64,
    /// Medial tibiofemoral contact force / BW.
    pub ftf_medial_bw: f64,
    /// Lateral tibiofemoral contact force / BW.
    pub ftf_lateral_bw: f64,
    /// Total tibiofemoral force (both compartments and cam–post) / BW.
    pub ftf_bw: f64,
    /// Quadriceps force / BW.
    pub fq_bw: f64,
    /// Patellar tendon force / BW.
    pub fpt_bw: f64,
    /// Patellofemoral contact force / BW.
    pub fpf_bw: f64,
    /// Loaded contact area of the medial, lateral and patellofemoral compliant contacts
    /// (mm²); `None` for rigid contact.
    pub contact_area_mm2: [Option<f64>; 3],
    /// Peak contact pressure of the medial, lateral and patellofemoral compliant contacts
    /// (MPa); `None` for rigid contact.
    pub peak_pressure_mpa: [Option<f64>; 3],
}

impl ForceRow {
    /// CSV header (units in the column names).
    pub const CSV_HEADER: &'static str = "time_s,flexion_deg,ftf_medial_bw,ftf_lateral_bw,ftf_bw,fq_bw,fpt_bw,fpf_bw,contact_area_medial_mm2,contact_area_lateral_mm2,contact_area_patellofemoral_mm2,peak_pressure_medial_mpa,peak_pressure_lateral_mpa,peak_pressure_patellofemoral_mpa";

    /// Flexion of a sample (rad).
    pub fn flexion(s: &Sample) -> f64 {
        s.femur.flexion_relative_to(&s.tibia)
    }

    /// The row of one sample for body weight `bw` (N).
    pub fn of(s: &Sample, bw: f64) -> Self {
        let sets = [&s.medial, &s.lateral, &s.patellofemoral];
        Self {
            contact_area_mm2: sets.map(|c| c.patch.map(|p| p.area_m2 * 1e6)),
            peak_pressure_mpa: sets.map(|c| c.patch.map(|p| p.peak_pressure_pa * 1e-6)),
            time_s: s.time_s,
            flexion_deg: Self::flexion(s).to_degrees(),
            ftf_medial_bw: s.medial.total_force().norm() / bw,
            ftf_lateral_bw: s.lateral.total_force().norm() / bw,
            ftf_bw: s.tibiofemoral_force().norm() / bw,
            fq_bw: s.quadriceps.force_n / bw,
            fpt_bw: s.patellar_tendon.force_n / bw,
            fpf_bw: s.patellofemoral.total_force().norm() / bw,
        }
    }

    /// One row per sample.
    pub fn table(t: &Trajectory) -> Vec<Self> {
        t.samples
            .iter()
            .map(|s| Self::of(s, t.body_weight_n))
            .collect()
    }

    /// The row as a CSV line (empty fields where a value is `None`).
    pub fn csv_line(&self) -> String {
        let opt =
            |v: Option<f64>, digits: usize| v.map_or(String::new(), |x| format!("{x:.digits$}"));
        let patch: Vec<String> = self
            .contact_area_mm2
            .iter()
            .map(|&a| opt(a, 3))
            .chain(self.peak_pressure_mpa.iter().map(|&p| opt(p, 4)))
            .collect();
        format!(
            "{:.5},{:.4},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5},{}",
            self.time_s,
            self.flexion_deg,
            self.ftf_medial_bw,
            self.ftf_lateral_bw,
            self.ftf_bw,
            self.fq_bw,
            self.fpt_bw,
            self.fpf_bw,
            patch.join(",")
        )
    }
}
