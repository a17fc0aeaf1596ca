//! Standard vs non-standard squat: Table 4.1- and Table 4.2-style comparisons.

use crate::{
    AnalyticError, Fekete2013Squat, ForceDifferences, Mason2008Forces, Mason2008StandardSquat,
    Table41Row, Table42Comparison, percentage_difference,
};

/// The two squat models side by side: the non-standard squat of Fekete 2013
/// ([`Fekete2013Squat`]) and the standard squat of Mason et al. 2008
/// ([`Mason2008StandardSquat`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SquatComparison {
    /// The non-standard (moving centre of gravity) model.
    pub fekete: Fekete2013Squat,
    /// The standard-squat model.
    pub mason: Mason2008StandardSquat,
}

impl SquatComparison {
    /// The two models with the given parameters.
    #[must_use]
    pub fn new(fekete: Fekete2013Squat, mason: Mason2008StandardSquat) -> Self {
        Self { fekete, mason }
    }

    /// Mason et al.'s force chain (Eqs. 2.6, 2.9, 2.10) driven by the moving-centre-of-gravity
    /// net knee moment of Eq. 4.1 — the "standard squat model with the effect of moving COG"
    /// of thesis Fig. 4.1 and §4.1.1 (BW).
    ///
    /// # Errors
    /// Range and singularity errors of the two models.
    pub fn mason_with_moving_cog(
        &self,
        flexion_deg: f64,
    ) -> Result<Mason2008Forces, AnalyticError> {
        let moment = self.fekete.net_knee_moment_per_bw_m(flexion_deg)?;
        self.mason.forces_with_moment(flexion_deg, moment)
    }

    /// ΔK = (1 − K_non/K_std)·100 (Eq. 4.2) at any angle in `(0°, 120°]`, in the form of
    /// Table 4.1: ΔM_N, and ΔFq, ΔFpt, ΔFpf both for Mason et al.'s model with the Eq. 4.1
    /// moment and for the Fekete 2013 forces (see [`Table41Row`]).
    ///
    /// # Errors
    /// Range errors; [`AnalyticError::UndefinedPercentageDifference`] at 0°, where every
    /// standard-squat quantity is zero.
    pub fn table_4_1_row(&self, flexion_deg: f64) -> Result<Table41Row, AnalyticError> {
        let std = self.mason.forces(flexion_deg)?;
        let moving = self.mason_with_moving_cog(flexion_deg)?;
        let fek = self.fekete.forces(flexion_deg)?;
        let diff = |non: (f64, f64, f64)| -> Result<ForceDifferences, AnalyticError> {
            Ok(ForceDifferences {
                fq_pct: percentage_difference(non.0, std.fq_bw)?,
                fpt_pct: percentage_difference(non.1, std.fpt_bw)?,
                fpf_pct: percentage_difference(non.2, std.fpf_bw)?,
            })
        };
        Ok(Table41Row {
            flexion_deg,
            net_moment_pct: percentage_difference(
                moving.net_moment_per_bw_m,
                std.net_moment_per_bw_m,
            )?,
            mason_with_moving_cog: diff((moving.fq_bw, moving.fpt_bw, moving.fpf_bw))?,
            fekete_vs_mason: diff((fek.fq_bw, fek.fpt_bw, fek.fpf_bw))?,
        })
    }

    /// ΔYs (%) in the form of thesis Table 3.8: Ys (Eq. 3.37) against Mason et al.'s moment
    /// arm `d = l30·sin(α/2)` (Eq. 2.4).
    ///
    /// # Errors
    /// Range errors; [`AnalyticError::UndefinedPercentageDifference`] at 0°.
    pub fn delta_ys_pct(&self, flexion_deg: f64) -> Result<f64, AnalyticError> {
        percentage_difference(
            self.fekete.ys_m(flexion_deg)?,
            self.mason.moment_arm_m(flexion_deg)?,
        )
    }

