//! One number per knee force.

use serde::{Deserialize, Serialize};

use crate::Force;

/// One value for each of the four forces [`Force`] — a force per BW, a derivative, a standard
/// deviation, … (the unit is stated where the type is used).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ForceValues {
    /// Quadriceps tendon force `Fq`.
    pub fq: f64,
    /// Patellar tendon force `Fpt`.
    pub fpt: f64,
    /// Patellofemoral compression force `Fpf`.
    pub fpf: f64,
    /// Tibiofemoral compression force `Ftf`.
    pub ftf: f64,
}

impl ForceValues {
    /// The value for `force`.
    #[must_use]
    pub fn get(&self, force: Force) -> f64 {
        match force {
            Force::Quadriceps => self.fq,
            Force::PatellarTendon => self.fpt,
            Force::Patellofemoral => self.fpf,
            Force::Tibiofemoral => self.ftf,
        }
    }

    /// Sets the value for `force`.
    pub fn set(&mut self, force: Force, value: f64) {
        match force {
            Force::Quadriceps => self.fq = value,
            Force::PatellarTendon => self.fpt = value,
            Force::Patellofemoral => self.fpf = value,
            Force::Tibiofemoral => self.ftf = value,
        }
    }

    /// Builds a value set from a function of the force.
    #[must_use]
    pub fn from_fn(mut f: impl FnMut(Force) -> f64) -> Self {
        Self {
            fq: f(Force::Quadriceps),
            fpt: f(Force::PatellarTendon),
            fpf: f(Force::Patellofemoral),
            ftf: f(Force::Tibiofemoral),
        }
    }
}
