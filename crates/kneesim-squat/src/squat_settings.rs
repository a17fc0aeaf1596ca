//! [`SquatSettings`]: every parameter of the squat, with the thesis's values as defaults.
//!
//! Field names carry their units (they are the TOML/CLI boundary); [`SquatSettings::validate`]
//! checks ranges and the simulation converts to SI.

use serde::{Deserialize, Serialize};

use kneesim_contact::ElasticFoundationSettings;

use crate::{ContactModel, SquatError};

/// How the knee is driven through the squat.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "mode", deny_unknown_fields)]
pub enum Drive {
    /// The thesis's literal setting: the ramped body weight flexes the knee against a
    /// quadriceps spring of fixed rest length (the length at the seated pose less
    /// `preload_n` / k). Runs for `duration_s`.
    LoadDriven {
        /// Simulated duration (s).
        duration_s: f64,
        /// Initial quadriceps tension (N) built into the rest length.
        preload_n: f64,
    },
    /// A knee-rig style controlled descent (the default): the full body-weight load stays on
    /// while the quadriceps rest length is paid out by a PID controller that makes the flexion
    /// follow a ramp at `flexion_rate_deg_s` from the initial to `final_flexion_deg`, after
    /// holding the initial flexion for `settle_s` once the load is on. The rest length is
    /// `l₀ − F₀·ramp(t)/k + u`, `F₀` the virtual-work estimate of the initial quadriceps
    /// tension, and `u` an incremental PID on the flexion error `e`:
    /// `du = Kp·s·(de + e·dt/Ti + Td·dė)`, gain-scheduled by `s = max(1, F_q/F₀)` because the
    /// load's destabilising moment grows with the forces in the knee. The proportional term
    /// makes the quadriceps stiffer than that moment (a 40 N/mm spring alone lets the loaded
    /// knee collapse). Defaults Kp = 4 mm/°, Ti = 0.2 s, Td = 0.02 s on the flexion rate
    /// low-pass filtered at 20 Hz: without the derivative term the descent rate swung between
    /// 10 and 90 °/s at about 7 Hz (the leg on the quadriceps spring) and the forces by ±15 %;
    /// with it the rate is 50 ± 4.6 °/s (default stand-in, rapier contact). The unfiltered
    /// derivative fed a 125 Hz rocking of the femur in its dish (3 mm of centre-of-pressure
    /// travel with Td = 0.05 s, 0.3 mm without), and Kp = 10 mm/° made the compliant contact
    /// unstable.
    Controlled {
        /// Flexion rate of the descent (°/s).
        flexion_rate_deg_s: f64,
        /// Flexion at which the run stops (°).
        final_flexion_deg: f64,
        /// Hold at the initial flexion after the load ramp (s).
        settle_s: f64,
        /// Proportional gain Kp: rest-length change per degree of flexion error (mm/°).
        gain_mm_per_deg: f64,
        /// Integral time Ti (s).
        integral_time_s: f64,
        /// Derivative time Td (s).
        derivative_time_s: f64,
        /// Cut-off of the first-order low-pass filter on the measured flexion rate that the
        /// derivative term uses (Hz); it keeps the contact's high-frequency rocking out of the
        /// command. Optional in TOML (default 20 Hz).
        #[serde(default = "Drive::default_derivative_filter_hz")]
        derivative_filter_hz: f64,
    },
}

impl Drive {
    /// Default cut-off of the flexion-rate filter of the derivative term (Hz).
    pub const DEFAULT_DERIVATIVE_FILTER_HZ: f64 = 20.0;

    fn default_derivative_filter_hz() -> f64 {
        Self::DEFAULT_DERIVATIVE_FILTER_HZ
    }
}

impl Default for Drive {
    fn default() -> Self {
        Drive::Controlled {
            flexion_rate_deg_s: 50.0,
            final_flexion_deg: 120.0,
            settle_s: 0.15,
            gain_mm_per_deg: 4.0,
            integral_time_s: 0.2,
            derivative_time_s: 0.02,
            derivative_filter_hz: Drive::DEFAULT_DERIVATIVE_FILTER_HZ,
        }
    }
}

