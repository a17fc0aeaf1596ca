//! [`HealthProblem`]: why the squat's health check stopped a run.

use kneesim_anatomy::Compartment;
use serde::{Deserialize, Serialize};

/// What the simulation's health check (`kneesim_squat::HealthMonitor`) found wrong, with the
/// measured value and the limit it broke. Recorded in the trajectory
/// ([`Trajectory::aborted`](crate::Trajectory::aborted)), carried by
/// `kneesim_squat::SquatError::Unhealthy` and by a batch run's status, so callers match on the
/// kind instead of reading the message. `Display` gives the message with its remedy.
///
/// In JSON: an object tagged by `problem` (kebab-case), e.g.
/// `{"problem": "penetration", "depth_m": 6e-4, "limit_m": 5e-4}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[serde(rename_all = "kebab-case", tag = "problem")]
pub enum HealthProblem {
    /// A body's pose or velocity, or the knee flexion, is NaN or infinite: the solver diverged.
    #[error("non-finite body state (the solver diverged): reduce solver.dt_s")]
    NonFiniteState,
    /// A rigid contact: the femur sank into the tibia or the patella deeper than the limit.
    #[error(
        "penetration {} exceeds {}: reduce solver.dt_s or raise solver.contact_natural_frequency_hz{}",
        length(*depth_m),
        length(*limit_m),
        zero_limit(*limit_m, "health.max_penetration_m")
    )]
    Penetration {
        /// Deepest penetration of the sample (m).
        depth_m: f64,
        /// `health.max_penetration_m` (m).
        limit_m: f64,
    },
    /// A compliant contact's elastic layer is pressed deeper than the limit: the contact is
    /// overloaded or the layer too thin.
    #[error(
        "the elastic layer is pressed {} deep, beyond {}: the contact is overloaded, or the layer is too thin (check [contact] thickness_m){}",
        length(*depth_m),
        length(*limit_m),
        zero_limit(*limit_m, "health.max_compliant_depth_m")
    )]
    ElasticLayerOverloaded {
        /// Deepest compression of the layer in the sample (m).
        depth_m: f64,
        /// The limit: the smaller of `health.max_compliant_depth_m` and
        /// `health.max_compliant_strain` × the layer's thickness (m).
        limit_m: f64,
    },
    /// Neither condyle carried load for longer than the tolerated contact loss.
    #[error("the femur left the tibia (no load on either condyle)")]
    FemurLeftTibia,
    /// One condyle carried no load for longer than the tolerated contact loss.
    #[error("the {} condyle lost contact for more than {limit_s:.3} s", compartment.name())]
    CondyleContactLost {
        /// The condyle that lost contact.
        compartment: Compartment,
        /// `health.max_contact_loss_s` (s).
        limit_s: f64,
    },
    /// The patella carried no load on the trochlea for longer than the tolerated contact loss.
    #[error("the patella lost the trochlea for more than {limit_s:.3} s")]
    PatellaContactLost {
        /// `health.max_contact_loss_s` (s).
        limit_s: f64,
    },
    /// The patellar dome apex moved medio-laterally off the femoral mid-plane beyond the limit.
    #[error(
        "the patella dislocated ({:.1} mm medio-lateral offset from the trochlea)",
        offset_m * 1e3
    )]
    PatellaDislocated {
        /// Signed offset of the dome apex from the knee centre along the femur's x axis (m).
        offset_m: f64,
        /// `health.max_patella_offset_m` (m).
        limit_m: f64,
    },
    /// In a controlled descent the knee flexed much faster than the drive: it collapsed.
    #[error(
        "the knee collapsed: flexion rate {rate_deg_s:.0} °/s over {:.0} ms, above {limit_deg_s:.0} °/s (health.max_flexion_rate_ratio × the drive's rate)",
        window_s * 1e3
    )]
    FlexionRunaway {
        /// Flexion rate over the last window (°/s).
        rate_deg_s: f64,
        /// The window the rate is averaged over (s).
        window_s: f64,
        /// The limit (°/s).
        limit_deg_s: f64,
    },
    /// The kinetic energy of the three bodies grew beyond the allowed fraction of the load's
    /// work (plus 1 J): the run is not quasi-static or the solver injects energy.
    #[error(
        "kinetic energy {kinetic_energy_j:.2} J grows beyond the work of the load ({work_j:.2} J): the run is not quasi-static or the solver injects energy"
    )]
    EnergyGrowth {
        /// Kinetic energy of femur, tibia and patella (J).
        kinetic_energy_j: f64,
        /// Work done by the load so far (J).
        work_j: f64,
    },
    /// The controlled drive had not reached its final flexion when `max_time_s` ran out: the
    /// run covers only part of the squat (a slow drive needs
    /// `load_ramp_s + settle_s + (final − initial)/flexion_rate_deg_s` of simulated time).
    #[error(
        "max_time_s = {max_time_s} s ran out at {flexion_deg:.1}° flexion, before the drive's final {final_flexion_deg:.1}°: raise [squat] max_time_s (the drive needs {needed_s:.2} s) or lower drive.final_flexion_deg"
    )]
    FinalFlexionNotReached {
        /// Flexion when the time ran out (°).
        flexion_deg: f64,
        /// `drive.final_flexion_deg` (°).
        final_flexion_deg: f64,
        /// `max_time_s` (s).
        max_time_s: f64,
        /// Simulated time the drive's schedule needs (s).
        needed_s: f64,
    },
    /// The load-driven drive was cut short: `max_time_s` is below its `duration_s`.
    #[error(
        "max_time_s = {max_time_s} s ended the load-driven squat before its duration_s = {duration_s} s: raise [squat] max_time_s or lower drive.duration_s"
    )]
    DurationNotReached {
        /// `drive.duration_s` (s).
        duration_s: f64,
        /// `max_time_s` (s).
        max_time_s: f64,
    },
}