    /// A Table 4.2-style comparison with the literature at `flexion_deg` (the thesis uses
    /// 90°; the literature values are 90° values regardless).
    ///
    /// # Errors
    /// Range and singularity errors of the two models.
    pub fn table_4_2(&self, flexion_deg: f64) -> Result<Table42Comparison, AnalyticError> {
        Ok(Table42Comparison::new(
            self.fekete.forces(flexion_deg)?,
            self.mason.forces(flexion_deg)?,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    // Hand values (tools/hand_check.py), ΔK = (1 − K_non/K_std)·100:
    // 30°: M_k/BW = 0.5·0.45·0.794·sin15.33° = 0.0472311, M_N/BW = 0.5·0.45·sin15° = 0.0582343
    //   → ΔM_N = 18.89 %; Fekete vs Mason: ΔFq = (1 − 1.279977/1.298134)·100 = 1.40 %,
    //   ΔFpt = 18.27 %, ΔFpf = 11.13 %.
    // 60°: ΔM_N = 15.78 %; 90°: 18.90 %; 120°: 31.18 %.
    // 90°: ΔFq = (1 − 3.496842/6.568911)·100 = 46.77 %, ΔFpt = −16.21 %, ΔFpf = 23.76 %.
    #[test]
    fn table_4_1_hand_values() {
        let c = SquatComparison::default();
        let r = c.table_4_1_row(30.0).unwrap();
        assert_relative_eq!(r.net_moment_pct, 18.8953, epsilon = 1e-3);
        assert_relative_eq!(r.fekete_vs_mason.fq_pct, 1.3987, epsilon = 1e-3);
        assert_relative_eq!(r.fekete_vs_mason.fpt_pct, 18.2654, epsilon = 1e-3);
        assert_relative_eq!(r.fekete_vs_mason.fpf_pct, 11.1258, epsilon = 1e-3);
        for (deg, dm) in [(60.0, 15.7810), (90.0, 18.8970), (120.0, 31.1837)] {
            let r = c.table_4_1_row(deg).unwrap();
            assert_relative_eq!(r.net_moment_pct, dm, epsilon = 1e-3);
            // Mason's Fq, Fpt, Fpf are all M/L_eff × f(α): each Δ equals ΔM_N.
            assert_relative_eq!(r.mason_with_moving_cog.fq_pct, dm, epsilon = 1e-3);
            assert_relative_eq!(r.mason_with_moving_cog.fpt_pct, dm, epsilon = 1e-3);
            assert_relative_eq!(r.mason_with_moving_cog.fpf_pct, dm, epsilon = 1e-3);
        }
        let r = c.table_4_1_row(90.0).unwrap();
        assert_relative_eq!(r.fekete_vs_mason.fq_pct, 46.7667, epsilon = 1e-3);
        assert_relative_eq!(r.fekete_vs_mason.fpt_pct, -16.2138, epsilon = 1e-3);
        assert_relative_eq!(r.fekete_vs_mason.fpf_pct, 23.7599, epsilon = 1e-3);
        assert!(matches!(
            c.table_4_1_row(0.0),
            Err(AnalyticError::UndefinedPercentageDifference { .. })
        ));
    }

    // Table 3.8 form: ΔYs(40°) = 1 − 0.45·0.772·sin21.48°/(0.45·sin20°) = 17.35 %,
    // ΔYs(80°) = 16.98 %, ΔYs(120°) = 31.18 % (printed: 21 %, 25 %, 31 %).
    #[test]
    fn delta_ys_hand_values() {
        let c = SquatComparison::default();
        assert_relative_eq!(c.delta_ys_pct(40.0).unwrap(), 17.35, epsilon = 5e-3);
        assert_relative_eq!(c.delta_ys_pct(80.0).unwrap(), 16.98, epsilon = 5e-3);
        assert_relative_eq!(c.delta_ys_pct(120.0).unwrap(), 31.18, epsilon = 5e-3);
        assert!(c.delta_ys_pct(160.0).is_err());
    }

    #[test]
    fn table_4_2_statistics() {
        let t = SquatComparison::default().table_4_2(90.0).unwrap();
        // Recomputed literature means: Fpf (5.4+7.4+2.7+3.5+2.5+3.9)/6 = 4.2333, Fpt 3.9,
        // Ftf 5.45, Fq 43/8 = 5.375; sample SDs 1.8651, 2.1633, 1.4617, 2.0624.
        assert_relative_eq!(t.literature_mean.fpf, 4.233333, epsilon = 1e-6);
        assert_relative_eq!(t.literature_mean.fq, 5.375, epsilon = 1e-12);
        assert_relative_eq!(t.literature_sd.fpf, 1.865118, epsilon = 1e-6);
        assert_relative_eq!(t.literature_sd.fq, 2.062419, epsilon = 1e-6);
        assert_eq!(t.literature_count, [8, 3, 6, 4]);
        // Printed present model vs printed mean/SD: Fq (3.52 − 5.37)/2.06 = −0.898.
        assert_relative_eq!(t.printed_present_model_z.fq, -0.898058, epsilon = 1e-6);
        assert_relative_eq!(t.fekete.fpf_bw, 4.941613082, max_relative = 1e-8);
    }
}