/// Numerical settings of rapier for millimetre-scale contact between meshes. Rapier's defaults
/// are unusable here (a 2 cm prediction distance makes millions of contact manifolds); these
/// were chosen by measurement (`docs/notes/squat-simulation.md`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolverSettings {
    /// Time step (s).
    pub dt_s: f64,
    /// Contact prediction distance (m).
    pub prediction_distance_m: f64,
    /// Allowed penetration before correction (m).
    pub allowed_linear_error_m: f64,
    /// Largest velocity the position correction may use (m/s).
    pub max_corrective_velocity_m_s: f64,
    /// Natural frequency of the contact constraint softness (Hz).
    pub contact_natural_frequency_hz: f64,
    /// Solver substeps per step (rapier's `num_solver_iterations`: the constraints are
    /// rebuilt and the bodies integrated at each).
    pub solver_iterations: usize,
    /// Projected Gauss–Seidel sweeps per substep (rapier's `num_internal_pgs_iterations`).
    /// Eight substeps of three sweeps (the default) solve the squat's joints closer to the
    /// fine-time-step answer than 24 substeps of one, for 54 % of rapier's instructions: on
    /// the default squat Fq at 120° reads 14.40 BW against 14.46 with 24 × 1 and 14.41 at a
    /// quarter of the time step, and the unsmoothed χ bins lie 0.009/0.007 rms from that
    /// fine run against 0.020/0.013 (`docs/notes/compliant-contact.md`, session 8).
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
    /// (`docs/notes/compliant-contact.md`). Rapier's rigid contact ignores it.
    pub contact_update_interval_s: f64,
    /// Merge contacts within a normal cone into at most four per manifold (faster, fewer
    /// points).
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
    /// 62.5 µs, 43.2° with 8 × 3).
    pub patella_min_mass_kg: f64,
    /// Angular velocity damping of the patella (1/s; rapier's `angular_damping`). A dome
    /// touching the groove at one point can rock about it; on the posterior-stabilised
    /// stand-in the patella spins up to 180 rad/s within 0.1 s without damping, while 500/s
    /// lets the run reach 83° (damping torque ≈ 1 % of the tendon torques at 1 rad/s). Off by
    /// default: on the default prosthesis 500/s stops the run at 99° instead of 117°.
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

/// Limits beyond which the run stops with a [`SquatError::Unhealthy`] instead of producing
/// wrong numbers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HealthSettings {
    /// Largest tolerated femur–tibia or femur–patella penetration of rapier's rigid contact
    /// (m).
    pub max_penetration_m: f64,
    /// Largest compression of the elastic layer of the compliant contact at any surface
    /// element (m): beyond half the default 5 mm layer the foundation law no longer describes
    /// the material (its pressure there is hundreds of MPa, far beyond UHMWPE's yield).
    pub max_compliant_depth_m: f64,
    /// A condyle (or the patella) may carry no load for at most this long (s) once the load
    /// is on.
    pub max_contact_loss_s: f64,
    /// Largest medio-lateral offset of the patella from the femoral mid-plane (m).
    pub max_patella_offset_m: f64,
    /// Kinetic energy may not exceed this fraction of the work done by the load plus 1 J.
    pub max_kinetic_to_work: f64,
    /// In a controlled descent, the flexion rate averaged over 10 ms may not exceed this
    /// multiple of the drive's rate: a knee that collapses faster than the contact-loss window
    /// would otherwise read as a complete run.
    pub max_flexion_rate_ratio: f64,
}

impl Default for HealthSettings {
    fn default() -> Self {
        Self {
            max_penetration_m: 5e-4,
            max_compliant_depth_m: 2.5e-3,
            max_contact_loss_s: 0.05,
            max_patella_offset_m: 0.015,
            max_kinetic_to_work: 0.5,
            max_flexion_rate_ratio: 4.0,
        }
    }
}

/// All settings of a squat run (thesis values by default, docs/model.md §1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SquatSettings {
    /// How the knee is driven.
    pub drive: Drive,
    /// Articular contact model (`"rapier"`, rapier's rigid contact, by default;
    /// `"elastic-foundation"` for the compliant contact).
    pub contact: ContactModel,
    /// Discretisation and damping of the elastic-foundation contact.
    pub elastic_foundation: ElasticFoundationSettings,
    /// Body weight (N); `None` uses the prosthesis's anthropometry (800 N by default).
    pub body_weight_n: Option<f64>,
    /// Duration of the STEP ramp of the load (s); thesis 0.03.
    pub load_ramp_s: f64,
    /// Quadriceps (rectus femoris) stiffness (N/mm); thesis 40 (literature 15–83).
    pub quadriceps_stiffness_n_per_mm: f64,
    /// Damping of all tendons and ligaments (N·s/mm); thesis 0.15.
    pub tendon_damping_ns_per_mm: f64,
    /// Model the collateral ligaments (thesis 4.2.2.1).
    pub ligaments: bool,
    /// Medial collateral ligament stiffness (N/mm); thesis 134.
    pub mcl_stiffness_n_per_mm: f64,
    /// Lateral collateral ligament stiffness (N/mm); thesis 114.
    pub lcl_stiffness_n_per_mm: f64,
    /// Static Coulomb friction coefficient; thesis 0.003.
    pub static_friction: f64,
    /// Dynamic Coulomb friction coefficient; thesis 0.001.
    pub dynamic_friction: f64,
    /// Slip speed over which friction blends from static to dynamic (m/s).
    pub stiction_velocity_m_s: f64,
    /// Apply gravity to the segment masses (off by default: the 800 N load stands for the
    /// body weight above the knee).
    pub gravity: bool,
    /// Initial flexion (°); thesis 20.
    pub initial_flexion_deg: f64,
    /// Record every this many steps.
    pub record_every: usize,
    /// Stop after this much simulated time whatever happens (s).
    pub max_time_s: f64,
    /// Rapier settings.
    pub solver: SolverSettings,
    /// Health limits.
    pub health: HealthSettings,
}

