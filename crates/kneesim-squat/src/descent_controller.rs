//! [`DescentController`]: the controlled descent's quadriceps command, one call per step.

use crate::{Drive, SquatSettings};

/// The controller of [`Drive::Controlled`] (like OpenSim's `Controller::computeControls`):
/// holds the initial flexion until the descent starts, then ramps the target flexion at the
/// drive's rate to its final flexion, and pays out the quadriceps rest length by an
/// incremental PID on the flexion error, gain-scheduled by the quadriceps tension, its
/// derivative term on the low-pass-filtered flexion rate (see [`Drive::Controlled`]). For [`Drive::LoadDriven`] it commands nothing: the rest length
/// stays at its preloaded value.
#[derive(Debug, Clone, PartialEq)]
pub struct DescentController {
    controlled: bool,
    initial_flexion: f64,
    final_flexion: f64,
    rate: f64,
    start_s: f64,
    gain_m_per_rad: f64,
    integral_time_s: f64,
    derivative_time_s: f64,
    derivative_filter_s: f64,
    filtered_rate: Option<f64>,
    preload_n: f64,
    error_prev: f64,
    rate_error_prev: f64,
    correction_m: f64,
}

impl DescentController {
    /// The controller for `settings`, from the seated flexion `initial_flexion` (rad), with
    /// the initial quadriceps tension `preload_n` (N) as its gain-scheduling reference.
    pub fn new(settings: &SquatSettings, initial_flexion: f64, preload_n: f64) -> Self {
        let mut c = Self {
            controlled: false,
            initial_flexion,
            final_flexion: f64::INFINITY,
            rate: 0.0,
            start_s: settings.descent_start_s(),
            gain_m_per_rad: 0.0,
            integral_time_s: 1.0,
            derivative_time_s: 0.0,
            derivative_filter_s: 0.0,
            filtered_rate: None,
            preload_n,
            error_prev: 0.0,
            rate_error_prev: 0.0,
            correction_m: 0.0,
        };
        if let Drive::Controlled {
            flexion_rate_deg_s,
            final_flexion_deg,
            gain_mm_per_deg,
            integral_time_s,
            derivative_time_s,
            derivative_filter_hz,
            ..
        } = settings.drive
        {
            c.derivative_filter_s = 1.0 / (std::f64::consts::TAU * derivative_filter_hz);
            c.controlled = true;
            c.final_flexion = final_flexion_deg.to_radians();
            c.rate = flexion_rate_deg_s.to_radians();
            c.gain_m_per_rad = gain_mm_per_deg * 1e-3 * 180.0 / std::f64::consts::PI;
            c.integral_time_s = integral_time_s;
            c.derivative_time_s = derivative_time_s;
        }
        c
    }

    /// Whether the drive is controlled (else load-driven).
    pub fn is_controlled(&self) -> bool {
        self.controlled
    }

    /// The flexion the drive ends at (rad; infinite when load-driven).
    pub fn final_flexion(&self) -> f64 {
        self.final_flexion
    }

    /// Target flexion at time `t_s` (rad): the initial flexion during the hold, then the ramp,
    /// capped at the final flexion; the initial flexion when load-driven.
    pub fn target(&self, t_s: f64) -> f64 {
        if !self.controlled || t_s < self.start_s {
            self.initial_flexion
        } else {
            (self.initial_flexion + self.rate * (t_s - self.start_s)).min(self.final_flexion)
        }
    }

    /// Target flexion rate at `t_s` (rad/s).
    fn target_rate(&self, t_s: f64) -> f64 {
        if !self.controlled || t_s < self.start_s || self.target(t_s) >= self.final_flexion {
            0.0
        } else {
            self.rate
        }
    }

