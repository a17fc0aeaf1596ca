//! One row of a Table 4.1-style comparison, computed from the printed equations.

use serde::{Deserialize, Serialize};

use crate::ForceDifferences;

/// Percentage differences between the non-standard and the standard squat at one angle, in the
/// form of Fekete 2013 thesis Table 4.1, computed by [`crate::SquatComparison::table_4_1_row`].
///
/// Table 4.1's text (§4.1.1) says the forces were "recalculated ... in this model
/// [Mason et al., 2008]" with the moment of Eq. 4.1: that is `mason_with_moving_cog`. Because
/// Mason et al.'s Fq, Fpt, Fpf are all `M/L_eff` times a function of α only, each of those
/// three differences equals `net_moment_pct` exactly. `fekete_vs_mason` is the other
/// reading: the analytical-kinetical model's own forces (Eqs. 3.3, 3.9, 3.12) against Mason
/// et al.'s. Neither reproduces the printed table; see `DISCREPANCIES.md`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Table41Row {
    /// Knee flexion angle α (°).
    pub flexion_deg: f64,
    /// ΔM_N (%): Eq. 4.1 moment (`0.5·BW·l30·λ3·sin(α−γ)`) vs Eq. 2.5 (`0.5·BW·l30·sin(α/2)`);
    /// the same as ΔYs of Table 3.8 (Ys vs `d = l30·sin(α/2)`) when both use the same l30.
    pub net_moment_pct: f64,
    /// Mason et al.'s force chain driven by the Eq. 4.1 moment, vs the standard squat (%).
    pub mason_with_moving_cog: ForceDifferences,
    /// Fekete 2013 forces (Eqs. 3.3, 3.9, 3.12) vs Mason et al. 2008 standard squat (%).
    pub fekete_vs_mason: ForceDifferences,
}
