//! A shaded band (e.g. an uncertainty interval) drawn behind a series.

use crate::PlotError;

/// A band between a lower and an upper curve, drawn as a translucent filled area in the colour
/// of its series. `points` are `(x, lower, upper)` triples in data units, in x order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Band {
    /// `(x, lower, upper)` triples.
    pub points: Vec<(f64, f64, f64)>,
    /// Legend text for the band; `None` draws it without a legend entry.
    pub label: Option<String>,
}

impl Band {
    /// A band from `(x, lower, upper)` triples, without legend entry.
    #[must_use]
    pub fn new(points: Vec<(f64, f64, f64)>) -> Self {
        Self {
            points,
            label: None,
        }
    }

    /// The same band with a legend entry.
    #[must_use]
    pub fn with_label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }

    /// The closed outline: the upper curve left to right, then the lower curve back.
    pub(crate) fn outline(&self) -> Vec<(f64, f64)> {
        self.points
            .iter()
            .map(|&(x, _, hi)| (x, hi))
            .chain(self.points.iter().rev().map(|&(x, lo, _)| (x, lo)))
            .collect()
    }

    pub(crate) fn validate(&self, series: &str) -> Result<(), PlotError> {
        match self
            .points
            .iter()
            .position(|&(x, lo, hi)| !(x.is_finite() && lo.is_finite() && hi.is_finite()))
        {
            Some(index) => Err(PlotError::NonFinite {
                series: format!("{series} (band)"),
                index,
            }),
            None => Ok(()),
        }
    }
}
