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

/// Root of `f` near `x0` by secant steps: from `x0` along `slope` (an estimate of `f′`, or
/// `None` for a first step of `step`), at most [`SECANT_STEPS`] secant steps within `[lo, hi]`,
/// each tested by a bracket of width `0.9·tol` centred on it, which [`refine`] then accepts
/// at once. Falls back to [`root_near`] from `x0` when `f` is not finite on the way or the
/// steps do not close in. With the root, the secant slope of the last step (for the next
/// search's `slope`).
///
/// For a root that moves a little between calls (the patella's rotation along the trochlea
/// as its tilt changes) this costs about 4 evaluations, where stepping out by `step` and
/// refining a bracket of that width costs 6–60.
pub fn root_by_secant(
    x0: f64,
    slope: Option<f64>,
    (step, tol): (f64, f64),
    lo: f64,
    hi: f64,
    f: &mut dyn FnMut(f64) -> f64,
) -> Option<(f64, Option<f64>)> {
    let f0 = f(x0);
    let first = match slope {
        Some(k) if k.is_finite() && k != 0.0 => x0 - f0 / k,
        _ => x0 + step,
    };
    if f0.is_finite() && (lo..=hi).contains(&first) {
        let (mut a, mut b) = ((x0, f0), (first, f(first)));
        for _ in 0..SECANT_STEPS {
            if !b.1.is_finite() {
                break;
            }
            let k = (b.1 - a.1) / (b.0 - a.0);
            if b.1 == 0.0 {
                return Some((b.0, Some(k)));
            }
            let next = b.0 - b.1 / k;
            let half = 0.45 * tol;
            let (l, r) = (next - half, next + half);
            if !(next.is_finite() && l >= lo && r <= hi) {
                break;
            }
            let (fl, fr) = (f(l), f(r));
            if fl.is_finite() && fr.is_finite() && fl * fr <= 0.0 {
                return Some((refine(l, fl, r, fr, tol, f), Some(k)));
            }
            // Not closed in yet: on from the newest point, the end nearer the root.
            a = b;
            b = if fl.abs() < fr.abs() {
                (l, fl)
            } else {
                (r, fr)
            };
        }
    }
    root_near(x0, (step, tol), lo, hi, f).map(|x| (x, None))
}

/// Secant steps [`root_by_secant`] takes before it falls back to stepping.
const SECANT_STEPS: usize = 4;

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
    fn secant_roots_close_in_fast_and_fall_back_when_they_cannot() {
        // A nearly linear function whose root moved from 0.30 to 0.31: two secant steps, each
        // tested by a bracket of two calls (the stepping search from 0.30 by 0.05: 8 calls).
        let mut calls = 0;
        let mut f = |x: f64| {
            calls += 1;
            2.0 * (x - 0.31) + 0.1 * (x - 0.31).powi(2)
        };
        let (r, k) = root_by_secant(0.30, Some(2.0), (0.05, 1e-9), -1.0, 1.0, &mut f).unwrap();
        assert!((r - 0.31).abs() < 1e-9, "{r}");
        assert!((k.unwrap() - 2.0).abs() < 0.01);
        assert!(calls <= 6, "{calls} calls");
        // Without a slope it starts with one step.
        let (r, _) = root_by_secant(0.0, None, (0.05, 1e-12), -1.0, 1.0, &mut |x| {
            x * x * x - 0.001
        })
        .unwrap();
        assert!((r - 0.1).abs() < 1e-12, "{r}");
        // Undefined beyond 0.2: the secant's first step lands there, the stepping search
        // finds the root instead.
        let mut g = |x: f64| if x > 0.2 { f64::NAN } else { x - 0.15 };
        let (r, k) = root_by_secant(0.0, Some(0.1), (0.01, 1e-12), -1.0, 1.0, &mut g).unwrap();
        assert!((r - 0.15).abs() < 1e-12 && k.is_none(), "{r} {k:?}");
        // No root at all.
        assert!(root_by_secant(0.0, Some(1.0), (0.1, 1e-9), -1.0, 1.0, &mut |_| 1.0).is_none());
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
