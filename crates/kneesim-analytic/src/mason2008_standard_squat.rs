//! The standard-squat model of Mason et al. (2008), as restated in the thesis §2.2.4.

use crate::fekete2013_squat::check_body_weight;
use crate::{AnalyticError, FlexionAngle, Mason2008Forces, Mason2008Parameters};

/// The **standard squat** of Mason et al. 2008 (trunk upright, centre of gravity moves only
/// vertically, femur and tibia rotate symmetrically), as given in Fekete 2013 thesis §2.2.4:
///
/// * Eq. 2.4 — moment arm `d(α) = l30·sin(α/2)` (m)
/// * Eq. 2.5 — net knee moment `M_N(α) = 0.5·BW·l30·sin(α/2)` (N·m)
/// * Eq. 2.6 — `Fq = M_N / L_eff(α)`
/// * Eq. 2.10 — `Fpt = Fq·g(α)`; Eq. 2.9 — `Fpf = Fq·k(α)`
///
/// with the Table 2.2 cubics g, k, L_eff ([`Mason2008Parameters`]). Valid for 0°–120° (the
/// range of the Table 2.2 fits and of the comparison in thesis §4.1); no tibiofemoral force.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Mason2008StandardSquat {
    parameters: Mason2008Parameters,
}

impl Mason2008StandardSquat {
    /// A model with the given parameters.
    ///
    /// # Errors
    /// [`AnalyticError::InvalidParameter`] if [`Mason2008Parameters::validate`] fails.
    pub fn new(parameters: Mason2008Parameters) -> Result<Self, AnalyticError> {
        parameters.validate()?;
        Ok(Self { parameters })
    }

    /// The parameters in use.
    #[must_use]
    pub fn parameters(&self) -> &Mason2008Parameters {
        &self.parameters
    }

    /// Moment arm of BW about the knee, Eq. 2.4: `d = l30·sin(α/2)` (m).
    ///
    /// # Errors
    /// Range errors of [`FlexionAngle::from_degrees`].
    pub fn moment_arm_m(&self, flexion_deg: f64) -> Result<f64, AnalyticError> {
        let flexion = FlexionAngle::from_degrees(flexion_deg)?;
        Ok(self.parameters.femur_length_m * (0.5 * flexion.radians()).sin())
    }

    /// Net knee moment per BW, Eq. 2.5 / BW: `M_N/BW = 0.5·l30·sin(α/2)` (m).
    ///
    /// # Errors
    /// Range errors of [`FlexionAngle::from_degrees`].
    pub fn net_knee_moment_per_bw_m(&self, flexion_deg: f64) -> Result<f64, AnalyticError> {
        Ok(0.5 * self.moment_arm_m(flexion_deg)?)
    }

    /// Net knee moment, Eq. 2.5: `M_N = 0.5·BW·l30·sin(α/2)` (N·m) for `body_weight_n` (N).
    ///
    /// # Errors
    /// Range errors; [`AnalyticError::InvalidParameter`] for a negative or non-finite BW.
    pub fn net_knee_moment_nm(
        &self,
        flexion_deg: f64,
        body_weight_n: f64,
    ) -> Result<f64, AnalyticError> {
        check_body_weight(body_weight_n)?;
        Ok(body_weight_n * self.net_knee_moment_per_bw_m(flexion_deg)?)
    }

    /// The standard-squat forces per BW at `flexion_deg` (°) (Eqs. 2.5, 2.6, 2.9, 2.10).
    ///
    /// # Errors
    /// Range errors; [`AnalyticError::Singular`] if `L_eff(α) ≤ 0` for user parameters.
    pub fn forces(&self, flexion_deg: f64) -> Result<Mason2008Forces, AnalyticError> {
        let moment = self.net_knee_moment_per_bw_m(flexion_deg)?;
        self.forces_with_moment(flexion_deg, moment)
    }

