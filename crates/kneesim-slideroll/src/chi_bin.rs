//! [`ChiBin`]: one row of the χ(α) table.

use kneesim_anatomy::Compartment;
use serde::{Deserialize, Serialize};

use crate::CompartmentBin;

/// One flexion bin: χ of both compartments and definitions, the flexion by both measures and
/// the mean forces per body weight over the bin's record samples.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ChiBin {
    /// Bin centre (°) in the binning measure.
    pub flexion_deg: f64,
    /// Lower edge (°), inclusive.
    pub flexion_lo_deg: f64,
    /// Upper edge (°), exclusive.
    pub flexion_hi_deg: f64,
    /// Medial compartment.
    pub medial: CompartmentBin,
    /// Lateral compartment.
    pub lateral: CompartmentBin,
    /// Mean Eq. 3.57 flexion of the bin's record samples (°).
    pub flexion_eq357_deg: Option<f64>,
    /// Mean Grood & Suntay flexion of the bin's record samples (°).
    pub flexion_gs_deg: Option<f64>,
    /// Mean (Eq. 3.57 − Grood & Suntay) flexion (°).
    pub flexion_difference_deg: Option<f64>,
    /// Mean medial tibiofemoral contact force / BW.
    pub ftf_medial_bw: Option<f64>,
    /// Mean lateral tibiofemoral contact force / BW.
    pub ftf_lateral_bw: Option<f64>,
    /// Mean total tibiofemoral force (both compartments and cam–post) / BW.
    pub ftf_bw: Option<f64>,
    /// Mean quadriceps force / BW.
    pub fq_bw: Option<f64>,
    /// Mean patellar tendon force / BW.
    pub fpt_bw: Option<f64>,
    /// Mean patellofemoral contact force / BW.
    pub fpf_bw: Option<f64>,
    /// Record samples whose flexion lies in the bin.
    pub samples: usize,
    /// Mean loaded contact area of the medial, lateral and patellofemoral compliant contacts
    /// over the bin's record samples (mm²); `None` for rigid contact.
    pub contact_area_mm2: [Option<f64>; 3],
    /// Highest contact pressure of the medial, lateral and patellofemoral compliant contacts
    /// in the bin's record samples (MPa); `None` for rigid contact.
    pub peak_pressure_mpa: [Option<f64>; 3],
}

impl ChiBin {
    /// The compartment's sums and ratios.
    pub fn compartment(&self, c: Compartment) -> &CompartmentBin {
        match c {
            Compartment::Medial => &self.medial,
            Compartment::Lateral => &self.lateral,
        }
    }

    pub(crate) fn compartment_mut(&mut self, c: Compartment) -> &mut CompartmentBin {
        match c {
            Compartment::Medial => &mut self.medial,
            Compartment::Lateral => &mut self.lateral,
        }
    }
}
