//! The analytical-kinetical model of the non-standard squat (Fekete 2013 thesis §3.3, §4.1).

use crate::{AnalyticError, Fekete2013Forces, Fekete2013Parameters, FlexionAngle, SquatGeometry};

/// The closed-form, quasi-static, sagittal-plane model of the **non-standard squat** (trunk
/// leaning, so the centre of gravity moves horizontally) of G. Fekete, *Kinetics and kinematics
/// of the human knee joint under standard and non-standard squat movement*, PhD thesis, Szent
/// István University, 2013, §3.3 (equations), §3.4 (Table 3.6 parameters) and §4.1 (results).
///
/// With α the flexion angle, the Table 3.6 fits λ1(α), λ3(α), β(α), φ(α), the constants
/// λt, λp, λf, and γ = φ·α, δ = α − γ, the forces per body weight are the printed equations:
///
/// * Eq. 3.3 — `Fpt/BW = λ1·sinγ / (λp·sinβ + λt·cosβ)`
/// * Eq. 3.6 — `φ_tf = atan( ((λ1 − λp)·tanβ − λt)·tanγ / (λ1·tanγ + λp·tanβ + λt) )`
/// * Eq. 3.7 — `Ftf/BW = (Fpt/BW)·cosβ/cosφ_tf + cosγ/cosφ_tf`
/// * Eq. 3.9 (ψ = 0) — `Fq/BW = λ3·sin(α − γ)/λf`
/// * Eq. 3.12 — `Fpf/BW = √(Fq² + Fpt² − 2·Fq·Fpt·cos(β + δ + γ))/BW`
///
/// and the dimensional quantities
///
/// * Eq. 3.37 — `Ys = l30·λ3·sin(α − γ)` (m), the horizontal distance of the line of action of
///   BW from the knee (the moment arm of the net knee moment),
/// * Eq. 4.1 — `M_k = 0.5·BW·Ys` (N·m), the net knee moment of the standard-squat model of
///   Mason et al. 2008 (Eq. 2.5) with the moment arm replaced by Ys.
///
/// Eqs. 3.6 and 3.7 were checked against the equilibrium equations 3.4–3.5 they come from
/// (they are equivalent whenever `cosβ`, `cosγ` and the Eq. 3.6 denominator are positive;
/// otherwise an error is returned), and Eq. 3.12 against 3.10–3.11. Note `β + δ + γ = β + α`.
///
/// ```
/// use kneesim_analytic::Fekete2013Squat;
/// let f = Fekete2013Squat::default().forces(90.0)?; // flexion in degrees
/// assert!((f.fq_bw - 3.4968).abs() < 1e-4);          // quadriceps force per BW
/// assert!(Fekete2013Squat::default().forces(130.0).is_err()); // no extrapolation
/// # Ok::<(), kneesim_analytic::AnalyticError>(())
/// ```
///
/// Valid for `0° ≤ α ≤ 120°` (the thesis's applicability limit; the λ fits were observed over
/// 40°–160°); other angles give [`AnalyticError::FlexionOutOfRange`].
///
/// # Discrepancies with the thesis's own numbers
///
/// The equations are evaluated as printed, not tuned to the thesis's tables. They differ from
/// them as follows (details and hypotheses in `DISCREPANCIES.md` beside `Cargo.toml`):
///
/// * Table 4.2 at 90° prints Fpf 3.51, Fpt 3.9, Ftf 4.86, Fq 3.52 BW; the equations give
///   **4.942**, 4.025, 4.968, 3.497 BW.
/// * §4.1.2 quotes peaks Fpt 6.8, Ftf 7.8 BW at 120° and Fpf ≈ 3.6 BW near 110°; the equations
///   give 7.405, 8.389 and **8.809** BW, all at 120°.
/// * Fq is 3.634 BW at 120° as the thesis says ("3.63 BW"), but its maximum is 3.700 BW at
///   109.4°, not at 120°.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Fekete2013Squat {
    parameters: Fekete2013Parameters,
}

impl Fekete2013Squat {
    /// A model with the given parameters.
    ///
    /// # Errors
    /// [`AnalyticError::InvalidParameter`] if [`Fekete2013Parameters::validate`] fails.
    pub fn new(parameters: Fekete2013Parameters) -> Result<Self, AnalyticError> {
        parameters.validate()?;
        Ok(Self { parameters })
    }

