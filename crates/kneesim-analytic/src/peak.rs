//! The maximum of a force curve over the valid range.

use serde::{Deserialize, Serialize};

use crate::{AnalyticError, Fekete2013Squat, FlexionAngle, Force, Mason2008StandardSquat};

/// The largest value of a force over `0°–120°` and where it occurs, found on a grid.
///
/// Used to compare with the peaks quoted in thesis §4.1.2 (e.g. "the peak force of the
/// non-standard squat model is estimated to 3.63 BW" at 120° for Fq).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// Which force.
    pub force: Force,
    /// Peak value (BW).
    pub value_bw: f64,
    /// Flexion angle of the peak (°).
    pub flexion_deg: f64,
}

impl Peak {
    /// The peak of a Fekete 2013 force on a grid of `step_deg` (°) over 0°–120°.
    ///
    /// # Errors
    /// Invalid step; model errors.
    pub fn of_fekete(
        model: &Fekete2013Squat,
        force: Force,
        step_deg: f64,
    ) -> Result<Self, AnalyticError> {
        Self::search(force, step_deg, |deg| {
            Ok(model.forces(deg)?.values().get(force))
        })
    }

    /// The peak of a Mason et al. 2008 force (Fq, Fpt or Fpf) on a grid of `step_deg` (°).
    ///
    /// # Errors
    /// [`AnalyticError::InvalidSettings`] for Ftf (Mason et al.'s model has none) or an invalid
    /// step; model errors.
    pub fn of_mason(
        model: &Mason2008StandardSquat,
        force: Force,
        step_deg: f64,
    ) -> Result<Self, AnalyticError> {
        if force == Force::Tibiofemoral {
            return Err(AnalyticError::InvalidSettings(
                "the standard squat of Mason et al. 2008 has no tibiofemoral force",
            ));
        }
        Self::search(force, step_deg, |deg| {
            let f = model.forces(deg)?;
            Ok(match force {
                Force::Quadriceps => f.fq_bw,
                Force::PatellarTendon => f.fpt_bw,
                _ => f.fpf_bw,
            })
        })
    }

    fn search(
        force: Force,
        step_deg: f64,
        mut value: impl FnMut(f64) -> Result<f64, AnalyticError>,
    ) -> Result<Self, AnalyticError> {
        let mut best = Self {
            force,
            value_bw: f64::NEG_INFINITY,
            flexion_deg: 0.0,
        };
        for angle in FlexionAngle::sweep(FlexionAngle::MIN_DEG, FlexionAngle::MAX_DEG, step_deg)? {
            let deg = angle.degrees();
            let v = value(deg)?;
            if v > best.value_bw {
                best.value_bw = v;
                best.flexion_deg = deg;
            }
        }
        Ok(best)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // tools/hand_check.py on a 0.1° grid: Fekete Fq max 3.7004 at 109.4°, Fpt 7.4051 at 120°,
    // Fpf 8.8089 at 120°, Ftf 8.3894 at 120°; Mason Fq max 7.2366 at 103.8°.
    #[test]
    fn peaks() {
        let f = Fekete2013Squat::default();
        let p = Peak::of_fekete(&f, Force::Quadriceps, 0.1).unwrap();
        assert!((p.value_bw - 3.7004).abs() < 1e-4 && (p.flexion_deg - 109.4).abs() < 1e-6);
        let p = Peak::of_fekete(&f, Force::Patellofemoral, 0.1).unwrap();
        assert!((p.value_bw - 8.8089).abs() < 1e-4 && (p.flexion_deg - 120.0).abs() < 1e-6);
        let m = Mason2008StandardSquat::default();
        let p = Peak::of_mason(&m, Force::Quadriceps, 0.1).unwrap();
        assert!((p.value_bw - 7.2366).abs() < 1e-4 && (p.flexion_deg - 103.8).abs() < 1e-6);
        assert!(Peak::of_mason(&m, Force::Tibiofemoral, 1.0).is_err());
    }
}
