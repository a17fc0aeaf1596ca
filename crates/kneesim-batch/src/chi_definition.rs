//! [`ChiDefinition`]: which of the two sliding-rolling ratios a fit or figure is of.

use kneesim_analytic::CubicFit;
use serde::{Deserialize, Serialize};

use crate::{CurvePoint, SideResult};

/// The two sliding-rolling ratios of `kneesim-slideroll`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChiDefinition {
    /// Contact-path χ_path = (Δs_femur − Δs_tibia)/Δs_femur (frame-invariant; comparable with
    /// the thesis's and the literature's magnitudes).
    ChiPath,
    /// The thesis's χ (Eqs. 3.47–3.56), material velocities in the absolute frame.
    Chi,
}

impl ChiDefinition {
    /// Both, χ_path first.
    pub const ALL: [ChiDefinition; 2] = [ChiDefinition::ChiPath, ChiDefinition::Chi];

    /// Column and file tag: `chi_path` or `chi`.
    pub fn tag(self) -> &'static str {
        match self {
            ChiDefinition::ChiPath => "chi_path",
            ChiDefinition::Chi => "chi",
        }
    }

    /// Human label.
    pub fn label(self) -> &'static str {
        match self {
            ChiDefinition::ChiPath => "χ_path (contact paths)",
            ChiDefinition::Chi => "thesis χ (Eq. 3.56)",
        }
    }

    /// The cubic of a compartment.
    pub fn cubic(self, s: &SideResult) -> Option<&CubicFit> {
        match self {
            ChiDefinition::ChiPath => s.chi_path_cubic.as_ref(),
            ChiDefinition::Chi => s.chi_cubic.as_ref(),
        }
    }

    /// The flexion range that cubic was fitted over (°).
    pub fn fit_range(self, s: &SideResult) -> Option<[f64; 2]> {
        match self {
            ChiDefinition::ChiPath => s.chi_path_fit_range_deg,
            ChiDefinition::Chi => s.chi_fit_range_deg,
        }
    }

    /// A bin's value, medial or lateral.
    pub fn value(self, p: &CurvePoint, medial: bool) -> Option<f64> {
        match (self, medial) {
            (ChiDefinition::ChiPath, true) => p.chi_path_medial,
            (ChiDefinition::ChiPath, false) => p.chi_path_lateral,
            (ChiDefinition::Chi, true) => p.chi_medial,
            (ChiDefinition::Chi, false) => p.chi_lateral,
        }
    }

    /// The value at 20°, 40°, … of a run's summary.
    pub fn at(self, c: &kneesim_report::ChiAt, medial: bool) -> Option<f64> {
        match (self, medial) {
            (ChiDefinition::ChiPath, true) => c.chi_path_medial,
            (ChiDefinition::ChiPath, false) => c.chi_path_lateral,
            (ChiDefinition::Chi, true) => c.chi_medial,
            (ChiDefinition::Chi, false) => c.chi_lateral,
        }
    }
}
