//! [`HealthSettings`]: the limits of the squat's health checks.

use serde::{Deserialize, Serialize};

use crate::setting_range::SettingRange;

/// Limits beyond which the run stops with a [`SquatError::Unhealthy`](crate::SquatError::Unhealthy) instead of producing
/// wrong numbers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HealthSettings {
    /// Largest tolerated femur–tibia or femur–patella penetration of rapier's rigid contact
    /// (m). (default: 5e-4 m)
    pub max_penetration_m: f64,
    /// Largest compression of the elastic layer of the compliant contact at any surface
    /// element (m): beyond half the default 5 mm layer the foundation law no longer describes
    /// the material (its pressure there is hundreds of MPa, far beyond UHMWPE's yield). (default: 2.5e-3 m)
    pub max_compliant_depth_m: f64,
    /// Largest compression of the elastic layer relative to its thickness, `δ/h`: the
    /// effective depth limit is the smaller of this times `[contact] thickness_m` and
    /// `max_compliant_depth_m`, so a thin layer is not pressed through (a linear law has no
    /// bound at `δ = h`, the nonlinear one turns to its tangent at 0.9·h). The default equals
    /// the absolute limit on the default 5 mm layer. (default: 0.5)
    pub max_compliant_strain: f64,
    /// A condyle (or the patella) may carry no load for at most this long (s) once the load
    /// is on. (default: 0.05 s)
    pub max_contact_loss_s: f64,
    /// Largest medio-lateral offset of the patella from the femoral mid-plane (m). (default: 0.015 m)
    pub max_patella_offset_m: f64,
    /// Kinetic energy may not exceed this fraction of the work done by the load plus 1 J. (default: 0.5)
    pub max_kinetic_to_work: f64,
    /// In a controlled descent, the flexion rate averaged over 10 ms may not exceed this
    /// multiple of the drive's rate (nor 50 °/s, `MIN_FLEXION_RUNAWAY_DEG_S`, for slow
    /// drives): a knee that collapses faster than the contact-loss window would otherwise
    /// read as a complete run. (default: 4)
    pub max_flexion_rate_ratio: f64,
}

impl Default for HealthSettings {
    fn default() -> Self {
        Self {
            max_penetration_m: 5e-4,
            max_compliant_depth_m: 2.5e-3,
            max_compliant_strain: 0.5,
            max_contact_loss_s: 0.05,
            max_patella_offset_m: 0.015,
            max_kinetic_to_work: 0.5,
            max_flexion_rate_ratio: 4.0,
        }
    }
}

impl HealthSettings {
    /// (name, value, min, max) of `[health]`.
    pub(crate) fn ranges(&self) -> Vec<SettingRange> {
        let h = self;
        vec![
            ("health.max_penetration_m", h.max_penetration_m, 0.0, 0.1),
            (
                "health.max_compliant_depth_m",
                h.max_compliant_depth_m,
                0.0,
                0.1,
            ),
            (
                "health.max_compliant_strain",
                h.max_compliant_strain,
                0.0,
                0.9,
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
}
