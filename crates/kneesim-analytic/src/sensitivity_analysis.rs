//! Local sensitivities and first-order (linearised) uncertainty of the four forces.

use serde::{Deserialize, Serialize};

use crate::{
    AnalyticError, Fekete2013Forces, Fekete2013Squat, FlexionAngle, Force, ForceValues, Parameter,
    ParameterSensitivity, SquatGeometry,
};

/// Local sensitivities of the Fekete 2013 forces to each Table 3.6 quantity at one angle, and
/// the first-order propagation of the Table 3.6 SDs.
///
/// The derivatives are central finite differences of the printed equations with step
/// `h = 1e-4·SD_p` (relative accuracy ~1e-8). Assuming independent parameters, the
/// linearised standard deviation of a force is `√Σ_p (∂F/∂p·SD_p)²`; it is a ±1 SD band and,
/// because the model is strongly non-linear in β and λp at deep flexion, it can differ a lot
/// from the Monte Carlo band of [`crate::MonteCarlo`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensitivityAnalysis {
    /// Knee flexion angle (°).
    pub flexion_deg: f64,
    /// Nominal forces.
    pub nominal: Fekete2013Forces,
    /// One entry per quantity, in Table 3.6 order.
    pub parameters: Vec<ParameterSensitivity>,
    /// Linearised standard deviation of each force, `√Σ(∂F/∂p·SD_p)²` (BW).
    pub linearised_sd: ForceValues,
}

impl SensitivityAnalysis {
    /// Sensitivities of `model` at `flexion_deg` (°).
    ///
    /// # Errors
    /// Range errors; model errors at the nominal or the perturbed geometries.
    pub fn at(model: &Fekete2013Squat, flexion_deg: f64) -> Result<Self, AnalyticError> {
        let flexion = FlexionAngle::from_degrees(flexion_deg)?;
        let params = model.parameters();
        let g0 = SquatGeometry::nominal(params, flexion);
        let nominal = Fekete2013Squat::forces_with_geometry(flexion, &g0)?;
        let nv = nominal.values();
        let mut entries = Vec::with_capacity(Parameter::ALL.len());
        let mut var = ForceValues::default();
        for p in Parameter::ALL {
            let sd = p.fit(params).sd;
            let value = p.value(&g0);
            let h = if sd > 0.0 {
                1e-4 * sd
            } else {
                1e-6 * value.abs().max(1.0)
            };
            let plus = Fekete2013Squat::forces_with_geometry(flexion, &p.shifted(&g0, h))?;
            let minus = Fekete2013Squat::forces_with_geometry(flexion, &p.shifted(&g0, -h))?;
            let (pv, mv) = (plus.values(), minus.values());
            let derivative = ForceValues::from_fn(|f| (pv.get(f) - mv.get(f)) / (2.0 * h));
            let per_sd = ForceValues::from_fn(|f| derivative.get(f) * sd);
            for f in Force::ALL {
                var.set(f, var.get(f) + per_sd.get(f).powi(2));
            }
            let elasticity = Force::ALL
                .iter()
                .all(|&f| nv.get(f) != 0.0)
                .then(|| ForceValues::from_fn(|f| value / nv.get(f) * derivative.get(f)));
            entries.push(ParameterSensitivity {
                parameter: p,
                value,
                sd,
                derivative,
                per_sd,
                elasticity,
            });
        }
        Ok(Self {
            flexion_deg: flexion.degrees(),
            nominal,
            parameters: entries,
            linearised_sd: ForceValues::from_fn(|f| var.get(f).sqrt()),
        })
    }

    /// The entry of `parameter`.
    #[must_use]
    pub fn of(&self, parameter: Parameter) -> Option<&ParameterSensitivity> {
        self.parameters.iter().find(|e| e.parameter == parameter)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    // Analytic derivatives at 90° (hand): Fq = λ3·sin(α−γ)/λf, so
    //   ∂Fq/∂λ3 = sin60.03°/0.164 = 5.282238, ∂Fq/∂λf = −Fq/λf = −21.32220,
    //   ∂Fq/∂λ1 = ∂Fq/∂β = ∂Fq/∂λt = ∂Fq/∂λp = 0;
    //   ∂Fq/∂φ = −λ3·α·cos(α−γ)/λf = −0.662·(π/2)·cos60.03°/0.164 = −3.167451.
    //   ∂Fpt/∂λ1 = Fpt/λ1 = 4.025086/0.708 = 5.685150.
    #[test]
    fn derivatives_match_hand_values() {
        let s = SensitivityAnalysis::at(&Fekete2013Squat::default(), 90.0).unwrap();
        let d = |p| s.of(p).unwrap().derivative;
        assert_relative_eq!(d(Parameter::Lambda3).fq, 5.282238, max_relative = 1e-6);
        assert_relative_eq!(d(Parameter::LambdaF).fq, -21.322206, max_relative = 1e-6);
        assert_relative_eq!(d(Parameter::Phi).fq, -3.167451, max_relative = 1e-6);
        assert!(d(Parameter::Beta).fq.abs() < 1e-9);
        assert!(d(Parameter::Lambda1).fq.abs() < 1e-9);
        assert_relative_eq!(d(Parameter::Lambda1).fpt, 5.685150, max_relative = 1e-6);
        // Elasticity of Fq in λ3 is exactly 1, in λf exactly −1.
        let e = s.of(Parameter::Lambda3).unwrap().elasticity.unwrap();
        assert_relative_eq!(e.fq, 1.0, max_relative = 1e-6);
        let e = s.of(Parameter::LambdaF).unwrap().elasticity.unwrap();
        assert_relative_eq!(e.fq, -1.0, max_relative = 1e-6);
        // Linearised SD of Fq: √((5.282238·0.22)² + (21.32220·0.028)² + (3.167451·0.081)²)
        //   = 1.331435 (python3).
        assert_relative_eq!(s.linearised_sd.fq, 1.331435, max_relative = 1e-5);
    }

    #[test]
    fn works_at_the_thesis_angles_and_zero() {
        let m = Fekete2013Squat::default();
        for deg in [0.0, 30.0, 60.0, 90.0, 120.0] {
            let s = SensitivityAnalysis::at(&m, deg).unwrap();
            assert_eq!(s.parameters.len(), 7);
            assert_eq!(
                s.of(Parameter::Beta).unwrap().elasticity.is_some(),
                deg > 0.0
            );
        }
    }
}
