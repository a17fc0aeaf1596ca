//! [`SlideRollSettings`]: parameters of the sliding-rolling post-processor.

use serde::{Deserialize, Serialize};

use crate::{FlexionMeasure, SlideRollError};

/// Parameters of the post-processor. Missing fields take their defaults when deserialised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SlideRollSettings {
    /// Width of the flexion bins (°). Bins are `[k·w, (k+1)·w)`, reported at their centre.
    /// (default: 5°) On the shipped stand-ins the contact point wanders by ±1–2 mm over the
    /// conforming contact patch while the femur travels 0.66 mm per degree, so 1° bins are
    /// dominated by that noise (docs/notes/sliding-rolling.md).
    pub bin_width_deg: f64,
    /// Smallest |Δs| (m) of a bin's denominator (Δs_tibia for the thesis χ, Δs_femur for
    /// χ_path) for which a ratio is reported; below it the bin's χ is `None`. (default: 1e-6 m)
    pub min_arc_length: f64,
    /// Smallest part of a bin's width (0–1) that the flexion travelled in it (between
    /// consecutive record samples, as its increments are summed) must reach for χ to be
    /// reported in it. A squat that ends 0.03° into a bin (six samples) otherwise
    /// reports a ratio of two 20 µm arcs there (χ_path 4.8 on the default squat with 12 solver
    /// substeps). (default: 0.5: a run's first and last bins count if they hold at least half
    /// a bin of motion)
    pub min_bin_coverage: f64,
    /// Chord length (m) over which the tangent e_C of the contact path in the absolute frame is
    /// taken: the chord runs from the last earlier to the first later sample at least half this
    /// distance from the current contact point (within the same contact run). This smooths the
    /// facet-to-facet jumps of the contact point without moving it. (default: 0.5e-3 m)
    pub tangent_chord: f64,
    /// Largest number of samples searched on each side for the tangent chord. (default: 200)
    pub tangent_max_half_window: usize,
    /// Half width (s) of a centred moving average applied to the contact point (world,
    /// femur-local and tibia-local) within each contact run, in whole samples of the
    /// trajectory's recording interval ([`smoothing_half_window_samples`](Self::smoothing_half_window_samples)),
    /// narrowed symmetrically near a run's ends; 0 = none. In seconds, so that a finer time step
    /// or recording keeps the smoothing time. (default: 0.05 s, 200 samples at the squat's 4000
    /// samples/s: ±2.5° of flexion at 50 °/s, about the time over which the contact point's
    /// wander over the conforming patch stays correlated and the femur crosses one 2 mm facet;
    /// docs/notes/sliding-rolling.md)
    pub smoothing_half_window_s: f64,
    /// Longest run of samples without contact (samples) that the contact track bridges: the
    /// arc lengths then run from the last sample before to the first after the gap, and the
    /// smoothing and tangent windows span it. Longer gaps break the track. (default: 10)
    pub max_contact_gap: usize,
    /// The flexion measure the bins are laid on. (default: [`FlexionMeasure::Integrated`],
    /// thesis Eq. 3.57)
    pub flexion_measure: FlexionMeasure,
}

impl Default for SlideRollSettings {
    fn default() -> Self {
        Self {
            bin_width_deg: 5.0,
            min_arc_length: 1e-6,
            min_bin_coverage: 0.5,
            tangent_chord: 0.5e-3,
            tangent_max_half_window: 200,
            smoothing_half_window_s: 0.05,
            max_contact_gap: 10,
            flexion_measure: FlexionMeasure::Integrated,
        }
    }
}

impl SlideRollSettings {
    /// The default settings but 1° bins and no smoothing: every recorded contact point as it
    /// is, for scenes whose contact moves smoothly (synthetic scenes, proofs) or to look at the
    /// raw irregularities.
    pub fn unsmoothed() -> Self {
        Self {
            bin_width_deg: 1.0,
            smoothing_half_window_s: 0.0,
            ..Self::default()
        }
    }

    /// Checks that every value is finite and in range.
    ///
    /// # Errors
    /// [`SlideRollError::SettingOutOfRange`] naming the first bad setting and its range.
    pub fn validate(&self) -> Result<(), SlideRollError> {
        check_bin_width(self.bin_width_deg)?;
        check_range("min_arc_length", self.min_arc_length, 0.0, f64::INFINITY)?;
        // Up to 0.9: an interior bin's travel is its width give or take one sample step.
        check_range("min_bin_coverage", self.min_bin_coverage, 0.0, 0.9)?;
        check_range("tangent_chord", self.tangent_chord, 0.0, f64::INFINITY)?;
        check_range(
            "smoothing_half_window_s",
            self.smoothing_half_window_s,
            0.0,
            MAX_SMOOTHING_HALF_WINDOW_S,
        )
    }

    /// The smoothing half width in whole samples of a recording `record_interval_s` apart:
    /// `round(smoothing_half_window_s / record_interval_s)`, 0 for no smoothing or an unknown
    /// (non-positive or non-finite) interval.
    ///
    /// ```
    /// let s = kneesim_slideroll::SlideRollSettings::default();
    /// assert_eq!(s.smoothing_half_window_samples(2.5e-4), 200);
    /// assert_eq!(s.smoothing_half_window_samples(1e-3), 50);
    /// ```
    pub fn smoothing_half_window_samples(&self, record_interval_s: f64) -> usize {
        let n = self.smoothing_half_window_s / record_interval_s;
        if record_interval_s > 0.0 && n.is_finite() && n >= 0.5 {
            n.round() as usize
        } else {
            0
        }
    }
}

/// Smallest χ bin width (°): a hundredth of a degree, about the flexion between two samples
/// of the default squat (0.0125°); narrower bins hold no sample.
pub const MIN_BIN_WIDTH_DEG: f64 = 0.01;

/// Widest χ bin (°): one bin over any run.
pub const MAX_BIN_WIDTH_DEG: f64 = 360.0;

/// Largest smoothing half-window (s): the whole default descent takes about 2 s, so a
/// half-window of 1 s already averages most of it into one point.
pub const MAX_SMOOTHING_HALF_WINDOW_S: f64 = 1.0;

/// `value` finite and within `[min, max]`, else [`SlideRollError::SettingOutOfRange`].
fn check_range(name: &'static str, value: f64, min: f64, max: f64) -> Result<(), SlideRollError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        Err(SlideRollError::SettingOutOfRange {
            name,
            value,
            min,
            max,
        })
    }
}

/// Checks a bin width (°): finite, at least [`MIN_BIN_WIDTH_DEG`].
pub(crate) fn check_bin_width(w: f64) -> Result<(), SlideRollError> {
    check_range("bin_width_deg", w, MIN_BIN_WIDTH_DEG, MAX_BIN_WIDTH_DEG)
}
