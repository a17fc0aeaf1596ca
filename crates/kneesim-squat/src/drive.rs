//! [`Drive`]: how the knee is driven through the squat.

use serde::{Deserialize, Serialize};

use crate::setting_range::SettingRange;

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
        /// Flexion rate of the descent (°/s). (default: 50 °/s)
        flexion_rate_deg_s: f64,
        /// Flexion at which the run stops (°). (default: 120°)
        final_flexion_deg: f64,
        /// Hold at the initial flexion after the load ramp (s). (default: 0.15 s)
        settle_s: f64,
        /// Proportional gain Kp: rest-length change per degree of flexion error (mm/°).
        /// (default: 4 mm/°)
        gain_mm_per_deg: f64,
        /// Integral time Ti (s). (default: 0.2 s)
        integral_time_s: f64,
        /// Derivative time Td (s). (default: 0.02 s)
        derivative_time_s: f64,
        /// Cut-off of the first-order low-pass filter on the measured flexion rate that the
        /// derivative term uses (Hz); it keeps the contact's high-frequency rocking out of the
        /// command. Optional in TOML. (default: 20 Hz)
        #[serde(default = "Drive::default_derivative_filter_hz")]
        derivative_filter_hz: f64,
    },
}

impl Drive {
    /// Default cut-off of the flexion-rate filter of the derivative term (Hz).
    pub const DEFAULT_DERIVATIVE_FILTER_HZ: f64 = 20.0;

    /// The default controlled descent, stopping at `final_flexion_deg` (°) after holding the
    /// initial flexion for `settle_s` (s) once the load is on; every other field its default.
    pub fn controlled_to(final_flexion_deg: f64, settle_s: f64) -> Self {
        let mut drive = Self::default();
        if let Drive::Controlled {
            final_flexion_deg: f,
            settle_s: s,
            ..
        } = &mut drive
        {
            (*f, *s) = (final_flexion_deg, settle_s);
        }
        drive
    }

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

impl Drive {
    /// (name, value, min, max) of `[drive]`; the final flexion may not be below
    /// `initial_flexion_deg`.
    pub(crate) fn ranges(&self, initial_flexion_deg: f64) -> Vec<SettingRange> {
        match *self {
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
                    initial_flexion_deg,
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
