//! [`SquatSettings`]: every parameter of the squat, with the thesis's values as defaults.
//!
//! Field names carry their units (they are the TOML/CLI boundary); [`SquatSettings::validate`]
//! checks ranges and the simulation converts to SI.

use serde::{Deserialize, Serialize};

use kneesim_contact::ElasticFoundationSettings;

use crate::setting_range::{SettingRange, check_ranges};
use crate::{ContactModel, Drive, HealthSettings, LigamentChoice, SolverSettings, SquatError};

/// All settings of a squat run (thesis values by default, docs/model.md §1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SquatSettings {
    /// How the knee is driven. (default: `Drive::Controlled`, 50 °/s to 120°)
    pub drive: Drive,
    /// Articular contact model: `"elastic-foundation"`, the compliant contact of
    /// `kneesim-contact`, or `"rapier"`, rapier's rigid contact (the reference).
    /// (default: `"elastic-foundation"`)
    pub contact: ContactModel,
    /// Discretisation and damping of the elastic-foundation contact. (default: `ElasticFoundationSettings::default()`)
    pub elastic_foundation: ElasticFoundationSettings,
    /// Body weight (N); `None` uses the prosthesis's anthropometry (800 N by default). (default: `None`)
    pub body_weight_n: Option<f64>,
    /// Duration of the STEP ramp of the load (s); thesis 0.03. (default: 0.03 s)
    pub load_ramp_s: f64,
    /// Quadriceps (rectus femoris) stiffness (N/mm); thesis 40 (literature 15–83). (default: 40 N/mm)
    pub quadriceps_stiffness_n_per_mm: f64,
    /// Damping of all tendons and ligaments (N·s/mm); thesis 0.15. (default: 0.15 N·s/mm)
    pub tendon_damping_ns_per_mm: f64,
    /// Which ligaments to model: `"none"` (the thesis's model), `"collaterals"` (thesis
    /// 4.2.2.1) or `"full"` (the prosthesis's `[ligaments]` bundles) (default: `"none"`).
    pub ligaments: LigamentChoice,
    /// Medial collateral ligament stiffness (N/mm); thesis 134. (default: 134 N/mm)
    pub mcl_stiffness_n_per_mm: f64,
    /// Lateral collateral ligament stiffness (N/mm); thesis 114. (default: 114 N/mm)
    pub lcl_stiffness_n_per_mm: f64,
    /// Static Coulomb friction coefficient; thesis 0.003. (default: 0.003)
    pub static_friction: f64,
    /// Dynamic Coulomb friction coefficient; thesis 0.001. (default: 0.001)
    pub dynamic_friction: f64,
    /// Stiction transition speed `v_s` of both friction laws (m/s), with the friction
    /// transition speed fixed at `2·v_s`. The compliant contact (`CoulombFriction`): µ rises
    /// from 0 at rest to `static_friction` at `v_s` (a stiff viscous stiction) and falls to
    /// `dynamic_friction` at `2·v_s`. Rapier's rigid contact (`ContactHook`): µ is
    /// `static_friction` from rest up to `v_s` and falls to `dynamic_friction` at `2·v_s`.
    /// Both blend with ADAMS's cubic STEP (docs/model.md §Contact). (default: 1e-3 m/s)
    pub stiction_velocity_m_s: f64,
    /// Apply gravity to the segment masses (off by default: the 800 N load stands for the
    /// body weight above the knee). (default: `false`)
    pub gravity: bool,
    /// Initial flexion (°); thesis 20. (default: 20°)
    pub initial_flexion_deg: f64,
    /// Record every this many steps. (default: 1)
    pub record_every: usize,
    /// Stop after this much simulated time whatever happens (s); a run it ends before the
    /// drive's final flexion (or the load-driven duration) is reported as stopped
    /// ([`RunSummary::cut_short`](crate::RunSummary::cut_short)). (default: 10 s)
    pub max_time_s: f64,
    /// Rapier settings. (default: `SolverSettings::default()`)
    pub solver: SolverSettings,
    /// Health limits. (default: `HealthSettings::default()`)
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
            ligaments: LigamentChoice::None,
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

/// Upper bound of `solver.solver_iterations` and `solver.pgs_iterations` (defaults 8 and 3):
/// 10⁹ hung a run without a progress line.
const MAX_SOLVER_ITERATIONS: f64 = 1000.0;

/// Most samples a run may record over `max_time_s` (about 1–2 kB each in memory; the default
/// squat records 8 678): `solver.dt_s = 1e-6` with `record_every = 1` would record 10⁷ and ran
/// out of memory.
pub const MAX_RECORDED_SAMPLES: f64 = 1e6;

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
        check_ranges(&self.solver.ranges())?;
        check_ranges(&self.health.ranges())?;
        check_ranges(&self.drive.ranges(self.initial_flexion_deg))?;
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
        for (name, n) in [
            ("solver.solver_iterations", self.solver.solver_iterations),
            ("solver.pgs_iterations", self.solver.pgs_iterations),
        ] {
            check_ranges(&[(name, n as f64, 1.0, MAX_SOLVER_ITERATIONS)])?;
        }
        self.check_recording()
    }

    /// The recording must resolve the squat and fit in memory: a sample at least every tenth
    /// of `max_time_s` and, in a controlled descent, every degree of flexion
    /// (`record_every · dt_s · flexion_rate_deg_s ≤ 1°`); at most [`MAX_RECORDED_SAMPLES`]
    /// samples over `max_time_s`.
    fn check_recording(&self) -> Result<(), SquatError> {
        let dt = self.solver.dt_s;
        let mut longest_s = self.max_time_s / 10.0;
        if let Drive::Controlled {
            flexion_rate_deg_s, ..
        } = self.drive
        {
            longest_s = longest_s.min(1.0 / flexion_rate_deg_s);
        }
        let fewest = (self.max_time_s / (dt * MAX_RECORDED_SAMPLES))
            .ceil()
            .max(1.0);
        let most = (longest_s / dt).floor();
        check_ranges(&[("record_every", self.record_every as f64, fewest, most)])
    }

    /// (name, value, min, max) of the top-level settings.
    fn top_level_ranges(&self) -> Vec<SettingRange> {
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