    /// Updates the PID with the measured flexion (rad), flexion rate (rad/s) and quadriceps
    /// tension (N) at time `t_s` after a step of `dt_s`; returns the rest-length correction
    /// `u` (m) to add to the preloaded rest length.
    pub fn step(
        &mut self,
        t_s: f64,
        dt_s: f64,
        flexion: f64,
        flexion_rate: f64,
        quadriceps_n: f64,
    ) -> f64 {
        if !self.controlled {
            return 0.0;
        }
        let error = self.target(t_s) - flexion;
        // First-order low-pass of the measured rate for the derivative term.
        let alpha = dt_s / (self.derivative_filter_s + dt_s);
        let rate = match self.filtered_rate {
            Some(r) => r + alpha * (flexion_rate - r),
            None => flexion_rate,
        };
        self.filtered_rate = Some(rate);
        let rate_error = self.target_rate(t_s) - rate;
        // The load's destabilising moment grows with the forces in the knee.
        let schedule = (quadriceps_n / self.preload_n.max(1.0)).max(1.0);
        self.correction_m += self.gain_m_per_rad
            * schedule
            * ((error - self.error_prev)
                + error * dt_s / self.integral_time_s
                + self.derivative_time_s * (rate_error - self.rate_error_prev));
        self.error_prev = error;
        self.rate_error_prev = rate_error;
        self.correction_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_holds_then_ramps_then_caps() {
        let s = SquatSettings::default();
        let c = DescentController::new(&s, 20f64.to_radians(), 1000.0);
        let start = s.descent_start_s();
        assert_eq!(c.target(0.0), 20f64.to_radians());
        assert_eq!(c.target(start - 1e-9), 20f64.to_radians());
        // 50 °/s for 1 s after the start.
        assert!((c.target(start + 1.0) - 70f64.to_radians()).abs() < 1e-12);
        assert_eq!(c.target(100.0), 120f64.to_radians());
    }

    #[test]
    fn proportional_step_by_hand() {
        let s = SquatSettings::default();
        let mut c = DescentController::new(&s, 0.0, 1000.0);
        // Error of 1° from rest: du = Kp·(e + e·dt/Ti), no rate error before the descent and
        // tension below the preload (schedule 1).
        let Drive::Controlled {
            gain_mm_per_deg,
            integral_time_s,
            ..
        } = s.drive
        else {
            unreachable!("the default drive is controlled")
        };
        let t = 0.0;
        let e = -1f64.to_radians();
        let u = c.step(t, 1e-3, -e, 0.0, 500.0);
        let expected = -(gain_mm_per_deg * 1e-3) * (1.0 + 1e-3 / integral_time_s);
        assert!((u - expected).abs() < 1e-12, "{u} vs {expected}");
    }

    #[test]
    fn derivative_term_uses_the_low_pass_filtered_rate() {
        let s = SquatSettings::default();
        let Drive::Controlled {
            gain_mm_per_deg,
            integral_time_s,
            derivative_time_s,
            derivative_filter_hz,
            ..
        } = s.drive
        else {
            unreachable!("the default drive is controlled")
        };
        assert!(derivative_time_s > 0.0);
        let mut c = DescentController::new(&s, 0.0, 1000.0);
        let dt = 2.5e-4;
        // Before the descent (target rate 0), on target: the first rate seeds the filter.
        c.step(0.0, dt, 0.0, 0.3, 500.0);
        // A rate jump from 0.3 to 1.3 rad/s passes the filter by α = dt/(τ + dt).
        let tau = 1.0 / (std::f64::consts::TAU * derivative_filter_hz);
        let alpha = dt / (tau + dt);
        let u = c.step(dt, dt, 0.0, 1.3, 500.0);
        let kp = gain_mm_per_deg * 1e-3 * 180.0 / std::f64::consts::PI;
        let first = kp * derivative_time_s * (-0.3 - 0.0);
        let second = kp * derivative_time_s * (-alpha * 1.0);
        let expected = first + second;
        assert!(
            (u - expected).abs() < 1e-12,
            "{u} vs {expected} (Ti {integral_time_s})"
        );
    }

    #[test]
    fn load_driven_commands_nothing() {
        let s = SquatSettings {
            drive: Drive::LoadDriven {
                duration_s: 1.0,
                preload_n: 100.0,
            },
            ..SquatSettings::default()
        };
        let mut c = DescentController::new(&s, 0.3, 100.0);
        assert_eq!(c.step(0.5, 1e-3, 0.9, 1.0, 5000.0), 0.0);
        assert_eq!(c.target(0.5), 0.3);
        assert!(!c.is_controlled());
    }
}