    /// The parameters in use.
    #[must_use]
    pub fn parameters(&self) -> &Fekete2013Parameters {
        &self.parameters
    }

    /// The Table 3.6 quantities at `flexion_deg` (°).
    ///
    /// # Errors
    /// Range errors of [`FlexionAngle::from_degrees`].
    pub fn geometry(&self, flexion_deg: f64) -> Result<SquatGeometry, AnalyticError> {
        let flexion = FlexionAngle::from_degrees(flexion_deg)?;
        Ok(SquatGeometry::nominal(&self.parameters, flexion))
    }

    /// All four forces per BW (Eqs. 3.3, 3.6, 3.7, 3.9, 3.12) at `flexion_deg` (°).
    ///
    /// # Errors
    /// Range errors of [`FlexionAngle::from_degrees`]; [`AnalyticError::Singular`] /
    /// [`AnalyticError::InvalidParameter`] as [`Fekete2013Squat::forces_with_geometry`].
    pub fn forces(&self, flexion_deg: f64) -> Result<Fekete2013Forces, AnalyticError> {
        let flexion = FlexionAngle::from_degrees(flexion_deg)?;
        Self::forces_with_geometry(flexion, &SquatGeometry::nominal(&self.parameters, flexion))
    }

    /// The forces per BW for an explicit geometry (used for sensitivities and Monte Carlo).
    ///
    /// # Errors
    /// * [`AnalyticError::InvalidParameter`] if the geometry is not admissible
    ///   ([`SquatGeometry::is_admissible`]);
    /// * [`AnalyticError::Singular`] if `λp·sinβ + λt·cosβ ≤ 0` (Eq. 3.3: the patellar tendon
    ///   would have to push), if `cosβ ≤ 0` or `cosγ ≤ 0` (tangents of Eq. 3.6 undefined), or if
    ///   the Eq. 3.6 denominator `λ1·tanγ + λp·tanβ + λt ≤ 0` (the printed arctangent would
    ///   pick the wrong branch: the tibiofemoral force would not compress the tibia).
    pub fn forces_with_geometry(
        flexion: FlexionAngle,
        geometry: &SquatGeometry,
    ) -> Result<Fekete2013Forces, AnalyticError> {
        check_admissible(geometry)?;
        let flexion_deg = flexion.degrees();
        let alpha = flexion.radians();
        let SquatGeometry {
            lambda1: l1,
            lambda3: l3,
            beta_rad: beta,
            phi,
            lambda_t: lt,
            lambda_p: lp,
            lambda_f: lf,
        } = *geometry;
        let gamma = phi * alpha;
        let delta = alpha - gamma;

        // Eq. 3.3.
        let tendon_arm = lp * beta.sin() + lt * beta.cos();
        if tendon_arm <= 0.0 {
            return Err(AnalyticError::Singular {
                quantity: "Fpt (Eq. 3.3)",
                flexion_deg,
                reason: "λp·sinβ + λt·cosβ ≤ 0: the patellar tendon would have to push",
            });
        }
        let fpt = l1 * gamma.sin() / tendon_arm;

        // Eq. 3.6.
        if beta.cos() <= 0.0 || gamma.cos() <= 0.0 {
            return Err(AnalyticError::Singular {
                quantity: "φ_tf (Eq. 3.6)",
                flexion_deg,
                reason: "|β| or γ reaches 90°, tanβ or tanγ is undefined",
            });
        }
        let (tan_b, tan_g) = (beta.tan(), gamma.tan());
        let numerator = ((l1 - lp) * tan_b - lt) * tan_g;
        let denominator = l1 * tan_g + lp * tan_b + lt;
        if denominator <= 0.0 {
            return Err(AnalyticError::Singular {
                quantity: "φ_tf (Eq. 3.6)",
                flexion_deg,
                reason: "λ1·tanγ + λp·tanβ + λt ≤ 0: the tibiofemoral force would not compress",
            });
        }
        let phi_tf = (numerator / denominator).atan();

        // Eq. 3.7 (cos φ_tf > 0 since |φ_tf| < 90°).
        let ftf = fpt * beta.cos() / phi_tf.cos() + gamma.cos() / phi_tf.cos();

        // Eq. 3.9 (ψ = 0).
        let fq = l3 * (alpha - gamma).sin() / lf;

        // Eq. 3.12; the radicand is a squared length, ≥ 0 up to rounding.
        let radicand = fq * fq + fpt * fpt - 2.0 * fq * fpt * (beta + delta + gamma).cos();
        let fpf = radicand.max(0.0).sqrt();

        Ok(Fekete2013Forces {
            flexion_deg,
            geometry: *geometry,
            gamma_rad: gamma,
            delta_rad: delta,
            phi_tf_rad: phi_tf,
            fpt_bw: fpt,
            ftf_bw: ftf,
            fq_bw: fq,
            fpf_bw: fpf,
        })
    }

