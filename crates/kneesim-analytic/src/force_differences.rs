//! Percentage differences of the three forces both squat models have.

use serde::{Deserialize, Serialize};

/// ΔFq, ΔFpt, ΔFpf (%) between a non-standard and the standard squat, in the form of thesis
/// Table 4.1 (`ΔK = (1 − K_non/K_std)·100`, Eq. 4.2). The standard squat has no Ftf.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceDifferences {
    /// ΔFq (%).
    pub fq_pct: f64,
    /// ΔFpt (%).
    pub fpt_pct: f64,
    /// ΔFpf (%).
    pub fpf_pct: f64,
}
