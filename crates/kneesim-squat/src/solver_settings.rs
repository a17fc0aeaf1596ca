//! [`SolverSettings`]: rapier's numerical settings for the squat.

use serde::{Deserialize, Serialize};

use crate::setting_range::SettingRange;

/// Numerical settings of rapier for millimetre-scale contact between meshes. Rapier's defaults
/// are unusable here (a 2 cm prediction distance makes millions of contact manifolds); these
/// were chosen by measurement (`docs/notes/squat-simulation.md`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolverSettings {
    /// Time step (s). (default: 2.5e-4 s)
    pub dt_s: f64,
    /// Contact prediction distance (m). (default: 1e-4 m)
    pub prediction_distance_m: f64,
    /// Allowed penetration before correction (m). (default: 1e-5 m)
    pub allowed_linear_error_m: f64,
    /// Largest velocity the position correction may use (m/s). (default: 0.05 m/s)
    pub max_corrective_velocity_m_s: f64,
    /// Natural frequency of the contact constraint softness (Hz). (default: 600 Hz)
    pub contact_natural_frequency_hz: f64,
    /// Solver substeps per step (rapier's `num_solver_iterations`: the constraints are
    /// rebuilt and the bodies integrated at each). (default: 8)
    pub solver_iterations: usize,
    /// Projected Gauss–Seidel sweeps per substep (rapier's `num_internal_pgs_iterations`).
    /// Eight substeps of three sweeps (the default) solve the squat's joints closer to the
    /// fine-time-step answer than 24 substeps of one, for 54 % of rapier's instructions: on
    /// the default squat Fq at 120° reads 14.40 BW against 14.46 with 24 × 1 and 14.41 at a
    /// quarter of the time step, and the unsmoothed χ bins lie 0.009/0.007 rms from that
    /// fine run against 0.020/0.013 (`docs/notes/compliant-contact.md`, session 8). (default: 3)
    pub pgs_iterations: usize,
    /// How often the elastic-foundation contacts are evaluated and linearised afresh (s),
    /// rounded to a whole number of steps (at least one). Between two evaluations each
    /// contact joint carries the linearisation of the last one (`Q₀ − K·q`: its springs
    /// and dampers, with their coupling added, [`ContactJoint`](crate::ContactJoint)) and
    /// friction stays as it was; the recorded patches are those of the last evaluation (at
    /// most `interval − dt` old), its contact points are carried to the step's poses
    /// ([`kneesim_contact::ArticularContact::carried_point`]), the normal forces are the
    /// step's. At the
    /// default 1 ms (4 steps of 0.25 ms) the default squat's forces stay within 0.01 BW of
    /// evaluating every step and its unsmoothed χ bins within ±0.05
    /// (`docs/notes/compliant-contact.md`). Rapier's rigid contact ignores it. (default: 1e-3 s)
    pub contact_update_interval_s: f64,
    /// Merge contacts within a normal cone into at most four per manifold (faster, fewer
    /// points). (default: `true`)
    pub contact_clustering: bool,
    /// Smallest patella mass the solver is given (kg); a lighter anthropometric patella is
    /// scaled up to it, inertia with it (same radii of gyration). Mass scaling: the 0.05 kg
    /// patella between the 40 N/mm quadriceps and the rigid tendon has a natural frequency
    /// near 1/dt and is not resolved at dt = 1 ms; at quasi-static speeds the patella's
    /// inertial force (m·a ≈ 3 kg × 0.05 m/s²) is negligible next to its kN loads. What a
    /// lighter patella changes is a time-step error. With 24 solver substeps of one sweep, on
    /// the default squat Fq at 120° reads 14.46 / 14.67 / 15.48 BW for 3 / 1 / 0.3 kg at
    /// dt = 0.25 ms, and the spread halves with each halving of dt (14.41 / 14.47 / 14.64 at
    /// 62.5 µs); extrapolated to dt → 0 the three agree within 0.3 % (14.37–14.41), and the
    /// squat's mean χ_path within 0.13 %. With the default 8 × 3 at 0.25 ms, 1 kg gives the
    /// forces of 3 kg within 0.1 % (Fq 14.41 against 14.40), but 0.3 kg is not resolved (Ftf
    /// 10.5 against 8.8 BW at 120°) and 0.1 kg stops at 119.7° (`docs/notes/compliant-contact.md`,
    /// session 8). The 0.05 kg patella stops in every setting tried (37.6° at 0.25 ms, 58.1° at
    /// 62.5 µs, 43.2° with 8 × 3). (default: 3 kg)
    pub patella_min_mass_kg: f64,
    /// Angular velocity damping of the patella (1/s; rapier's `angular_damping`). A dome
    /// touching the groove at one point can rock about it; on the posterior-stabilised
    /// stand-in the patella spins up to 180 rad/s within 0.1 s without damping, while 500/s
    /// lets the run reach 83° (damping torque ≈ 1 % of the tendon torques at 1 rad/s). Off by
    /// default: on the default prosthesis 500/s stops the run at 99° instead of 117°. (default: 0 /s)
    pub patella_angular_damping_per_s: f64,
}

impl SolverSettings {
    /// Steps from one evaluation of the compliant contacts to the next: the update interval in
    /// whole steps, at least one.
    pub fn contact_update_steps(&self) -> usize {
        let steps = (self.contact_update_interval_s / self.dt_s).round();
        if steps >= 1.0 { steps as usize } else { 1 }
    }
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            dt_s: 2.5e-4,
            prediction_distance_m: 1e-4,
            allowed_linear_error_m: 1e-5,
            max_corrective_velocity_m_s: 0.05,
            contact_natural_frequency_hz: 600.0,
            solver_iterations: 8,
            pgs_iterations: 3,
            contact_update_interval_s: 1e-3,
            contact_clustering: true,
            patella_min_mass_kg: 3.0,
            patella_angular_damping_per_s: 0.0,
        }
    }
}

impl SolverSettings {
    /// (name, value, min, max) of `[solver]`.
    pub(crate) fn ranges(&self) -> Vec<SettingRange> {
        let s = self;
        vec![
            ("solver.dt_s", s.dt_s, 1e-6, 1e-2),
            (
                "solver.contact_update_interval_s",
                s.contact_update_interval_s,
                0.0,
                0.1,
            ),
            (
                "solver.prediction_distance_m",
                s.prediction_distance_m,
                0.0,
                0.01,
            ),
            (
                "solver.patella_min_mass_kg",
                s.patella_min_mass_kg,
                0.0,
                100.0,
            ),
            (
                "solver.allowed_linear_error_m",
                s.allowed_linear_error_m,
                0.0,
                0.01,
            ),
            (
                "solver.max_corrective_velocity_m_s",
                s.max_corrective_velocity_m_s,
                0.0,
                100.0,
            ),
            (
                "solver.contact_natural_frequency_hz",
                s.contact_natural_frequency_hz,
                1e-3,
                1e6,
            ),
            (
                "solver.patella_angular_damping_per_s",
                s.patella_angular_damping_per_s,
                0.0,
                1e6,
            ),
        ]
    }
}
