//! [`CompartmentBin`]: one compartment's arc lengths and χ in one flexion bin.

use serde::{Deserialize, Serialize};

/// Sums over one flexion bin of one compartment's increments, and the ratios.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CompartmentBin {
    /// Σ thesis Δs_femur (m, Eq. 3.55).
    pub ds_femur: f64,
    /// Σ thesis Δs_tibia (m, Eq. 3.56).
    pub ds_tibia: f64,
    /// Σ signed contact-path increment on the femur (m, femur frame).
    pub ds_path_femur: f64,
    /// Σ signed contact-path increment on the tibia (m, tibia frame).
    pub ds_path_tibia: f64,
    /// Number of thesis increments summed.
    pub increments: usize,
    /// Number of contact-path increments summed.
    pub path_increments: usize,
    /// Thesis χ = (ΣΔs_tibia − ΣΔs_femur)/ΣΔs_tibia (Eq. 3.54/3.58); `None` when no increment or
    /// |ΣΔs_tibia| < `min_arc_length`.
    pub chi: Option<f64>,
    /// χ_path = (ΣΔs_femur − ΣΔs_tibia)/ΣΔs_femur of the contact-path increments; `None` when no
    /// increment or |ΣΔs_femur| < `min_arc_length`.
    pub chi_path: Option<f64>,
    /// Largest |(v_CF − v_CT)·n| of Eq. 3.51 over the bin's record samples (m/s); `None` without
    /// contact.
    pub validity_residual: Option<f64>,
}

/// `(den − other)/den` when |den| ≥ min and the result is finite.
pub(crate) fn ratio(den: f64, other: f64, count: usize, min: f64) -> Option<f64> {
    if count == 0 || !den.is_finite() || den.abs() < min || den == 0.0 {
        return None;
    }
    let r = (den - other) / den;
    r.is_finite().then_some(r)
}

impl CompartmentBin {
    /// Recomputes `chi` and `chi_path` from the sums with threshold `min_arc_length` (m).
    pub fn finish(&mut self, min_arc_length: f64) {
        self.chi = ratio(
            self.ds_tibia,
            self.ds_femur,
            self.increments,
            min_arc_length,
        );
        self.chi_path = ratio(
            self.ds_path_femur,
            self.ds_path_tibia,
            self.path_increments,
            min_arc_length,
        );
    }
}
