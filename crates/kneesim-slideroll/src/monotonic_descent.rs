//! [`MonotonicDescent`]: the samples of the monotonic part of the descent.

use serde::{Deserialize, Serialize};

/// The samples used for binning: the running-maximum ("record") samples of the flexion.
///
/// Rule: sample 0 is the first record; sample i is a record when its flexion exceeds every
/// earlier one. Increments are taken between consecutive records, so a non-monotonic excursion
/// (flexion going back and returning) contributes only its *net* arc lengths, assigned to the
/// flexion where the descent resumes, and everything after the deepest point (the ascent) is
/// ignored.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct MonotonicDescent {
    /// Indices of the record samples, increasing.
    pub indices: Vec<usize>,
}

impl MonotonicDescent {
    /// The record samples of `flexion` (rad; non-finite values are never records).
    pub fn of(flexion: &[f64]) -> Self {
        let mut indices = Vec::new();
        let mut max = f64::NEG_INFINITY;
        for (i, &a) in flexion.iter().enumerate() {
            if a.is_finite() && a > max {
                max = a;
                indices.push(i);
            }
        }
        Self { indices }
    }

    /// Consecutive pairs (previous record, record).
    pub fn increments(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.indices.windows(2).map(|w| (w[0], w[1]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn excursion_and_ascent_are_skipped() {
        let f = [0.0, 1.0, 2.0, 1.5, 1.0, 1.8, 2.5, 3.0, 2.0, f64::NAN, 1.0];
        assert_eq!(MonotonicDescent::of(&f).indices, vec![0, 1, 2, 6, 7]);
        assert!(MonotonicDescent::of(&[]).indices.is_empty());
    }
}
