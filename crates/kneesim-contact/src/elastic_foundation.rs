//! [`ElasticFoundation`] and [`FoundationLaw`]: pressure of a thin compliant layer against its
//! compression.

use serde::{Deserialize, Serialize};

/// How the layer's pressure grows with its compression `δ`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FoundationLaw {
    /// `p = K·δ`, `K = M/h`: the small-strain limit.
    Linear,
    /// `p = −M·ln(1 − δ/h)`: the layer stiffens as it is squeezed towards its backing
    /// (Blankevoort et al. 1991; Bei & Fregly 2004). The default.
    #[default]
    Nonlinear,
}

/// Compressions beyond this fraction of the thickness continue the nonlinear law along its
/// tangent, so that a transient overload gives a large but finite pressure.
const NONLINEAR_STRAIN_LIMIT: f64 = 0.9;

/// An elastic foundation ("bed of springs"): a layer of thickness `h` on a rigid backing whose
/// every surface element carries a pressure that depends only on its own compression `δ`
/// (Bei & Fregly 2004, *Med Eng Phys* 26:777–789; OpenSim-JAM's
/// `Smith2018ArticularContactForce`). With the confined modulus
/// `M = (1−ν)·E / ((1+ν)(1−2ν))`:
///
/// - linear: `p = M·δ/h`;
/// - nonlinear: `p = −M·ln(1 − δ/h)` (for `δ ≤ 0.9·h`; beyond, its tangent).
///
/// Units: Pa, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ElasticFoundation {
    /// Confined modulus `M` (Pa).
    pub confined_modulus_pa: f64,
    /// Layer thickness `h` (m).
    pub thickness_m: f64,
    /// Pressure law.
    pub law: FoundationLaw,
}

impl ElasticFoundation {
    /// The foundation of a layer of Young's modulus `E` (Pa), Poisson's ratio `ν` and
    /// thickness `h` (m).
    pub fn new(
        elastic_modulus_pa: f64,
        poissons_ratio: f64,
        thickness_m: f64,
        law: FoundationLaw,
    ) -> Self {
        let nu = poissons_ratio;
        Self {
            confined_modulus_pa: (1.0 - nu) * elastic_modulus_pa / ((1.0 + nu) * (1.0 - 2.0 * nu)),
            thickness_m,
            law,
        }
    }

    /// Linear stiffness `K = M/h` (Pa/m): the slope of either law at `δ = 0`.
    pub fn linear_stiffness_pa_per_m(&self) -> f64 {
        self.confined_modulus_pa / self.thickness_m
    }

    /// Pressure (Pa) at compression `depth_m` (m); zero for `depth_m ≤ 0`.
    pub fn pressure_pa(&self, depth_m: f64) -> f64 {
        if !(depth_m > 0.0) {
            return 0.0;
        }
        let h = self.thickness_m;
        let m = self.confined_modulus_pa;
        match self.law {
            FoundationLaw::Linear => m * depth_m / h,
            FoundationLaw::Nonlinear => {
                let strain = depth_m / h;
                if strain <= NONLINEAR_STRAIN_LIMIT {
                    -m * (1.0 - strain).ln()
                } else {
                    let at_limit = -m * (1.0 - NONLINEAR_STRAIN_LIMIT).ln();
                    let slope = m / (h * (1.0 - NONLINEAR_STRAIN_LIMIT));
                    at_limit + slope * (depth_m - NONLINEAR_STRAIN_LIMIT * h)
                }
            }
        }
    }
}

impl ElasticFoundation {
    /// Slope `dp/dδ` of the law at compression `depth_m` (Pa/m); zero for `depth_m ≤ 0`.
    pub fn pressure_slope_pa_per_m(&self, depth_m: f64) -> f64 {
        if !(depth_m > 0.0) {
            return 0.0;
        }
        let h = self.thickness_m;
        let m = self.confined_modulus_pa;
        match self.law {
            FoundationLaw::Linear => m / h,
            FoundationLaw::Nonlinear => m / (h * (1.0 - (depth_m / h).min(NONLINEAR_STRAIN_LIMIT))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uhmwpe(law: FoundationLaw) -> ElasticFoundation {
        ElasticFoundation::new(463e6, 0.46, 5e-3, law)
    }

    #[test]
    fn linear_law_by_hand() {
        let f = uhmwpe(FoundationLaw::Linear);
        // M = 0.54 · 463e6 / (1.46 · 0.08) = 2.140582e9 Pa; K = M / 5 mm.
        assert!((f.confined_modulus_pa - 2.140_582e9).abs() < 1e4);
        assert!((f.pressure_pa(1e-4) / (f.confined_modulus_pa * 0.02) - 1.0).abs() < 1e-12);
        assert_eq!(f.pressure_pa(-1e-4), 0.0);
        assert_eq!(f.pressure_pa(f64::NAN), 0.0);
    }

    #[test]
    fn nonlinear_law_by_hand_and_its_small_strain_limit() {
        let f = uhmwpe(FoundationLaw::Nonlinear);
        let m = f.confined_modulus_pa;
        // δ = h/2: p = M·ln 2.
        assert!((f.pressure_pa(2.5e-3) - m * std::f64::consts::LN_2).abs() < 1e-3);
        // Small δ: within 0.01 % of the linear law.
        let lin = uhmwpe(FoundationLaw::Linear);
        assert!((f.pressure_pa(1e-7) / lin.pressure_pa(1e-7) - 1.0).abs() < 2e-5);
        // Continuous, increasing and finite through the strain limit and beyond the thickness.
        let below = f.pressure_pa(0.9 * 5e-3 - 1e-12);
        let above = f.pressure_pa(0.9 * 5e-3 + 1e-12);
        assert!((above - below).abs() < 1e-3 * below);
        assert!(f.pressure_pa(6e-3) > above && f.pressure_pa(6e-3).is_finite());
        // The slope is the derivative of the law.
        for d in [1e-5, 1e-3, 4e-3, 5.5e-3] {
            let numeric = (f.pressure_pa(d + 1e-9) - f.pressure_pa(d - 1e-9)) / 2e-9;
            assert!(
                (f.pressure_slope_pa_per_m(d) / numeric - 1.0).abs() < 1e-5,
                "{d}"
            );
        }
    }
}
