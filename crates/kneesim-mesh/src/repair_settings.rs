//! [`RepairSettings`]: knobs for [`crate::repair`].

use serde::{Deserialize, Serialize};

/// Settings for [`crate::repair`]. Missing fields deserialize to their defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RepairSettings {
    /// Vertices closer than this (absolute distance, in the mesh's unit — for an STL the file
    /// unit, usually mm) are merged. `0`, negative or non-finite values merge only
    /// bit-identical positions. (default: 1e-9)
    pub weld_tolerance: f64,
    /// Orient triangles consistently within each shell and make closed shells face outward.
    /// (default: `true`)
    pub orient: bool,
}

impl Default for RepairSettings {
    fn default() -> Self {
        Self {
            weld_tolerance: 1e-9,
            orient: true,
        }
    }
}
