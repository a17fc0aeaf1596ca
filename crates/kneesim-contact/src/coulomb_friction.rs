//! [`CoulombFriction`]: the friction coefficient against slip speed, with stiction.

use serde::{Deserialize, Serialize};

use crate::AdamsStep;

/// Coulomb friction with a stiction transition as MSC.ADAMS's contact defines it (thesis
/// §3.6.4.3; µs = 0.003, µd = 0.001): the coefficient rises from 0 at rest to `µs` at the
/// stiction transition speed `v_s` (`STEP(v, 0, 0, v_s, µs)`), falls to `µd` at the friction
/// transition speed `v_t` (`STEP(v, v_s, µs, v_t, µd)`), and stays `µd` beyond. Below `v_s`
/// the friction acts as a stiff viscous stiction that holds a sticking contact without the
/// sign chatter of an ideal Coulomb law. Speeds in m/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CoulombFriction {
    /// Static coefficient `µs`.
    pub static_coefficient: f64,
    /// Dynamic coefficient `µd`.
    pub dynamic_coefficient: f64,
    /// Stiction transition speed `v_s` (m/s).
    pub stiction_velocity_m_s: f64,
    /// Friction transition speed `v_t` (m/s, > `v_s`).
    pub transition_velocity_m_s: f64,
}

impl CoulombFriction {
    /// The coefficient at slip speed `speed_m_s` (m/s, ≥ 0).
    pub fn coefficient(&self, speed_m_s: f64) -> f64 {
        let (vs, vt) = (self.stiction_velocity_m_s, self.transition_velocity_m_s);
        if speed_m_s < vs {
            AdamsStep::new(0.0, 0.0, vs, self.static_coefficient).value(speed_m_s)
        } else {
            AdamsStep::new(vs, self.static_coefficient, vt, self.dynamic_coefficient)
                .value(speed_m_s)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stiction_transition_shape() {
        let f = CoulombFriction {
            static_coefficient: 0.003,
            dynamic_coefficient: 0.001,
            stiction_velocity_m_s: 1e-3,
            transition_velocity_m_s: 2e-3,
        };
        assert_eq!(f.coefficient(0.0), 0.0);
        assert!((f.coefficient(5e-4) - 0.0015).abs() < 1e-12); // STEP midpoint
        assert_eq!(f.coefficient(1e-3), 0.003);
        assert!((f.coefficient(1.5e-3) - 0.002).abs() < 1e-12);
        assert_eq!(f.coefficient(0.1), 0.001);
    }
}
