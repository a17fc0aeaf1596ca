//! Names of the four knee forces the models compute.

use serde::{Deserialize, Serialize};

/// One of the four forces of the analytical-kinetical model (Fekete 2013 thesis §3.3.4), each
/// reported per body weight (BW).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Force {
    /// Quadriceps tendon force `Fq` (Eq. 3.9).
    Quadriceps,
    /// Patellar tendon force `Fpt` (Eq. 3.3).
    PatellarTendon,
    /// Patellofemoral compression force `Fpf` (Eq. 3.12).
    Patellofemoral,
    /// Tibiofemoral compression force `Ftf` (Eq. 3.7).
    Tibiofemoral,
}

impl Force {
    /// All four, in the order of the CSV columns (`fq, fpt, fpf, ftf`).
    pub const ALL: [Force; 4] = [
        Force::Quadriceps,
        Force::PatellarTendon,
        Force::Patellofemoral,
        Force::Tibiofemoral,
    ];

    /// Short ASCII name (`fq`, `fpt`, `fpf`, `ftf`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Force::Quadriceps => "fq",
            Force::PatellarTendon => "fpt",
            Force::Patellofemoral => "fpf",
            Force::Tibiofemoral => "ftf",
        }
    }

    /// Thesis symbol (`Fq`, `Fpt`, `Fpf`, `Ftf`).
    #[must_use]
    pub fn symbol(self) -> &'static str {
        match self {
            Force::Quadriceps => "Fq",
            Force::PatellarTendon => "Fpt",
            Force::Patellofemoral => "Fpf",
            Force::Tibiofemoral => "Ftf",
        }
    }

    /// Long English name.
    #[must_use]
    pub fn description(self) -> &'static str {
        match self {
            Force::Quadriceps => "quadriceps tendon force",
            Force::PatellarTendon => "patellar tendon force",
            Force::Patellofemoral => "patellofemoral compression force",
            Force::Tibiofemoral => "tibiofemoral compression force",
        }
    }
}

impl std::fmt::Display for Force {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.symbol())
    }
}