    /// Quadriceps tendon force per BW for a quadriceps line of action at angle ψ to the femoral
    /// axis, from the femoral moment equation Eq. 3.8,
    /// `0 = lf·Fq·cosψ + l30·Fq·sinψ − l3·BW·sinδ`, i.e.
    /// `Fq/BW = λ3·sinδ / (λf·cosψ + sinψ)` (BW). With `psi_deg = 0` this is Eq. 3.9, the case
    /// the thesis (and [`Fekete2013Squat::forces`]) uses. Only Fq is given for ψ ≠ 0: the
    /// patella equilibrium Eqs. 3.10–3.12 are printed for ψ = 0 only.
    ///
    /// # Errors
    /// Range errors for `flexion_deg`; [`AnalyticError::NonFinite`] /
    /// [`AnalyticError::InvalidParameter`] if `psi_deg` is not finite or `|ψ| ≥ 90°`;
    /// [`AnalyticError::Singular`] if `λf·cosψ + sinψ ≤ 0`.
    pub fn quadriceps_bw_with_psi(
        &self,
        flexion_deg: f64,
        psi_deg: f64,
    ) -> Result<f64, AnalyticError> {
        let flexion = FlexionAngle::from_degrees(flexion_deg)?;
        if !psi_deg.is_finite() {
            return Err(AnalyticError::NonFinite {
                name: "psi_deg",
                value: psi_deg,
            });
        }
        if psi_deg.abs() >= 90.0 {
            return Err(AnalyticError::InvalidParameter {
                name: "psi_deg",
                value: psi_deg,
                reason: "the quadriceps angle ψ must satisfy |ψ| < 90°",
            });
        }
        let g = SquatGeometry::nominal(&self.parameters, flexion);
        check_admissible(&g)?;
        let psi = psi_deg.to_radians();
        let delta = flexion.radians() * (1.0 - g.phi);
        let arm = g.lambda_f * psi.cos() + psi.sin();
        if arm <= 0.0 {
            return Err(AnalyticError::Singular {
                quantity: "Fq (Eq. 3.8)",
                flexion_deg,
                reason: "λf·cosψ + sinψ ≤ 0: the quadriceps has no extending moment arm",
            });
        }
        Ok(g.lambda3 * delta.sin() / arm)
    }

    /// Horizontal distance between the knee and the line of action of BW, Eq. 3.37:
    /// `Ys(α) = l30·λ3(α)·sin(α − γ)` (m), with l30 = `femur_length_m`.
    ///
    /// # Errors
    /// Range errors of [`FlexionAngle::from_degrees`].
    pub fn ys_m(&self, flexion_deg: f64) -> Result<f64, AnalyticError> {
        let flexion = FlexionAngle::from_degrees(flexion_deg)?;
        let g = SquatGeometry::nominal(&self.parameters, flexion);
        let alpha = flexion.radians();
        Ok(self.parameters.femur_length_m * g.lambda3 * (alpha - g.phi * alpha).sin())
    }

    /// Net knee moment per body weight with the moving centre of gravity, Eq. 4.1 divided by
    /// BW: `M_k/BW = 0.5·Ys(α) = 0.5·l30·λ3·sin(α − γ)` (m) (i.e. N·m per N of BW).
    ///
    /// # Errors
    /// Range errors of [`FlexionAngle::from_degrees`].
    pub fn net_knee_moment_per_bw_m(&self, flexion_deg: f64) -> Result<f64, AnalyticError> {
        Ok(0.5 * self.ys_m(flexion_deg)?)
    }

