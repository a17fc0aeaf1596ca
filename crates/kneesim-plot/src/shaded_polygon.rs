//! [`ShadedPolygon`]: a filled polygon drawn beneath the data of a [`crate::PlanChart`].

use crate::{PlotError, Rgb};

/// A filled polygon in data units (e.g. one triangle of a surface seen from above, shaded by
/// its height), drawn without outline.
#[derive(Debug, Clone, PartialEq)]
pub struct ShadedPolygon {
    /// Corners in order (at least three).
    pub points: Vec<(f64, f64)>,
    /// Fill colour.
    pub color: Rgb,
}

impl ShadedPolygon {
    pub(crate) fn validate(&self, index: usize) -> Result<(), PlotError> {
        if self
            .points
            .iter()
            .all(|&(x, y)| x.is_finite() && y.is_finite())
        {
            Ok(())
        } else {
            Err(PlotError::NonFinite {
                series: format!("polygon {index}"),
                index: 0,
            })
        }
    }
}
