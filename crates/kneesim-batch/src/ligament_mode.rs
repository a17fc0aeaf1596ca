//! [`LigamentMode`]: runs with, without, or with and without the collateral ligaments.

use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// Whether the runs model the collateral ligaments (thesis 4.2.2.1). Without a mode the
/// squat settings decide (`ligaments`, off by default).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LigamentMode {
    /// Every run without ligaments.
    Off,
    /// Every run with ligaments.
    On,
    /// Every run twice, without and with ligaments (Figs. 4.21–4.23).
    Both,
}

impl LigamentMode {
    /// The `ligaments` values each configuration is run with.
    pub fn variants(self) -> &'static [bool] {
        match self {
            LigamentMode::Off => &[false],
            LigamentMode::On => &[true],
            LigamentMode::Both => &[false, true],
        }
    }
}

impl FromStr for LigamentMode {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "off" => Ok(LigamentMode::Off),
            "on" => Ok(LigamentMode::On),
            "both" => Ok(LigamentMode::Both),
            _ => Err(format!("`{s}`: write off, on or both")),
        }
    }
}
