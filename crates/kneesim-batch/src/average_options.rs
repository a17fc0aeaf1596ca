//! [`AverageOptions`]: which runs enter the cross-prosthesis average, explicitly.

use serde::{Deserialize, Serialize};

/// Rules deciding which medial χ cubics are averaged (thesis Fig. 4.18, Eq. 4.3). Every run
/// left out is listed in the report and `average.json` with the rule that removed it; nothing
/// is dropped silently.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AverageOptions {
    /// Prostheses (name or file stem) or run ids to leave out, e.g. the thesis removed the
    /// DePuy PFC (stand-in `multi-radius-flat`) as a constant curve. (default: none)
    pub exclude: Vec<String>,
    /// Leave out a cubic whose range (max − min over its fitted flexion range) is below this
    /// (dimensionless χ): the thesis's "constant function" criterion. (default: `None`, off)
    pub exclude_constant_below: Option<f64>,
    /// Leave out a run that stopped (or ended) before this flexion (°): its cubic would be
    /// extrapolated over the rest of the 20°–120° arc. (default: 100°)
    pub min_flexion_deg: f64,
}

impl Default for AverageOptions {
    fn default() -> Self {
        Self {
            exclude: Vec::new(),
            exclude_constant_below: None,
            min_flexion_deg: 100.0,
        }
    }
}
