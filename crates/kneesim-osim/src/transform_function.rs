//! [`TransformFunction`]: the OpenSim functions that map a coordinate to a joint axis's
//! displacement (`LinearFunction`, `Constant`, `PiecewiseLinearFunction`, `SimmSpline`,
//! `NaturalCubicSpline`, `PolynomialFunction`, `MultiplierFunction`).

/// A function of one coordinate, as OpenSim's `TransformAxis` uses to give a rotation (rad)
/// or a translation (m) from a generalised coordinate.
#[derive(Debug, Clone, PartialEq)]
pub enum TransformFunction {
    /// `LinearFunction`: `a·q + b` from `coefficients = "a b"`.
    Linear {
        /// Slope.
        slope: f64,
        /// Intercept.
        intercept: f64,
    },
    /// `Constant`: `value`, whatever `q`.
    Constant(f64),
    /// `PiecewiseLinearFunction`: straight lines between the points (constant beyond). `x`
    /// and `y` have one entry per point (the import refuses lists of unequal length; built by
    /// hand, the longer list's extra entries are ignored).
    PiecewiseLinear {
        /// Abscissae, increasing.
        x: Vec<f64>,
        /// Ordinates.
        y: Vec<f64>,
    },
    /// `SimmSpline` and `NaturalCubicSpline`: the natural cubic spline through the points
    /// (second derivative 0 at the ends), evaluated by its own cubic beyond the ends. One
    /// entry of `x` and `y` per point, as for `PiecewiseLinear`.
    NaturalCubic {
        /// Abscissae, increasing.
        x: Vec<f64>,
        /// Ordinates.
        y: Vec<f64>,
    },
    /// `PolynomialFunction`: `Σ cᵢ q^(n−i)` from `coefficients` (highest power first, as
    /// SimTK's `Function::Polynomial`).
    Polynomial(Vec<f64>),
    /// `MultiplierFunction`: `scale · f(q)`.
    Multiplier {
        /// The factor.
        scale: f64,
        /// The wrapped function.
        function: Box<TransformFunction>,
    },
}

impl TransformFunction {
    /// The value at `q`.
    pub fn value(&self, q: f64) -> f64 {
        match self {
            Self::Linear { slope, intercept } => slope * q + intercept,
            Self::Constant(v) => *v,
            Self::PiecewiseLinear { x, y } => piecewise_linear(x, y, q),
            Self::NaturalCubic { x, y } => natural_cubic(x, y, q),
            Self::Polynomial(c) => c.iter().fold(0.0, |acc, c| acc * q + c),
            Self::Multiplier { scale, function } => scale * function.value(q),
        }
    }

    /// The derivative at `q` (central difference of 1e-6).
    pub fn slope(&self, q: f64) -> f64 {
        let h = 1e-6;
        (self.value(q + h) - self.value(q - h)) / (2.0 * h)
    }
}

/// Straight lines between the points; only the points with both an abscissa and an ordinate
/// count (the import refuses lists of unequal length, so this never drops one of a model's).
fn piecewise_linear(x: &[f64], y: &[f64], q: f64) -> f64 {
    let n = x.len().min(y.len());
    let (x, y) = (&x[..n], &y[..n]);
    match n {
        0 => 0.0,
        1 => y[0],
        n => {
            if q <= x[0] {
                return y[0];
            }
            if q >= x[n - 1] {
                return y[n - 1];
            }
            let i = x.partition_point(|&xi| xi <= q).clamp(1, n - 1);
            let t = (q - x[i - 1]) / (x[i] - x[i - 1]);
            y[i - 1] + t * (y[i] - y[i - 1])
        }
    }
}

