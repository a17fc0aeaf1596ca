//! [`SlackLength`]: a bundle's slack length, given or set from a reference strain.

use serde::{Deserialize, Serialize};

/// How a bundle's slack length l0 is set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SlackLength {
    /// Given directly (m).
    Length(f64),
    /// Set so that the bundle has this strain at the reference pose (the squat's seated
    /// start pose): `l0 = l_ref/(1 + ε_ref)`, OpenSim-JAM's convention.
    ReferenceStrain(f64),
}