impl Default for SquatSettings {
    fn default() -> Self {
        Self {
            drive: Drive::default(),
            contact: ContactModel::default(),
            elastic_foundation: ElasticFoundationSettings::default(),
            body_weight_n: None,
            load_ramp_s: 0.03,
            quadriceps_stiffness_n_per_mm: 40.0,
            tendon_damping_ns_per_mm: 0.15,
            ligaments: false,
            mcl_stiffness_n_per_mm: 134.0,
            lcl_stiffness_n_per_mm: 114.0,
            static_friction: 0.003,
            dynamic_friction: 0.001,
            stiction_velocity_m_s: 1e-3,
            gravity: false,
            initial_flexion_deg: 20.0,
            record_every: 1,
            max_time_s: 10.0,
            solver: SolverSettings::default(),
            health: HealthSettings::default(),
        }
    }
}

/// A setting's name, value and valid range (min, max).
type Range = (&'static str, f64, f64, f64);

/// The first setting that is not finite or outside its range.
fn check_ranges(ranges: &[Range]) -> Result<(), SquatError> {
    for &(name, value, min, max) in ranges {
        if !(value.is_finite() && value >= min && value <= max) {
            return Err(SquatError::SettingOutOfRange {
                name,
                value,
                min,
                max,
            });
        }
    }
    Ok(())
}

impl SquatSettings {
    /// Parses settings from a TOML table (a manifest's `[squat]`, or a settings file).
    /// Deserialised from the table itself (no text copy), so an error names the key path
    /// (`in \`solver\``) rather than a line of an internal copy, quotes no long value, and
    /// arrays of the wrong length are refused; an unknown key gets the nearest valid name.
    pub fn from_toml_table(table: &toml::Table) -> Result<Self, SquatError> {
        toml::Value::Table(table.clone())
            .try_into()
            .map_err(|e: toml::de::Error| {
                SquatError::Settings(kneesim_io::with_key_suggestion(e.to_string().trim_end()))
            })
    }

    /// When the descent starts (s): after the load ramp and, for the controlled drive, the hold
    /// at the initial flexion. (The load-driven knee starts flexing as the load comes on; its
    /// descent is counted from the end of the ramp, when the whole load is on.)
    pub fn descent_start_s(&self) -> f64 {
        match self.drive {
            Drive::Controlled { settle_s, .. } => self.load_ramp_s + settle_s,
            Drive::LoadDriven { .. } => self.load_ramp_s,
        }
    }

    /// Checks every value is finite and in its valid range (flexions within 0°–160°, the
    /// final one not below the initial one; stiffnesses, frictions and limits non-negative).
    ///
    /// # Errors
    /// [`SquatError::SettingOutOfRange`] naming the first bad setting and its range,
    /// [`SquatError::SettingZero`] for a zero count, or [`SquatError::Settings`] for the
    /// elastic foundation's settings.
    pub fn validate(&self) -> Result<(), SquatError> {
        check_ranges(&self.top_level_ranges())?;
        check_ranges(&self.solver_and_health_ranges())?;
        check_ranges(&self.drive_ranges())?;
        if let Some(problem) = self.elastic_foundation.problem() {
            return Err(SquatError::Settings(problem));
        }
        if self.record_every == 0 {
            return Err(SquatError::SettingZero {
                name: "record_every",
            });
        }
        if self.solver.solver_iterations == 0 {
            return Err(SquatError::SettingZero {
                name: "solver.solver_iterations",
            });
        }
        if self.solver.pgs_iterations == 0 {
            return Err(SquatError::SettingZero {
                name: "solver.pgs_iterations",
            });
        }
        Ok(())
    }

    /// (name, value, min, max) of the top-level settings.
    fn top_level_ranges(&self) -> Vec<Range> {
        let mut r = vec![
            ("load_ramp_s", self.load_ramp_s, 0.0, 10.0),
            (
                "quadriceps_stiffness_n_per_mm",
                self.quadriceps_stiffness_n_per_mm,
                1e-3,
                1e4,
            ),
            (
                "tendon_damping_ns_per_mm",
                self.tendon_damping_ns_per_mm,
                0.0,
                1e3,
            ),
            (
                "mcl_stiffness_n_per_mm",
                self.mcl_stiffness_n_per_mm,
                0.0,
                1e4,
            ),
            (
                "lcl_stiffness_n_per_mm",
                self.lcl_stiffness_n_per_mm,
                0.0,
                1e4,
            ),
            ("static_friction", self.static_friction, 0.0, 2.0),
            (
                "dynamic_friction",
                self.dynamic_friction,
                0.0,
                self.static_friction.max(0.0),
            ),
            (
                "stiction_velocity_m_s",
                self.stiction_velocity_m_s,
                1e-9,
                10.0,
            ),
            ("initial_flexion_deg", self.initial_flexion_deg, 0.0, 160.0),
            ("max_time_s", self.max_time_s, 1e-3, 1e4),
        ];
        if let Some(bw) = self.body_weight_n {
            r.insert(0, ("body_weight_n", bw, 1.0, 1e4));
        }
        r
    }

    /// (name, value, min, max) of `[solver]` and `[health]`.
    fn solver_and_health_ranges(&self) -> Vec<Range> {
        let (s, h) = (&self.solver, &self.health);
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
            ("health.max_penetration_m", h.max_penetration_m, 0.0, 0.1),
            (
                "health.max_compliant_depth_m",
                h.max_compliant_depth_m,
                0.0,
                0.1,
            ),
            ("health.max_contact_loss_s", h.max_contact_loss_s, 0.0, 1e4),
            (
                "health.max_patella_offset_m",
                h.max_patella_offset_m,
                0.0,
                1.0,
            ),
            (
                "health.max_kinetic_to_work",
                h.max_kinetic_to_work,
                0.0,
                1e6,
            ),
            (
                "health.max_flexion_rate_ratio",
                h.max_flexion_rate_ratio,
                0.0,
                1e6,
            ),
        ]
    }

    /// (name, value, min, max) of `[drive]`.
    fn drive_ranges(&self) -> Vec<Range> {
        match self.drive {
            Drive::LoadDriven {
                duration_s,
                preload_n,
            } => vec![
                ("drive.duration_s", duration_s, 1e-3, 1e4),
                ("drive.preload_n", preload_n, 0.0, 1e5),
            ],
            Drive::Controlled {
                flexion_rate_deg_s,
                final_flexion_deg,
                settle_s,
                gain_mm_per_deg,
                integral_time_s,
                derivative_time_s,
                derivative_filter_hz,
            } => vec![
                ("drive.flexion_rate_deg_s", flexion_rate_deg_s, 1e-3, 1e4),
                (
                    "drive.final_flexion_deg",
                    final_flexion_deg,
                    self.initial_flexion_deg,
                    160.0,
                ),
                ("drive.settle_s", settle_s, 0.0, 100.0),
                ("drive.gain_mm_per_deg", gain_mm_per_deg, 0.0, 1e3),
                ("drive.integral_time_s", integral_time_s, 1e-3, 1e3),
                ("drive.derivative_time_s", derivative_time_s, 0.0, 10.0),
                ("drive.derivative_filter_hz", derivative_filter_hz, 0.1, 1e5),
            ],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<SquatSettings, SquatError> {
        SquatSettings::from_toml_table(&toml::from_str(text).unwrap())
    }

    #[test]
    fn typos_in_nested_tables_are_errors_naming_the_key() {
        for (text, key) in [
            ("[solver]\ndt = 0.01", "dt"),
            ("[health]\nmax_penetration = 1.0", "max_penetration"),
            ("[elastic_foundation]\ngrid_cell = 1e-3", "grid_cell"),
            (
                "[drive]\nmode = \"controlled\"\nfinal_flexion = 60.0",
                "final_flexion",
            ),
        ] {
            let err = parse(text).unwrap_err().to_string();
            assert!(err.contains(key), "{text}: {err}");
            assert!(err.contains("did you mean"), "{text}: {err}");
        }
        // The key's path, and no quoted copy of a long value.
        let err = parse("[solver]\ndt = 0.01").unwrap_err().to_string();
        assert!(err.contains("in `solver`"), "{err}");
        let huge = format!("load_ramp_s = [{}]", vec!["1.0"; 300_000].join(","));
        let err = parse(&huge).unwrap_err().to_string();
        assert!(
            err.contains("load_ramp_s") && err.len() < 2_000,
            "{} bytes",
            err.len()
        );
        let ok = parse("contact = \"rapier\"\n[solver]\ndt_s = 1e-4").unwrap();
        assert_eq!(ok.solver.dt_s, 1e-4);
        assert_eq!(ok.contact, ContactModel::Rapier);
    }
}
