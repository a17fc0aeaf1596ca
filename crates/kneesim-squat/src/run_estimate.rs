//! [`RunEstimate`]: what a squat will cost, from its settings alone, before it is simulated.

use serde::{Deserialize, Serialize};

use crate::{Drive, SquatSettings};

/// Memory of one recorded [`Sample`](kneesim_trajectory::Sample) with three contact points
/// (bytes): three body states, four contact sets, the force elements and reactions; the
/// default squat records about three points per sample.
pub const SAMPLE_MEMORY_BYTES: f64 = 1.5e3;

/// Size of one sample in `trajectory.json` (bytes): 4.1 kB measured on the default squat
/// (35.9 MB for 8 678 samples).
pub const SAMPLE_JSON_BYTES: f64 = 4.1e3;

/// Wall time of one step of the default squat on the development machine (s): 0.1–0.15 ms
/// (`BENCHMARKS.md`); real implants with large patches take up to about 0.35 ms.
pub const DEFAULT_STEP_COST_S: f64 = 1.2e-4;

/// The cost of a squat as its settings imply it: the steps the drive's schedule needs (or
/// `max_time_s` allows, whichever is less), the samples recorded, and the memory and file
/// size they take. The squat example prints it before simulating; the settings' own check
/// ([`SquatSettings::validate`]) refuses recordings beyond
/// [`MAX_RECORDED_SAMPLES`](crate::MAX_RECORDED_SAMPLES).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunEstimate {
    /// Simulated time the run is expected to take (s): the controlled drive's schedule
    /// (`load_ramp_s + settle_s + (final − initial)/rate`) capped by `max_time_s`, or the
    /// load-driven duration capped likewise.
    pub simulated_time_s: f64,
    /// Steps of `solver.dt_s` over that time.
    pub steps: f64,
    /// Samples recorded (`steps / record_every`).
    pub samples: f64,
    /// Memory of the recorded trajectory (bytes), at [`SAMPLE_MEMORY_BYTES`] a sample.
    pub memory_bytes: f64,
    /// Size of `trajectory.json` (bytes), at [`SAMPLE_JSON_BYTES`] a sample.
    pub json_bytes: f64,
    /// Wall time at [`DEFAULT_STEP_COST_S`] a step (s), seating left out.
    pub wall_time_s: f64,
}

impl RunEstimate {
    /// The estimate for `settings`.
    ///
    /// ```
    /// use kneesim_squat::{RunEstimate, SquatSettings};
    /// let e = RunEstimate::of(&SquatSettings::default());
    /// // 0.03 s ramp + 0.15 s hold + 100° at 50 °/s = 2.18 s of 0.25 ms steps.
    /// assert!((e.simulated_time_s - 2.18).abs() < 1e-12);
    /// assert_eq!(e.steps, 8720.0);
    /// ```
    pub fn of(settings: &SquatSettings) -> Self {
        let planned = match settings.drive {
            Drive::Controlled {
                flexion_rate_deg_s,
                final_flexion_deg,
                ..
            } => {
                settings.descent_start_s()
                    + (final_flexion_deg - settings.initial_flexion_deg).max(0.0)
                        / flexion_rate_deg_s
            }
            Drive::LoadDriven { duration_s, .. } => duration_s,
        };
        let simulated_time_s = planned.min(settings.max_time_s);
        let steps = (simulated_time_s / settings.solver.dt_s).ceil();
        let samples = (steps / settings.record_every.max(1) as f64).floor();
        Self {
            simulated_time_s,
            steps,
            samples,
            memory_bytes: samples * SAMPLE_MEMORY_BYTES,
            json_bytes: samples * SAMPLE_JSON_BYTES,
            wall_time_s: steps * DEFAULT_STEP_COST_S,
        }
    }
}

impl std::fmt::Display for RunEstimate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:.2} s simulated in {:.0} steps (≈ {:.0} s at {:.2} ms a step), {:.0} samples (≈ {:.0} MB in memory, {:.0} MB of trajectory.json)",
            self.simulated_time_s,
            self.steps,
            self.wall_time_s,
            DEFAULT_STEP_COST_S * 1e3,
            self.samples,
            self.memory_bytes / 1e6,
            self.json_bytes / 1e6
        )
    }
}
