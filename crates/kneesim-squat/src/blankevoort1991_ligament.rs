//! [`Blankevoort1991Ligament`]: the ligament model of OpenSim's `Blankevoort1991Ligament`.

use serde::{Deserialize, Serialize};

/// Tension-only ligament with a quadratic toe region (Blankevoort & Huiskes 1991, *Ligament-bone
/// interaction in a three-dimensional model of the knee*, J. Biomech. Eng. 113:263–269; as
/// implemented by OpenSim's `Blankevoort1991Ligament`). With strain `ε = (l − l0)/l0`, toe
/// strain `ε_t`, linear stiffness `k` (N per unit strain) and damping `c` (N·s/m):
///
/// ```text
/// f_spring = 0                      ε ≤ 0
///          = ½ (k / ε_t) ε²         0 < ε < ε_t
///          = k (ε − ε_t / 2)        ε ≥ ε_t
/// f        = max(0, f_spring + c · dl/dt)   while ε > 0, else 0
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Blankevoort1991Ligament {
    /// Slack length l0 (m).
    pub slack_length: f64,
    /// Linear stiffness k (N per unit strain).
    pub linear_stiffness: f64,
    /// Transition (toe) strain ε_t; OpenSim's default 0.06.
    pub transition_strain: f64,
    /// Damping c (N·s/m).
    pub damping: f64,
}

impl Blankevoort1991Ligament {
    /// A ligament of stiffness `k_n_per_m` (N/m, as the thesis gives it) at slack length
    /// `slack_length` (m): the linear stiffness per unit strain is `k·l0`.
    pub fn from_stiffness(k_n_per_m: f64, slack_length: f64, damping: f64) -> Self {
        Self {
            slack_length,
            linear_stiffness: k_n_per_m * slack_length,
            transition_strain: 0.06,
            damping,
        }
    }

    /// Tension (N) at length `l` (m) lengthening at `rate` (m/s).
    pub fn tension(&self, l: f64, rate: f64) -> f64 {
        let e = (l - self.slack_length) / self.slack_length;
        if e <= 0.0 {
            return 0.0;
        }
        let et = self.transition_strain;
        let spring = if e < et {
            0.5 * self.linear_stiffness / et * e * e
        } else {
            self.linear_stiffness * (e - 0.5 * et)
        };
        (spring + self.damping * rate).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slack_toe_and_linear_regions() {
        let lig = Blankevoort1991Ligament {
            slack_length: 0.1,
            linear_stiffness: 1000.0,
            transition_strain: 0.06,
            damping: 0.0,
        };
        assert_eq!(lig.tension(0.099, 0.0), 0.0);
        // ε = 0.03: ½·(1000/0.06)·0.0009 = 7.5 N.
        assert!((lig.tension(0.103, 0.0) - 7.5).abs() < 1e-9);
        // ε = 0.1: 1000·(0.1 − 0.03) = 70 N; continuous at ε_t: both give 30 N.
        assert!((lig.tension(0.110, 0.0) - 70.0).abs() < 1e-9);
        assert!((lig.tension(0.106 - 1e-12, 0.0) - lig.tension(0.106 + 1e-12, 0.0)).abs() < 1e-6);
        // In the linear region dF/dl = k / l0 = 10 000 N/m, i.e. F = k·Δl beyond the toe.
        let d = (lig.tension(0.1201, 0.0) - lig.tension(0.12, 0.0)) / 1e-4;
        assert!((d - 10_000.0).abs() < 1e-6);
    }
}