/// Natural cubic spline: second derivatives `m` from the tridiagonal system (Thomas
/// algorithm), then the cubic of the interval holding `q` (the end intervals' cubics beyond).
fn natural_cubic(x: &[f64], y: &[f64], q: f64) -> f64 {
    let n = x.len().min(y.len());
    let (x, y) = (&x[..n], &y[..n]);
    if n < 3 {
        return piecewise_linear(x, y, q);
    }
    let h: Vec<f64> = (0..n - 1).map(|i| x[i + 1] - x[i]).collect();
    // Interior equations: h[i-1] m[i-1] + 2(h[i-1]+h[i]) m[i] + h[i] m[i+1] = rhs[i].
    let mut diag = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    let mut upper = vec![0.0; n];
    let mut m = vec![0.0; n];
    for i in 1..n - 1 {
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        upper[i] = h[i];
        rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
    }
    for i in 2..n - 1 {
        let w = h[i - 1] / diag[i - 1];
        diag[i] -= w * upper[i - 1];
        rhs[i] -= w * rhs[i - 1];
    }
    for i in (1..n - 1).rev() {
        m[i] = (rhs[i] - upper[i] * m[i + 1]) / diag[i];
    }
    let i = x.partition_point(|&xi| xi <= q).clamp(1, n - 1) - 1;
    let (a, b) = (x[i + 1] - q, q - x[i]);
    let hi = h[i];
    m[i] * a.powi(3) / (6.0 * hi)
        + m[i + 1] * b.powi(3) / (6.0 * hi)
        + (y[i] / hi - m[i] * hi / 6.0) * a
        + (y[i + 1] / hi - m[i + 1] * hi / 6.0) * b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn functions_take_their_hand_computed_values() {
        let lin = TransformFunction::Linear {
            slope: -1.0,
            intercept: 0.5,
        };
        assert_eq!(lin.value(2.0), -1.5);
        assert!((lin.slope(0.3) + 1.0).abs() < 1e-9);
        let pl = TransformFunction::PiecewiseLinear {
            x: vec![0.0, 1.0, 3.0],
            y: vec![0.0, 2.0, 0.0],
        };
        assert_eq!(pl.value(0.5), 1.0);
        assert_eq!(pl.value(2.0), 1.0);
        assert_eq!(pl.value(9.0), 0.0);
        // 2q² − q + 3 at q = 2: 9.
        assert_eq!(
            TransformFunction::Polynomial(vec![2.0, -1.0, 3.0]).value(2.0),
            9.0
        );
        let m = TransformFunction::Multiplier {
            scale: 2.0,
            function: Box::new(TransformFunction::Constant(0.25)),
        };
        assert_eq!(m.value(7.0), 0.5);
    }

    /// Lists of unequal length built by hand (the import refuses them) do not panic: only
    /// the points with both coordinates count.
    #[test]
    fn unequal_point_lists_do_not_panic() {
        let pl = TransformFunction::PiecewiseLinear {
            x: vec![0.0, 1.0, 2.0],
            y: vec![0.0],
        };
        assert_eq!(pl.value(1.5), 0.0);
        let spline = TransformFunction::NaturalCubic {
            x: vec![0.0],
            y: vec![1.0, 2.0, 3.0, 4.0],
        };
        assert_eq!(spline.value(0.5), 1.0);
        let empty = TransformFunction::NaturalCubic {
            x: vec![],
            y: vec![1.0],
        };
        assert_eq!(empty.value(0.5), 0.0);
    }

    #[test]
    fn natural_spline_interpolates_and_reproduces_a_line() {
        let x = vec![0.0, 0.5, 1.5, 2.0];
        let f = TransformFunction::NaturalCubic {
            x: x.clone(),
            y: x.iter().map(|v| 3.0 * v - 1.0).collect(),
        };
        for q in [0.0, 0.2, 0.5, 1.1, 2.0, 2.5] {
            assert!((f.value(q) - (3.0 * q - 1.0)).abs() < 1e-12, "{q}");
        }
        let g = TransformFunction::NaturalCubic {
            x: vec![0.0, 1.0, 2.0],
            y: vec![0.0, 1.0, 0.0],
        };
        assert!((g.value(1.0) - 1.0).abs() < 1e-12);
        // Natural spline through (0,0), (1,1), (2,0): m1 = −3, so s(0.5) = 0.6875.
        assert!((g.value(0.5) - 0.6875).abs() < 1e-12, "{}", g.value(0.5));
    }
}
