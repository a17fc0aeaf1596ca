//! The parameters of the analytical-kinetical model: Table 3.6 of the Fekete 2013 thesis.

use serde::{Deserialize, Serialize};

use crate::{AnalyticError, LinearFit};

/// Parameters of the non-standard squat model of Fekete 2013 (thesis §3.3–3.4), by default the
/// linear fits and constants of **Table 3.6** (16 subjects), each `f(α) = C1 + C2·α` with α in
/// degrees and its standard deviation SD:
///
/// | field | quantity | C1 | C2 [1/°] | SD |
/// |---|---|---|---|---|
/// | `lambda1` | λ1(α) = l1/l10, intersected tibia length / tibia length (-) | 0.492 | 0.0024 | 0.15 |
/// | `lambda3` | λ3(α) = l3/l30, intersected femur length / femur length (-) | 0.86 | −0.0022 | 0.22 |
/// | `beta_deg` | β(α), patellar tendon to tibial axis (°) | 26.56 | −0.3861 | 14 |
/// | `phi` | φ(α) = γ/α (-) | 0.567 | −0.0026 | 0.081 |
/// | `lambda_t` | λt = lt/l10, shin thickness (-) | 0.11 | 0 | 0.018 |
/// | `lambda_p` | λp = lp/l10, patellar tendon length (-) | 0.1475 | 0 | 0.043 |
/// | `lambda_f` | λf = lf/l30, thigh thickness (-) | 0.164 | 0 | 0.028 |
///
/// Eq. 3.28 prints the λ1 intercept as 0.4925; Table 3.6 (used here) rounds it to 0.492.
///
/// `femur_length_m` is l30, used only by the dimensional quantities Ys (Eq. 3.37) and the
/// net knee moment (Eq. 4.1); the force ratios per BW do not depend on it. Default 0.45 m, the
/// value Mason et al. 2008 use (Table 3.7 of the thesis gives 0.4515 ± 0.0232 m for its male
/// subjects, 0.4012 ± 0.0164 m for the female ones).
///
/// Deserialisation fills any missing field from [`Default`], so a JSON/TOML file only needs
/// the entries it changes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Fekete2013Parameters {
    /// λ1(α) (-).
    pub lambda1: LinearFit,
    /// λ3(α) (-).
    pub lambda3: LinearFit,
    /// β(α) (°).
    pub beta_deg: LinearFit,
    /// φ(α) = γ/α (-).
    pub phi: LinearFit,
    /// λt (-).
    pub lambda_t: LinearFit,
    /// λp (-).
    pub lambda_p: LinearFit,
    /// λf (-).
    pub lambda_f: LinearFit,
    /// Femur length l30 (m) (only for Ys and the net knee moment).
    pub femur_length_m: f64,
}

impl Default for Fekete2013Parameters {
    fn default() -> Self {
        Self {
            lambda1: LinearFit::new(0.492, 0.0024, 0.15),
            lambda3: LinearFit::new(0.86, -0.0022, 0.22),
            beta_deg: LinearFit::new(26.56, -0.3861, 14.0),
            phi: LinearFit::new(0.567, -0.0026, 0.081),
            lambda_t: LinearFit::constant(0.11, 0.018),
            lambda_p: LinearFit::constant(0.1475, 0.043),
            lambda_f: LinearFit::constant(0.164, 0.028),
            femur_length_m: 0.45,
        }
    }
}

impl Fekete2013Parameters {
    /// Checks that every fit is finite with a non-negative SD, that the constants λt, λp, λf
    /// are positive (they are lengths over lengths), and that l30 is positive.
    ///
    /// # Errors
    /// [`AnalyticError::InvalidParameter`] naming the first offending field.
    pub fn validate(&self) -> Result<(), AnalyticError> {
        let fits = [
            ("lambda1", &self.lambda1),
            ("lambda3", &self.lambda3),
            ("beta_deg", &self.beta_deg),
            ("phi", &self.phi),
            ("lambda_t", &self.lambda_t),
            ("lambda_p", &self.lambda_p),
            ("lambda_f", &self.lambda_f),
        ];
        for (name, fit) in fits {
            if !fit.is_valid() {
                return Err(AnalyticError::InvalidParameter {
                    name,
                    value: fit.c1,
                    reason: "fit coefficients must be finite and its SD finite and non-negative",
                });
            }
        }
        for (name, fit) in [
            ("lambda_t", &self.lambda_t),
            ("lambda_p", &self.lambda_p),
            ("lambda_f", &self.lambda_f),
        ] {
            if fit.c2 != 0.0 || fit.c1 <= 0.0 {
                return Err(AnalyticError::InvalidParameter {
                    name,
                    value: fit.c1,
                    reason: "must be a positive constant (C2 = 0)",
                });
            }
        }
        if !(self.femur_length_m.is_finite() && self.femur_length_m > 0.0) {
            return Err(AnalyticError::InvalidParameter {
                name: "femur_length_m",
                value: self.femur_length_m,
                reason: "must be a positive finite length in metres",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_table_3_6_and_valid() {
        let p = Fekete2013Parameters::default();
        assert!(p.validate().is_ok());
        assert_eq!(p.beta_deg, LinearFit::new(26.56, -0.3861, 14.0));
        assert_eq!(p.lambda_p.sd, 0.043);
    }

    #[test]
    fn partial_json_fills_defaults() {
        let p: Fekete2013Parameters = serde_json::from_str(r#"{"femur_length_m": 0.40}"#).unwrap();
        assert_eq!(p.femur_length_m, 0.40);
        assert_eq!(p.lambda1, Fekete2013Parameters::default().lambda1);
    }

    #[test]
    fn rejects_bad_constants() {
        let mut p = Fekete2013Parameters::default();
        p.lambda_f.c1 = 0.0;
        assert!(matches!(
            p.validate(),
            Err(AnalyticError::InvalidParameter {
                name: "lambda_f",
                ..
            })
        ));
        let p = Fekete2013Parameters {
            femur_length_m: f64::NAN,
            ..Fekete2013Parameters::default()
        };
        assert!(p.validate().is_err());
    }
}
