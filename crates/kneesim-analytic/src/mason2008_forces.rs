//! The result of evaluating the standard-squat model at one angle.

use serde::{Deserialize, Serialize};

/// Standard-squat quantities at one knee flexion angle (Mason et al. 2008; Fekete 2013 thesis
/// Eqs. 2.4–2.10), forces per body weight (BW).
///
/// Mason et al.'s model has no tibiofemoral force.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Mason2008Forces {
    /// Knee flexion angle α (°).
    pub flexion_deg: f64,
    /// Net knee moment per BW used, `M/BW` (m) (Eq. 2.5 for the standard squat:
    /// `0.5·l30·sin(α/2)`).
    pub net_moment_per_bw_m: f64,
    /// Effective quadriceps moment arm `L_eff(α)` (m) (Table 2.2).
    pub l_eff_m: f64,
    /// `g(α) = Fpt/Fq` (-) (Table 2.2, Eq. 2.7).
    pub g: f64,
    /// `k(α) = Fpf/Fq` (-) (Table 2.2, Eq. 2.8).
    pub k: f64,
    /// Quadriceps tendon force `Fq/BW = (M/BW)/L_eff`, Eq. 2.6 (BW).
    pub fq_bw: f64,
    /// Patellar tendon force `Fpt/BW = Fq·g`, Eq. 2.10 (BW).
    pub fpt_bw: f64,
    /// Patellofemoral compression force `Fpf/BW = Fq·k`, Eq. 2.9 (BW).
    pub fpf_bw: f64,
}
