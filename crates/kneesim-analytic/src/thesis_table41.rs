//! Table 4.1 as printed in the thesis (for comparison only; never used in calculations).

use serde::{Deserialize, Serialize};

/// A row of Table 4.1 of the Fekete 2013 thesis ("Percentage difference between Standard and
/// Non-standard squat") **as printed**, kept only to document how the printed equations
/// differ from it (see `DISCREPANCIES.md` and [`crate::Table41Row`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThesisTable41Row {
    /// Knee flexion angle α (°).
    pub flexion_deg: f64,
    /// ΔM_N as printed (%).
    pub net_moment_pct: f64,
    /// ΔFq as printed (%).
    pub fq_pct: f64,
    /// ΔFpf as printed (%).
    pub fpf_pct: f64,
    /// ΔFpt as printed (%).
    pub fpt_pct: f64,
}

/// Table 4.1 of the Fekete 2013 thesis as printed (p. 120).
pub const THESIS_TABLE_4_1: [ThesisTable41Row; 4] = [
    ThesisTable41Row {
        flexion_deg: 30.0,
        net_moment_pct: 20.0,
        fq_pct: 17.0,
        fpf_pct: 17.0,
        fpt_pct: 18.0,
    },
    ThesisTable41Row {
        flexion_deg: 60.0,
        net_moment_pct: 28.0,
        fq_pct: 24.0,
        fpf_pct: 24.0,
        fpt_pct: 24.0,
    },
    ThesisTable41Row {
        flexion_deg: 90.0,
        net_moment_pct: 34.0,
        fq_pct: 38.0,
        fpf_pct: 38.0,
        fpt_pct: 38.0,
    },
    ThesisTable41Row {
        flexion_deg: 120.0,
        net_moment_pct: 44.0,
        fq_pct: 25.0,
        fpf_pct: 25.0,
        fpt_pct: 25.0,
    },
];
