//! The distribution summary of one force from the Monte Carlo propagation.

use serde::{Deserialize, Serialize};

/// Summary of the Monte Carlo distribution of one force at one angle (BW): the nominal value
/// (Table 3.6 fits), the sample mean, SD and median, and the band between the lower and upper
/// quantiles of [`crate::MonteCarloSettings`] (5 %–95 % by default).
///
/// The distributions are skewed (Fpt, Fpf, Ftf strongly so at deep flexion, where the Eq. 3.3
/// denominator `λp·sinβ + λt·cosβ` can approach zero), so `mean` ≠ `nominal`; the quantile band
/// is the robust summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceBand {
    /// Value with the nominal parameters (BW).
    pub nominal: f64,
    /// Sample mean over accepted samples (BW).
    pub mean: f64,
    /// Sample standard deviation over accepted samples (BW).
    pub sd: f64,
    /// Sample median (BW).
    pub median: f64,
    /// Lower quantile (BW).
    pub lower: f64,
    /// Upper quantile (BW).
    pub upper: f64,
}

impl ForceBand {
    /// Summarises `values` (sorted in place). `values` must be non-empty.
    pub(crate) fn from_samples(
        nominal: f64,
        values: &mut [f64],
        lower_quantile: f64,
        upper_quantile: f64,
    ) -> Self {
        values.sort_by(f64::total_cmp);
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = if values.len() > 1 {
            values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        Self {
            nominal,
            mean,
            sd: var.sqrt(),
            median: quantile(values, 0.5),
            lower: quantile(values, lower_quantile),
            upper: quantile(values, upper_quantile),
        }
    }

    /// Whether `value` lies in `[lower, upper]`.
    #[must_use]
    pub fn contains(&self, value: f64) -> bool {
        (self.lower..=self.upper).contains(&value)
    }
}

/// Quantile of sorted data by linear interpolation between order statistics (Hyndman & Fan
/// type 7, the default of R and NumPy).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * q;
    let lo = h.floor();
    let i = lo as usize;
    if i + 1 >= sorted.len() {
        return sorted[sorted.len() - 1];
    }
    sorted[i] + (h - lo) * (sorted[i + 1] - sorted[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_numpy() {
        // numpy.quantile([1,2,3,4,5,6,7,8,9,10], [0.05, 0.5, 0.95]) = [1.45, 5.5, 9.55]
        let mut v: Vec<f64> = (1..=10).rev().map(f64::from).collect();
        let b = ForceBand::from_samples(5.0, &mut v, 0.05, 0.95);
        assert!((b.lower - 1.45).abs() < 1e-12);
        assert!((b.median - 5.5).abs() < 1e-12);
        assert!((b.upper - 9.55).abs() < 1e-12);
        assert!((b.mean - 5.5).abs() < 1e-12);
        assert!((b.sd - 3.0276503540974917).abs() < 1e-12);
        assert!(b.contains(5.0) && !b.contains(10.0));
    }
}
