//! [`Units`]: the length unit of an input file.

use serde::{Deserialize, Serialize};

/// Length unit of the coordinates in an input file (STL or manifest landmarks).
///
/// Everything inside kneesim is in metres; this is the boundary conversion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    /// Millimetres (the default: CAD and scanner output).
    #[default]
    Mm,
    /// Metres.
    M,
}

impl Units {
    /// Factor converting a coordinate in this unit to metres.
    pub fn to_metres(self) -> f64 {
        match self {
            Units::Mm => 1e-3,
            Units::M => 1.0,
        }
    }

    /// The unit's name as written in a manifest.
    pub fn name(self) -> &'static str {
        match self {
            Units::Mm => "mm",
            Units::M => "m",
        }
    }
}
