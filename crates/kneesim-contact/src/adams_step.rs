//! [`AdamsStep`]: MSC.ADAMS's STEP function, the cubic ramp of the body-weight load.

use serde::{Deserialize, Serialize};

/// MSC.ADAMS `STEP(x, x0, h0, x1, h1)`: `h0` for `x ≤ x0`, `h1` for `x ≥ x1`, and between them
/// the cubic blend `h0 + (h1 − h0)·Δ²·(3 − 2Δ)` with `Δ = (x − x0)/(x1 − x0)`, which has zero
/// slope at both ends. The thesis ramps the body weight with `STEP(time, 0.0, 0.0, 0.03, −800)`
/// to avoid an initial impulse (thesis §3.6.4, Fig. 3.31).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AdamsStep {
    /// Start of the ramp.
    pub x0: f64,
    /// Value before the ramp.
    pub h0: f64,
    /// End of the ramp.
    pub x1: f64,
    /// Value after the ramp.
    pub h1: f64,
}

impl AdamsStep {
    /// A step from `h0` at `x0` to `h1` at `x1`.
    pub fn new(x0: f64, h0: f64, x1: f64, h1: f64) -> Self {
        Self { x0, h0, x1, h1 }
    }

    /// The value at `x`.
    pub fn value(&self, x: f64) -> f64 {
        if x <= self.x0 {
            return self.h0;
        }
        if x >= self.x1 {
            return self.h1;
        }
        let d = (x - self.x0) / (self.x1 - self.x0);
        self.h0 + (self.h1 - self.h0) * d * d * (3.0 - 2.0 * d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_ramp_values() {
        let s = AdamsStep::new(0.0, 0.0, 0.03, -800.0);
        assert_eq!(s.value(-1.0), 0.0);
        assert_eq!(s.value(0.0), 0.0);
        // Midpoint: Δ = 0.5 → 0.5²·(3 − 1) = 0.5 → −400 N.
        assert!((s.value(0.015) + 400.0).abs() < 1e-9);
        assert_eq!(s.value(0.03), -800.0);
        assert_eq!(s.value(1.0), -800.0);
        // Δ = 0.25: 0.0625·2.5 = 0.15625 → −125 N.
        assert!((s.value(0.0075) + 125.0).abs() < 1e-9);
    }

    #[test]
    fn monotonic_with_zero_end_slopes() {
        let s = AdamsStep::new(0.0, 0.0, 0.03, 800.0);
        let mut prev = s.value(0.0);
        for i in 1..=300 {
            let v = s.value(0.03 * i as f64 / 300.0);
            assert!(v >= prev);
            prev = v;
        }
        let slope = |x: f64| (s.value(x + 1e-7) - s.value(x - 1e-7)) / 2e-7;
        // Peak slope 1.5·Δh/Δx at the middle; ~0 at both ends.
        let mid = 1.5 * 800.0 / 0.03;
        assert!((slope(0.015) - mid).abs() < 1e-3 * mid);
        assert!(slope(1e-6).abs() < 1e-3 * mid && slope(0.03 - 1e-6).abs() < 1e-3 * mid);
    }
}