/// A length given in m, shown in mm to 3 decimals, or in µm when that would read 0.000 mm
/// (a limit of 0 and a depth of a few µm are then still told apart).
fn length(m: f64) -> String {
    if m == 0.0 {
        "0 mm".into()
    } else if (m * 1e3).abs() < 5e-4 {
        format!("{:.3} µm", m * 1e6)
    } else {
        format!("{:.3} mm", m * 1e3)
    }
}

/// Advice when a depth limit is 0: any contact at all exceeds it.
fn zero_limit(limit_m: f64, key: &str) -> String {
    if limit_m == 0.0 {
        format!(" (a limit of 0 stops any contact: set {key} > 0, e.g. its default)")
    } else {
        String::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_carry_the_values_in_millimetres_and_the_json_is_tagged() {
        let p = HealthProblem::Penetration {
            depth_m: 6e-4,
            limit_m: 5e-4,
        };
        assert_eq!(
            p.to_string(),
            "penetration 0.600 mm exceeds 0.500 mm: reduce solver.dt_s or raise solver.contact_natural_frequency_hz"
        );
        let tiny = HealthProblem::Penetration {
            depth_m: 4e-7,
            limit_m: 0.0,
        };
        assert!(
            tiny.to_string()
                .starts_with("penetration 0.400 µm exceeds 0 mm")
                && tiny.to_string().contains("health.max_penetration_m > 0"),
            "{tiny}"
        );
        let c = HealthProblem::CondyleContactLost {
            compartment: Compartment::Lateral,
            limit_s: 0.05,
        };
        assert_eq!(
            c.to_string(),
            "the lateral condyle lost contact for more than 0.050 s"
        );
        let json = serde_json::to_value(&c).unwrap();
        assert_eq!(
            json,
            serde_json::json!({"problem": "condyle-contact-lost", "compartment": "lateral", "limit_s": 0.05})
        );
        assert_eq!(serde_json::from_value::<HealthProblem>(json).unwrap(), c);
        let n = serde_json::to_string(&HealthProblem::NonFiniteState).unwrap();
        assert_eq!(n, r#"{"problem":"non-finite-state"}"#);
    }
}