    /// Net knee moment with the moving centre of gravity, Eq. 4.1:
    /// `M_k = 0.5·BW·l30·λ3·sin(α − γ)` (N·m), for a body weight `body_weight_n` (N).
    ///
    /// # Errors
    /// Range errors; [`AnalyticError::InvalidParameter`] if the body weight is negative or not
    /// finite.
    pub fn net_knee_moment_nm(
        &self,
        flexion_deg: f64,
        body_weight_n: f64,
    ) -> Result<f64, AnalyticError> {
        check_body_weight(body_weight_n)?;
        Ok(body_weight_n * self.net_knee_moment_per_bw_m(flexion_deg)?)
    }
}

/// Rejects a body weight that is negative or not finite.
pub(crate) fn check_body_weight(body_weight_n: f64) -> Result<(), AnalyticError> {
    if body_weight_n.is_finite() && body_weight_n >= 0.0 {
        Ok(())
    } else {
        Err(AnalyticError::InvalidParameter {
            name: "body_weight_n",
            value: body_weight_n,
            reason: "body weight must be a non-negative finite force in newtons",
        })
    }
}

fn check_admissible(g: &SquatGeometry) -> Result<(), AnalyticError> {
    let checks: [(&'static str, f64, bool); 7] = [
        ("lambda1", g.lambda1, g.lambda1 > 0.0),
        ("lambda3", g.lambda3, g.lambda3 > 0.0),
        ("lambda_t", g.lambda_t, g.lambda_t > 0.0),
        ("lambda_p", g.lambda_p, g.lambda_p > 0.0),
        ("lambda_f", g.lambda_f, g.lambda_f > 0.0),
        ("phi", g.phi, (0.0..=1.0).contains(&g.phi)),
        ("beta_rad", g.beta_rad, g.beta_rad.is_finite()),
    ];
    for (name, value, ok) in checks {
        if !ok {
            return Err(AnalyticError::InvalidParameter {
                name,
                value,
                reason: "inadmissible geometry: λ's must be positive, 0 ≤ φ ≤ 1, all finite",
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn model() -> Fekete2013Squat {
        Fekete2013Squat::default()
    }

    // Hand values: tools/hand_check.py, an independent evaluation of the printed equations.
    //
    // α = 90°: λ1 = 0.492 + 0.0024·90 = 0.708, λ3 = 0.86 − 0.0022·90 = 0.662,
    //   β = 26.56 − 0.3861·90 = −8.189°, φ = 0.567 − 0.0026·90 = 0.333, γ = 29.97°, δ = 60.03°.
    //   Fpt = 0.708·sin29.97° / (0.1475·sin(−8.189°) + 0.11·cos8.189°)
    //       = 0.353659 / (−0.021009 + 0.108879) = 4.025086
    //   Fq  = 0.662·sin60.03° / 0.164 = 3.496842
    //   Fpf = √(3.496842² + 4.025086² − 2·3.496842·4.025086·cos(81.811°)) = 4.941613
    //   tanφ_tf = ((0.708−0.1475)·tan(−8.189°) − 0.11)·tan29.97° /
    //             (0.708·tan29.97° + 0.1475·tan(−8.189°) + 0.11) → φ_tf = −12.47278°
    //   Ftf = (4.025086·cos8.189° + cos29.97°)/cos12.47278° = 4.967573
    #[test]
    fn hand_values_at_90_deg() {
        let f = model().forces(90.0).unwrap();
        assert_relative_eq!(f.fpt_bw, 4.025086107, max_relative = 1e-8);
        assert_relative_eq!(f.fq_bw, 3.496841768, max_relative = 1e-8);
        assert_relative_eq!(f.fpf_bw, 4.941613082, max_relative = 1e-8);
        assert_relative_eq!(f.ftf_bw, 4.967572842, max_relative = 1e-8);
        assert_relative_eq!(f.phi_tf_rad.to_degrees(), -12.47277964, max_relative = 1e-8);
        assert_relative_eq!(f.gamma_rad.to_degrees(), 29.97, max_relative = 1e-12);
    }

    // α = 30°: λ1 = 0.564, λ3 = 0.794, β = 14.977°, φ = 0.489, γ = 14.67°, δ = 15.33°.
    //   Fpt = 0.564·sin14.67°/(0.1475·sin14.977° + 0.11·cos14.977°) = 0.989278
    //   Fq = 0.794·sin15.33°/0.164 = 1.279977, Fpf = 0.908593, Ftf = 1.923074.
    #[test]
    fn hand_values_at_30_deg() {
        let f = model().forces(30.0).unwrap();
        assert_relative_eq!(f.fpt_bw, 0.9892780398, max_relative = 1e-8);
        assert_relative_eq!(f.fq_bw, 1.27997668, max_relative = 1e-8);
        assert_relative_eq!(f.fpf_bw, 0.9085927136, max_relative = 1e-8);
        assert_relative_eq!(f.ftf_bw, 1.92307391, max_relative = 1e-8);
    }

    // α = 60°: λ1 = 0.636, λ3 = 0.728, β = 3.394°, φ = 0.411, γ = 24.66°:
    //   Fpt = 2.238582, Fq = 2.567653, Fpf = 2.540800, Ftf = 3.156322.
    // α = 120°: λ1 = 0.78, λ3 = 0.596, β = −19.772°, φ = 0.255, γ = 30.6°, δ = 89.4°:
    //   Fpt = 0.78·sin30.6°/(0.1475·sin(−19.772°) + 0.11·cos19.772°) = 7.405058
    //   Fq = 0.596·sin89.4°/0.164 = 3.633947 (the thesis's "peak 3.63 BW at 120°")
    //   Fpf = 8.808910, Ftf = 8.389358.
    #[test]
    fn hand_values_at_60_and_120_deg() {
        let f = model().forces(60.0).unwrap();
        assert_relative_eq!(f.fpt_bw, 2.238581873, max_relative = 1e-8);
        assert_relative_eq!(f.fq_bw, 2.567652693, max_relative = 1e-8);
        assert_relative_eq!(f.fpf_bw, 2.540799707, max_relative = 1e-8);
        assert_relative_eq!(f.ftf_bw, 3.156321752, max_relative = 1e-8);
        let f = model().forces(120.0).unwrap();
        assert_relative_eq!(f.fpt_bw, 7.405058357, max_relative = 1e-8);
        assert_relative_eq!(f.fq_bw, 3.633947079, max_relative = 1e-8);
        assert_relative_eq!(f.fpf_bw, 8.808910286, max_relative = 1e-8);
        assert_relative_eq!(f.ftf_bw, 8.389357554, max_relative = 1e-8);
    }

    #[test]
    fn standing_gives_body_weight_through_tibia() {
        // α = 0: γ = δ = 0 → Fpt = Fq = Fpf = 0, φ_tf = 0, Ftf = cos0/cos0 = 1 BW.
        let f = model().forces(0.0).unwrap();
        assert_eq!(f.fpt_bw, 0.0);
        assert_eq!(f.fq_bw, 0.0);
        assert_eq!(f.fpf_bw, 0.0);
        assert_relative_eq!(f.ftf_bw, 1.0, max_relative = 1e-15);
    }

    #[test]
    fn satisfies_equilibrium_equations_3_4_3_5_3_10_3_11() {
        for deg in [5.0, 30.0, 47.0, 90.0, 120.0] {
            let f = model().forces(deg).unwrap();
            let (b, g, d) = (f.geometry.beta_rad, f.gamma_rad, f.delta_rad);
            let p = f.phi_tf_rad;
            // 3.4: −Ftf·cosφ + Fpt·cosβ + BW·cosγ = 0; 3.5: Ftf·sinφ − Fpt·sinβ + BW·sinγ = 0.
            let r4 = -f.ftf_bw * p.cos() + f.fpt_bw * b.cos() + g.cos();
            let r5 = f.ftf_bw * p.sin() - f.fpt_bw * b.sin() + g.sin();
            assert!(r4.abs() < 1e-12 && r5.abs() < 1e-12, "{deg}: {r4} {r5}");
            // 3.10/3.11 give the Fpf components; their magnitude is Eq. 3.12.
            let fx = f.fq_bw * d.sin() + f.fpt_bw * (g + b).sin();
            let fy = f.fq_bw * d.cos() - f.fpt_bw * (g + b).cos();
            assert_relative_eq!(fx.hypot(fy), f.fpf_bw, max_relative = 1e-12);
        }
    }

    #[test]
    fn psi_zero_is_eq_3_9() {
        let m = model();
        for deg in [0.0, 30.0, 60.0, 90.0, 120.0] {
            let fq = m.forces(deg).unwrap().fq_bw;
            assert_relative_eq!(
                m.quadriceps_bw_with_psi(deg, 0.0).unwrap(),
                fq,
                max_relative = 1e-15
            );
        }
        // ψ = 5° at 90°: 0.662·sin60.03°/(0.164·cos5° + sin5°) = 0.573482/0.250529 = 2.28904.
        assert_relative_eq!(
            m.quadriceps_bw_with_psi(90.0, 5.0).unwrap(),
            0.662 * 60.03_f64.to_radians().sin()
                / (0.164 * 5.0_f64.to_radians().cos() + 5.0_f64.to_radians().sin()),
            max_relative = 1e-12
        );
        assert!(matches!(
            m.quadriceps_bw_with_psi(90.0, -20.0),
            Err(AnalyticError::Singular { .. })
        ));
        assert!(m.quadriceps_bw_with_psi(90.0, 95.0).is_err());
        assert!(m.quadriceps_bw_with_psi(90.0, f64::NAN).is_err());
    }

    // Eq. 3.37 at 90°: Ys = 0.45·0.662·sin60.03° = 0.2580669 m; Eq. 4.1 per BW = 0.1290335 m;
    // with BW = 800 N: 103.23 N·m.
    #[test]
    fn ys_and_net_knee_moment() {
        let m = model();
        assert_relative_eq!(m.ys_m(90.0).unwrap(), 0.2580669225, max_relative = 1e-9);
        assert_relative_eq!(
            m.net_knee_moment_per_bw_m(90.0).unwrap(),
            0.1290334612,
            max_relative = 1e-9
        );
        assert_relative_eq!(
            m.net_knee_moment_nm(90.0, 800.0).unwrap(),
            103.22676896,
            max_relative = 1e-9
        );
        assert!(m.net_knee_moment_nm(90.0, -1.0).is_err());
        assert_eq!(m.ys_m(0.0).unwrap(), 0.0);
    }

    #[test]
    fn out_of_range_is_an_error_not_extrapolation() {
        let m = model();
        for deg in [-1.0, 120.5, 160.0, f64::INFINITY] {
            assert!(m.forces(deg).is_err());
            assert!(m.ys_m(deg).is_err());
            assert!(m.net_knee_moment_per_bw_m(deg).is_err());
        }
    }

    #[test]
    fn singular_geometry_is_an_error() {
        let flexion = FlexionAngle::from_degrees(120.0).unwrap();
        let mut g = SquatGeometry::nominal(&Fekete2013Parameters::default(), flexion);
        g.beta_rad = (-45.0_f64).to_radians(); // 0.1475·sin(−45°) + 0.11·cos45° < 0
        assert!(matches!(
            Fekete2013Squat::forces_with_geometry(flexion, &g),
            Err(AnalyticError::Singular { .. })
        ));
        g.beta_rad = 0.0;
        g.lambda_f = -0.1;
        assert!(matches!(
            Fekete2013Squat::forces_with_geometry(flexion, &g),
            Err(AnalyticError::InvalidParameter { .. })
        ));
    }

    #[test]
    fn continuity_across_range() {
        // No jumps: on a 0.01° grid successive values differ by less than 0.01 BW.
        let m = model();
        let mut prev = m.forces(0.0).unwrap().values();
        for i in 1..=12_000 {
            let cur = m.forces(f64::from(i) * 0.01).unwrap().values();
            for force in crate::Force::ALL {
                assert!(
                    (cur.get(force) - prev.get(force)).abs() < 0.01,
                    "{force} at {i}"
                );
            }
            prev = cur;
        }
    }
}
