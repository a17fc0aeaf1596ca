//! Root finding and minimisation in one variable, for the seating search: golden-section
//! minimisation, sign-change scans and the Illinois variant of regula falsi.

/// Golden-section minimisation of `f` on `[a, b]`.
pub fn golden(mut a: f64, mut b: f64, iterations: usize, f: &mut dyn FnMut(f64) -> f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..iterations {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}

/// Root of `f` on `[a, b]`: scans `steps` equal intervals for the first sign change, then
/// [`refine`]s it to a bracket shorter than `tol`; `None` if none.
pub fn root(a: f64, b: f64, steps: usize, tol: f64, f: &mut dyn FnMut(f64) -> f64) -> Option<f64> {
    let mut x0 = a;
    let mut f0 = f(a);
    for i in 1..=steps {
        let x1 = a + (b - a) * i as f64 / steps as f64;
        let f1 = f(x1);
        if f0.is_finite() && f1.is_finite() && f0 * f1 <= 0.0 {
            return Some(refine(x0, f0, x1, f1, tol, f));
        }
        x0 = x1;
        f0 = f1;
    }
    None
}

/// Root of `f` near `x0`: steps of `step` outwards on both sides (within `[lo, hi]`) until the
/// sign changes, then [`refine`] to `tol`; `None` if none.
pub fn root_near(
    x0: f64,
    (step, tol): (f64, f64),
    lo: f64,
    hi: f64,
    f: &mut dyn FnMut(f64) -> f64,
) -> Option<f64> {
    let f0 = f(x0);
    let mut last = [(x0, f0), (x0, f0)];
    let steps = ((hi - lo) / step).ceil() as usize;
    for k in 1..=steps {
        for (side, dir) in [(0, 1.0), (1, -1.0)] {
            let x = x0 + dir * step * k as f64;
            if !(lo..=hi).contains(&x) {
                continue;
            }
            let fx = f(x);
            let (xp, fp) = last[side];
            if fp.is_finite() && fx.is_finite() && fp * fx <= 0.0 {
                return Some(refine(xp, fp, x, fx, tol, f));
            }
            last[side] = (x, fx);
        }
    }
    None
}

/// Refines a bracketed root (`fa·fb ≤ 0`, both finite) by the Illinois variant of regula
/// falsi until the bracket is shorter than `tol`; where `f` is not finite it halves the
/// bracket instead.
pub fn refine(
    mut a: f64,
    mut fa: f64,
    mut b: f64,
    mut fb: f64,
    tol: f64,
    f: &mut dyn FnMut(f64) -> f64,
) -> f64 {
    for _ in 0..100 {
        if fb == 0.0 || (b - a).abs() < tol {
            return b;
        }
        if fa == 0.0 {
            return a;
        }
        let secant = b - fb * (b - a) / (fb - fa);
        let c = if secant.is_finite() && secant > a.min(b) && secant < a.max(b) {
            secant
        } else {
            0.5 * (a + b)
        };
        let fc = f(c);
        if !fc.is_finite() {
            // Undefined there: keep the half with the finite end `b`.
            (a, fa) = (c, fa);
            continue;
        }
        if fc * fb < 0.0 {
            (a, fa) = (b, fb);
        } else {
            fa *= 0.5;
        }
        (b, fb) = (c, fc);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_finds_a_parabola_minimum() {
        // (x − 0.3)² on [−1, 1]: after 60 iterations the bracket is 2·0.618⁶⁰ ≈ 6e-13 wide.
        let x = golden(-1.0, 1.0, 60, &mut |x| (x - 0.3).powi(2));
        assert!((x - 0.3).abs() < 1e-9, "{x}");
    }

    #[test]
    fn roots_are_bracketed_and_refined() {
        let mut calls = 0;
        let mut cubic = |x: f64| {
            calls += 1;
            x * x * x - 2.0
        };
        let r = root(0.0, 3.0, 6, 1e-12, &mut cubic).unwrap();
        assert!((r - 2f64.cbrt()).abs() < 1e-12, "{r}");
        assert!(
            calls < 60,
            "Illinois converges superlinearly: {calls} calls"
        );
        assert!(root(0.0, 1.0, 4, 1e-12, &mut |x| x + 1.0).is_none());
        // Nearest to x0 on either side: cos has roots at ±π/2; from 1.2 the one at π/2.
        let r = root_near(1.2, (0.1, 1e-12), -3.0, 3.0, &mut f64::cos).unwrap();
        assert!((r - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let r = root_near(-1.2, (0.1, 1e-12), -3.0, 3.0, &mut f64::cos).unwrap();
        assert!((r + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn refine_steps_over_undefined_points() {
        // Undefined (NaN) below 0.5: the bracket halves until the secant is usable.
        let mut f = |x: f64| if x < 0.5 { f64::NAN } else { x - 0.7 };
        let r = refine(0.0, -0.7, 1.0, 0.3, 1e-12, &mut f);
        assert!((r - 0.7).abs() < 1e-12, "{r}");
    }
}
