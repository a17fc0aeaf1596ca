//! [`Blankevoort1991Ligament`]: the force law of OpenSim's `Blankevoort1991Ligament`.

use serde::{Deserialize, Serialize};

/// OpenSim's default transition (toe) strain ε_t.
pub const DEFAULT_TRANSITION_STRAIN: f64 = 0.06;

/// OpenSim's default damping coefficient c (N per unit strain rate, i.e. N·s).
pub const DEFAULT_DAMPING_COEFFICIENT: f64 = 0.003;

/// Strain over which the damping is phased in from zero (OpenSim: a smooth step on
/// 0 ≤ ε ≤ 0.01).
pub const DAMPING_PHASE_IN_STRAIN: f64 = 0.01;

/// Tension-only ligament with a quadratic toe region (Blankevoort & Huiskes 1991,
/// *Ligament-bone interaction in a three-dimensional model of the knee*, J. Biomech. Eng.
/// 113:263–269), exactly as OpenSim 4's `Blankevoort1991Ligament` computes it (Smith et al.
/// 2016, J. Knee Surg. 29:99–106).
///
/// With length `l` and lengthening speed `dl/dt` (m, m/s), slack length `l0`, strain
/// `ε = l/l0 − 1`, strain rate `ε̇ = (dl/dt)/l0`, linear stiffness `k` (N per unit strain),
/// transition strain `ε_t` and damping coefficient `c` (N per unit strain rate):
///
/// ```text
/// f_spring  = 0                               ε ≤ 0
///           = ½ (k / ε_t) ε²                  0 < ε < ε_t
///           = k (ε − ε_t / 2)                 ε ≥ ε_t
/// f_damping = c · ε̇ · step(ε / 0.01)          ε > 0 and ε̇ > 0, else 0
/// f         = max(0, f_spring + f_damping)
/// ```
///
/// `step(u) = u³(10 − 15u + 6u²)` clamped to [0, 1] (SimTK's `Function::Step`) phases the
/// damping in over the first 1 % of strain. The spring force is continuous with a continuous
/// slope at ε_t; beyond it `df/dl = k/l0`.
///
/// ```
/// use kneesim_ligament::Blankevoort1991Ligament;
/// let law = Blankevoort1991Ligament::new(0.03, 2000.0); // l0 = 30 mm, k = 2000 N
/// assert_eq!(law.tension(0.029, 0.0), 0.0); // slack
/// // ε = 0.1 > ε_t = 0.06: 2000·(0.1 − 0.03) = 140 N
/// assert!((law.tension(0.033, 0.0) - 140.0).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Blankevoort1991Ligament {
    /// Slack length l0 (m): the length at which the ligament starts to carry tension.
    pub slack_length_m: f64,
    /// Linear stiffness k (N per unit strain): the slope of force against strain beyond ε_t.
    pub linear_stiffness_n: f64,
    /// Transition strain ε_t where the toe region ends (default: 0.06, OpenSim's).
    pub transition_strain: f64,
    /// Damping coefficient c (N per unit strain rate, N·s; default: 0.003, OpenSim's).
    pub damping_coefficient_ns: f64,
}

/// The forces of a [`Blankevoort1991Ligament`] at one length and speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LigamentTension {
    /// Strain ε = l/l0 − 1 (dimensionless; negative when slack).
    pub strain: f64,
    /// Spring part of the force (N).
    pub spring_n: f64,
    /// Damping part of the force (N).
    pub damping_n: f64,
    /// Total tension, never negative (N).
    pub total_n: f64,
}

impl Blankevoort1991Ligament {
    /// A ligament of slack length `slack_length_m` (m) and linear stiffness
    /// `linear_stiffness_n` (N per unit strain) with OpenSim's default transition strain and
    /// damping.
    pub fn new(slack_length_m: f64, linear_stiffness_n: f64) -> Self {
        Self {
            slack_length_m,
            linear_stiffness_n,
            transition_strain: DEFAULT_TRANSITION_STRAIN,
            damping_coefficient_ns: DEFAULT_DAMPING_COEFFICIENT,
        }
    }

    /// A ligament of stiffness `k_n_per_m` (N/m beyond the toe, as the thesis gives it) at
    /// slack length `slack_length_m` (m), damped by `damping_ns_per_m` (N·s/m of lengthening
    /// speed): `k = k_n_per_m·l0` and `c = damping_ns_per_m·l0`.
    pub fn from_stiffness(k_n_per_m: f64, slack_length_m: f64, damping_ns_per_m: f64) -> Self {
        Self {
            slack_length_m,
            linear_stiffness_n: k_n_per_m * slack_length_m,
            transition_strain: DEFAULT_TRANSITION_STRAIN,
            damping_coefficient_ns: damping_ns_per_m * slack_length_m,
        }
    }

    /// The slack length that gives strain `reference_strain` at length `reference_length_m`
    /// (m): `l0 = l_ref/(1 + ε_ref)`, OpenSim's `setSlackLengthFromReferenceStrain`.
    pub fn slack_length_from_reference_strain(
        reference_length_m: f64,
        reference_strain: f64,
    ) -> f64 {
        reference_length_m / (1.0 + reference_strain)
    }

