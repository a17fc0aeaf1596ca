//! [`CircleFit`]: least-squares circle through points of a plane section.

use nalgebra::{DMatrix, DVector, Vector2};

/// A circle fitted to 2-D points by algebraic least squares (Kåsa 1976): minimises
/// `Σ (|p − c|² − r²)²` through the linear system `2 c·p + (r² − |c|²) = |p|²`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircleFit {
    /// Centre (same unit as the points).
    pub centre: Vector2<f64>,
    /// Radius.
    pub radius: f64,
    /// Root-mean-square radial residual.
    pub rms: f64,
}

impl CircleFit {
    /// Fits a circle; `None` for fewer than three points or collinear points.
    pub fn fit(points: &[Vector2<f64>]) -> Option<Self> {
        if points.len() < 3 {
            return None;
        }
        // Centre the data for conditioning.
        let mean = points.iter().fold(Vector2::zeros(), |a, p| a + p) / points.len() as f64;
        let a = DMatrix::from_fn(points.len(), 3, |i, j| {
            let p = points[i] - mean;
            [2.0 * p.x, 2.0 * p.y, 1.0][j]
        });
        let b = DVector::from_fn(points.len(), |i, _| (points[i] - mean).norm_squared());
        let svd = a.svd(true, true);
        let smax = svd.singular_values.max();
        if svd.singular_values.min() <= smax * 1e-10 {
            return None;
        }
        let x = svd.solve(&b, smax * 1e-12).ok()?;
        let c = Vector2::new(x[0], x[1]);
        let r2 = x[2] + c.norm_squared();
        if !(r2 > 0.0) {
            return None;
        }
        let centre = c + mean;
        let radius = r2.sqrt();
        let rms = (points
            .iter()
            .map(|p| ((p - centre).norm() - radius).powi(2))
            .sum::<f64>()
            / points.len() as f64)
            .sqrt();
        Some(Self {
            centre,
            radius,
            rms,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_an_arc() {
        let pts: Vec<_> = (0..20)
            .map(|i| {
                let t = -0.3 + 0.05 * i as f64;
                Vector2::new(0.1 + 0.038 * t.cos(), -0.2 + 0.038 * t.sin())
            })
            .collect();
        let f = CircleFit::fit(&pts).unwrap();
        assert!((f.radius - 0.038).abs() < 1e-12);
        assert!((f.centre - Vector2::new(0.1, -0.2)).norm() < 1e-12);
        assert!(CircleFit::fit(&[Vector2::zeros(), Vector2::x(), 2.0 * Vector2::x()]).is_none());
    }
}
