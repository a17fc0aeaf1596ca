//! Settings of the Monte Carlo propagation of the Table 3.6 standard deviations.

use serde::{Deserialize, Serialize};

use crate::AnalyticError;

/// Settings of [`crate::MonteCarlo`]: sample count, seed (the run is deterministic for a given
/// seed: ChaCha8 generator) and the two quantiles that bound the reported band.
///
/// Defaults: 4000 samples, seed 2013, band = 5 %–95 % quantiles, SDs as printed
/// (`sd_scale = 1`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MonteCarloSettings {
    /// Number of parameter sets drawn (≥ 2, ≤ 1 000 000). (default: 4000)
    pub samples: usize,
    /// Seed of the ChaCha8 random number generator. (default: 2013)
    pub seed: u64,
    /// Lower quantile of the band, in `[0, 1)` (default 0.05).
    pub lower_quantile: f64,
    /// Upper quantile of the band, in `(lower_quantile, 1]` (default 0.95).
    pub upper_quantile: f64,
    /// Factor applied to every Table 3.6 SD (default 1: the between-subject scatter, i.e. the
    /// spread of individual squatters). `0.25 = 1/√16` gives instead the standard error of
    /// the mean curves of the 16 subjects, i.e. the uncertainty of the model's nominal curves.
    pub sd_scale: f64,
}

impl Default for MonteCarloSettings {
    fn default() -> Self {
        Self {
            samples: 4000,
            seed: 2013,
            lower_quantile: 0.05,
            upper_quantile: 0.95,
            sd_scale: 1.0,
        }
    }
}

impl MonteCarloSettings {
    /// Checks the sample count and the quantiles.
    ///
    /// # Errors
    /// [`AnalyticError::InvalidSettings`].
    pub fn validate(&self) -> Result<(), AnalyticError> {
        if !(2..=1_000_000).contains(&self.samples) {
            return Err(AnalyticError::InvalidSettings(
                "Monte Carlo sample count must be between 2 and 1 000 000",
            ));
        }
        let (lo, hi) = (self.lower_quantile, self.upper_quantile);
        if !(lo.is_finite() && hi.is_finite() && (0.0..1.0).contains(&lo) && lo < hi && hi <= 1.0) {
            return Err(AnalyticError::InvalidSettings(
                "quantiles must satisfy 0 ≤ lower < upper ≤ 1",
            ));
        }
        if !(self.sd_scale.is_finite() && self.sd_scale >= 0.0) {
            return Err(AnalyticError::InvalidSettings(
                "sd_scale must be a non-negative finite factor",
            ));
        }
        Ok(())
    }
}