    /// The spring force (N) at strain `strain`.
    pub fn spring_force(&self, strain: f64) -> f64 {
        let (k, et) = (self.linear_stiffness_n, self.transition_strain);
        if strain <= 0.0 {
            0.0
        } else if strain < et {
            0.5 * k / et * strain * strain
        } else {
            k * (strain - 0.5 * et)
        }
    }

    /// Strain, spring, damping and total force at length `length_m` (m) lengthening at
    /// `lengthening_speed_m_s` (m/s).
    pub fn evaluate(&self, length_m: f64, lengthening_speed_m_s: f64) -> LigamentTension {
        let l0 = self.slack_length_m;
        let strain = length_m / l0 - 1.0;
        let strain_rate = lengthening_speed_m_s / l0;
        let spring_n = self.spring_force(strain);
        let damping_n = if strain > 0.0 && strain_rate > 0.0 {
            self.damping_coefficient_ns
                * strain_rate
                * smooth_step(strain / DAMPING_PHASE_IN_STRAIN)
        } else {
            0.0
        };
        LigamentTension {
            strain,
            spring_n,
            damping_n,
            total_n: (spring_n + damping_n).max(0.0),
        }
    }

    /// Total tension (N) at length `length_m` (m) lengthening at `lengthening_speed_m_s` (m/s).
    pub fn tension(&self, length_m: f64, lengthening_speed_m_s: f64) -> f64 {
        self.evaluate(length_m, lengthening_speed_m_s).total_n
    }

    /// Elastic energy stored (J) at strain `strain` (OpenSim's `computePotentialEnergy`).
    pub fn potential_energy_j(&self, strain: f64) -> f64 {
        let (k, et, l0) = (
            self.linear_stiffness_n,
            self.transition_strain,
            self.slack_length_m,
        );
        if strain <= 0.0 {
            0.0
        } else if strain < et {
            k * l0 / (6.0 * et) * strain.powi(3)
        } else {
            k * l0 * et * et / 6.0 + 0.5 * k * l0 * strain * (strain - et)
        }
    }
}

/// SimTK's smooth step `u³(10 − 15u + 6u²)` on [0, 1], 0 below and 1 above.
fn smooth_step(u: f64) -> f64 {
    if u <= 0.0 {
        0.0
    } else if u >= 1.0 {
        1.0
    } else {
        u * u * u * (10.0 + u * (6.0 * u - 15.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> Blankevoort1991Ligament {
        Blankevoort1991Ligament {
            slack_length_m: 0.1,
            linear_stiffness_n: 1000.0,
            transition_strain: 0.06,
            damping_coefficient_ns: 2.0,
        }
    }

    #[test]
    fn slack_toe_and_linear_regions_at_rest() {
        let lig = law();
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

    #[test]
    fn damping_acts_on_lengthening_only_and_phases_in_over_one_percent_strain() {
        let lig = law();
        // ε = 0.03 (phase-in complete), 0.05 m/s → ε̇ = 0.5/s: c·ε̇ = 1 N on top of 7.5 N.
        let t = lig.evaluate(0.103, 0.05);
        assert!((t.damping_n - 1.0).abs() < 1e-12);
        assert!((t.total_n - 8.5).abs() < 1e-9);
        // Shortening: no damping at all (OpenSim drops it), so the spring force alone.
        assert!((lig.tension(0.103, -0.05) - 7.5).abs() < 1e-9);
        // ε = 0.005: step(0.5) = 0.5 exactly, so half of c·ε̇.
        let t = lig.evaluate(0.1005, 0.05);
        assert!((t.damping_n - 0.5).abs() < 1e-12);
        // Slack: nothing, whatever the speed.
        assert_eq!(lig.tension(0.0999, 10.0), 0.0);
    }

    #[test]
    fn slack_length_from_reference_strain_gives_that_strain_back() {
        let l0 = Blankevoort1991Ligament::slack_length_from_reference_strain(0.042, 0.05);
        assert!((l0 - 0.04).abs() < 1e-15);
        let lig = Blankevoort1991Ligament::new(l0, 1000.0);
        assert!((lig.evaluate(0.042, 0.0).strain - 0.05).abs() < 1e-12);
    }

    #[test]
    fn energy_is_the_integral_of_the_spring_force() {
        let lig = law();
        // Trapezoidal ∫ f dl from slack to ε = 0.15 (l = 0.115) against the closed form.
        let n = 20_000;
        let (a, b) = (0.1, 0.115);
        let h = (b - a) / n as f64;
        let f = |l: f64| lig.spring_force(l / 0.1 - 1.0);
        let integral: f64 = (0..n)
            .map(|i| 0.5 * h * (f(a + i as f64 * h) + f(a + (i + 1) as f64 * h)))
            .sum();
        assert!((integral - lig.potential_energy_j(0.15)).abs() < 1e-7);
    }

    #[test]
    fn from_stiffness_is_k_times_l0() {
        let lig = Blankevoort1991Ligament::from_stiffness(134e3, 0.05, 150.0);
        assert!((lig.linear_stiffness_n - 6700.0).abs() < 1e-9);
        assert!((lig.damping_coefficient_ns - 7.5).abs() < 1e-12);
    }
}