    /// Mason et al.'s force chain (Eqs. 2.6, 2.9, 2.10) driven by an arbitrary net knee moment
    /// per BW `net_moment_per_bw_m` (m). Thesis §4.1.1 feeds it the moving-centre-of-gravity
    /// moment of Eq. 4.1 to build Table 4.1; see [`crate::SquatComparison`].
    ///
    /// # Errors
    /// Range errors; [`AnalyticError::NonFinite`] for a non-finite moment;
    /// [`AnalyticError::Singular`] if `L_eff(α) ≤ 0`.
    pub fn forces_with_moment(
        &self,
        flexion_deg: f64,
        net_moment_per_bw_m: f64,
    ) -> Result<Mason2008Forces, AnalyticError> {
        let flexion = FlexionAngle::from_degrees(flexion_deg)?;
        if !net_moment_per_bw_m.is_finite() {
            return Err(AnalyticError::NonFinite {
                name: "net_moment_per_bw_m",
                value: net_moment_per_bw_m,
            });
        }
        let l_eff = self.parameters.l_eff_m.value_at(flexion);
        if l_eff <= 0.0 {
            return Err(AnalyticError::Singular {
                quantity: "Fq (Eq. 2.6)",
                flexion_deg,
                reason: "the effective moment arm L_eff(α) is not positive",
            });
        }
        let g = self.parameters.g.value_at(flexion);
        let k = self.parameters.k.value_at(flexion);
        let fq = net_moment_per_bw_m / l_eff;
        Ok(Mason2008Forces {
            flexion_deg,
            net_moment_per_bw_m,
            l_eff_m: l_eff,
            g,
            k,
            fq_bw: fq,
            fpt_bw: fq * g,
            fpf_bw: fq * k,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    // Hand values (tools/hand_check.py):
    // α = 90°: M/BW = 0.5·0.45·sin45° = 0.1590990 m; L_eff = 0.046 + 0.0252 − 0.1053 + 0.05832
    //   = 0.02422 m; Fq = 6.568911; g = 1.102 − 0.1989 − 1.2069 + 0.831060 = 0.527260 →
    //   Fpt = 3.463524; k = 0.486 + 1.188 − 0.9315 + 0.2442150 = 0.986715 → Fpf = 6.481643.
    // α = 30°: M/BW = 0.0582343 m, L_eff = 0.04486 m → Fq = 1.298134, Fpt = 1.210354,
    //   Fpf = 1.022339.
    // α = 120°: M/BW = 0.1948557 m, L_eff = 0.03064 m → Fq = 6.359521, Fpt = 4.204406,
    //   Fpf = 6.314241.
    #[test]
    fn hand_values() {
        let m = Mason2008StandardSquat::default();
        let f = m.forces(90.0).unwrap();
        assert_relative_eq!(f.net_moment_per_bw_m, 0.1590990258, max_relative = 1e-9);
        assert_relative_eq!(f.l_eff_m, 0.02422, max_relative = 1e-12);
        assert_relative_eq!(f.fq_bw, 6.568911056, max_relative = 1e-9);
        assert_relative_eq!(f.fpt_bw, 3.463524043, max_relative = 1e-9);
        assert_relative_eq!(f.fpf_bw, 6.481643072, max_relative = 1e-9);
        let f = m.forces(30.0).unwrap();
        assert_relative_eq!(f.fq_bw, 1.298133864, max_relative = 1e-9);
        assert_relative_eq!(f.fpt_bw, 1.210354052, max_relative = 1e-9);
        assert_relative_eq!(f.fpf_bw, 1.022338834, max_relative = 1e-9);
        let f = m.forces(120.0).unwrap();
        assert_relative_eq!(f.fq_bw, 6.359520752, max_relative = 1e-9);
        assert_relative_eq!(f.fpt_bw, 4.20440636, max_relative = 1e-9);
        assert_relative_eq!(f.fpf_bw, 6.314240965, max_relative = 1e-9);
    }

    #[test]
    fn moments_and_errors() {
        let m = Mason2008StandardSquat::default();
        // Eq. 2.5 with BW = 800 N at 120°: 0.5·800·0.45·sin60° = 155.88 N·m (thesis Fig. 4.1
        // tops out near 160 N·m).
        assert_relative_eq!(
            m.net_knee_moment_nm(120.0, 800.0).unwrap(),
            155.8845727,
            max_relative = 1e-9
        );
        assert_eq!(m.forces(0.0).unwrap().fq_bw, 0.0);
        assert!(m.forces(121.0).is_err());
        assert!(m.forces_with_moment(60.0, f64::NAN).is_err());
        let mut p = Mason2008Parameters::default();
        p.l_eff_m.c1 = -1.0;
        let bad = Mason2008StandardSquat::new(p).unwrap();
        assert!(matches!(
            bad.forces(10.0),
            Err(AnalyticError::Singular { .. })
        ));
        p.femur_length_m = 0.0;
        assert!(Mason2008StandardSquat::new(p).is_err());
    }
}
