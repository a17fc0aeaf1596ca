//! [`fit_cubic`]: weighted least-squares cubic in the flexion angle, the form of thesis
//! Eq. 4.3.

use kneesim_analytic::CubicFit;
use nalgebra::{Matrix4, Vector4};

/// Centre and half-width (°) of the scaled variable `t = (α − 70°)/50°` in which the normal
/// equations are solved; `α³` up to 120³ would make them ill-conditioned.
const CENTRE_DEG: f64 = 70.0;
const HALF_WIDTH_DEG: f64 = 50.0;

/// Fits `f(α) = C1 + C2·α + C3·α² + C4·α³` (α in degrees, the convention of thesis Eq. 4.3 and
/// [`CubicFit`]) to `(α_deg, value, weight)` points by weighted least squares. The returned
/// `sd` is the weighted RMS residual `sqrt(Σ w r² / Σ w)`.
///
/// `None` with fewer than 4 points of positive finite weight at distinct angles, or when the
/// system is singular. Deterministic: the sums run in the order of `points`.
pub fn fit_cubic(points: &[(f64, f64, f64)]) -> Option<CubicFit> {
    let usable: Vec<(f64, f64, f64)> = points
        .iter()
        .copied()
        .filter(|&(a, v, w)| a.is_finite() && v.is_finite() && w.is_finite() && w > 0.0)
        .collect();
    let mut angles: Vec<f64> = usable.iter().map(|p| p.0).collect();
    angles.sort_by(f64::total_cmp);
    angles.dedup();
    if angles.len() < 4 {
        return None;
    }
    let mut m = Matrix4::<f64>::zeros();
    let mut rhs = Vector4::<f64>::zeros();
    for &(a, v, w) in &usable {
        let t = (a - CENTRE_DEG) / HALF_WIDTH_DEG;
        let basis = Vector4::new(1.0, t, t * t, t * t * t);
        m += basis * basis.transpose() * w;
        rhs += basis * (v * w);
    }
    let b = m.lu().solve(&rhs)?;
    if !b.iter().all(|x| x.is_finite()) {
        return None;
    }
    // Expand Σ b_k ((α − c)/h)^k into powers of α: ((α − c)/h)^k = h^−k Σ_j C(k,j) α^j (−c)^(k−j).
    let binom = [
        [1.0, 0.0, 0.0, 0.0],
        [1.0, 1.0, 0.0, 0.0],
        [1.0, 2.0, 1.0, 0.0],
        [1.0, 3.0, 3.0, 1.0],
    ];
    let mut c = [0.0f64; 4];
    for k in 0..4 {
        let scale = b[k] / HALF_WIDTH_DEG.powi(k as i32);
        for j in 0..=k {
            c[j] += scale * binom[k][j] * (-CENTRE_DEG).powi((k - j) as i32);
        }
    }
    let fit = CubicFit::new(c[0], c[1], c[2], c[3], None);
    let (mut sum_wr2, mut sum_w) = (0.0, 0.0);
    for &(a, v, w) in &usable {
        let r = v - evaluate(&fit, a);
        sum_wr2 += w * r * r;
        sum_w += w;
    }
    let fit = CubicFit::new(c[0], c[1], c[2], c[3], Some((sum_wr2 / sum_w).sqrt()));
    fit.is_valid().then_some(fit)
}

/// `C1 + C2·α + C3·α² + C4·α³` at `alpha_deg` (°); unlike [`CubicFit::value_at`] it needs no
/// range-checked angle, so it can be drawn outside 0°–160° too.
pub fn evaluate(fit: &CubicFit, alpha_deg: f64) -> f64 {
    fit.c1 + alpha_deg * (fit.c2 + alpha_deg * (fit.c3 + alpha_deg * fit.c4))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Thesis Eq. 4.3 sampled at 20°, 21°, … 120° is recovered to rounding.
    #[test]
    fn recovers_eq_4_3() {
        let eq = CubicFit::new(0.226, -4.113e-3, 1.235e-4, -5.16e-7, None);
        let pts: Vec<_> = (20..=120)
            .map(|a| (a as f64, evaluate(&eq, a as f64), 1.0 + (a % 3) as f64))
            .collect();
        let f = fit_cubic(&pts).unwrap();
        for (got, want) in [(f.c1, eq.c1), (f.c2, eq.c2), (f.c3, eq.c3), (f.c4, eq.c4)] {
            assert!(
                (got - want).abs() <= 1e-9 * want.abs().max(1e-3),
                "{got} vs {want}"
            );
        }
        assert!(f.sd.unwrap() < 1e-12);
    }

    /// Weights matter: a point with zero weight is ignored, and the weighted RMS residual of a
    /// line through ±1 alternating noise is 1.
    #[test]
    fn weights_and_residual() {
        let mut pts: Vec<_> = (0..10)
            .map(|i| {
                (
                    20.0 + 10.0 * i as f64,
                    0.5 + if i % 2 == 0 { 1.0 } else { -1.0 },
                    1.0,
                )
            })
            .collect();
        let f = fit_cubic(&pts).unwrap();
        assert!(f.sd.unwrap() > 0.8 && f.sd.unwrap() <= 1.0);
        pts.push((200.0, 1e6, 0.0));
        assert_eq!(fit_cubic(&pts), Some(f));
    }

    #[test]
    fn too_few_points() {
        let pts = [
            (20.0, 0.1, 1.0),
            (30.0, 0.2, 1.0),
            (30.0, 0.3, 1.0),
            (40.0, 0.2, 1.0),
        ];
        assert!(fit_cubic(&pts).is_none());
        assert!(fit_cubic(&[]).is_none());
    }
}
