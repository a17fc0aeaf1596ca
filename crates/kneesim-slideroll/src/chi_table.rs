//! [`ChiTable`]: χ(α) and the forces on flexion bins, and its CSV file.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::{ChiBin, FlexionMeasure, SlideRollError};

/// Header of `chi.csv`: the required columns, then the flexion by both measures and
/// their difference (°), the Eq. 3.51 validity residuals (m/s) and the sample count.
pub const CHI_CSV_HEADER: &str = "flexion_deg,chi_medial,chi_lateral,chi_path_medial,chi_path_lateral,ftf_medial_bw,ftf_lateral_bw,ftf_bw,fq_bw,fpt_bw,fpf_bw,flexion_eq357_deg,flexion_gs_deg,flexion_difference_deg,validity_medial_mps,validity_lateral_mps,samples,contact_area_medial_mm2,contact_area_lateral_mm2,contact_area_patellofemoral_mm2,peak_pressure_medial_mpa,peak_pressure_lateral_mpa,peak_pressure_patellofemoral_mpa";

/// χ(α) table: consecutive bins of equal width from the first to the deepest flexion of the
/// monotonic descent.
///
/// **Bin width.** A bin's χ is a ratio of sums, so the χ of a bin made of several narrower ones
/// is the Δs_tibia-weighted mean of theirs (χ_path: Δs_femur-weighted; at a run's ends a narrow
/// bin the motion covers for less than `min_bin_coverage` reports none). Widening the bins
/// therefore only averages — it does not bias — while narrowing them shows more of the
/// facet-to-facet noise and leaves more bins empty where Δs falls below `min_arc_length`. See
/// [`SlideRollAnalysis::bin_width_study`](crate::SlideRollAnalysis::bin_width_study).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ChiTable {
    /// Bin width (°).
    pub bin_width_deg: f64,
    /// The flexion measure the bins are laid on.
    pub measure: FlexionMeasure,
    /// The bins, increasing flexion.
    pub bins: Vec<ChiBin>,
}

fn opt(v: Option<f64>, decimals: usize) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:.decimals$}"),
        _ => String::new(),
    }
}

impl ChiTable {
    /// The bin containing `flexion_deg` (°), if any.
    pub fn at(&self, flexion_deg: f64) -> Option<&ChiBin> {
        self.bins
            .iter()
            .find(|b| b.flexion_lo_deg <= flexion_deg && flexion_deg < b.flexion_hi_deg)
    }

    /// The value reported "at" `flexion_deg` (°): the bin containing it, or else the bin that
    /// ends at it — so a descent that stops at 120° reports its last bin (115–120° for 5° bins)
    /// at 120°.
    pub fn reported_at(&self, flexion_deg: f64) -> Option<&ChiBin> {
        self.at(flexion_deg).or_else(|| {
            self.bins
                .iter()
                .find(|b| (b.flexion_hi_deg - flexion_deg).abs() < 1e-9)
        })
    }

    /// The table as CSV text ([`CHI_CSV_HEADER`], one line per bin, empty fields for `None`).
    pub fn csv_string(&self) -> String {
        let mut out = String::from(CHI_CSV_HEADER);
        out.push('\n');
        for b in &self.bins {
            let patch = b
                .contact_area_mm2
                .iter()
                .map(|&a| opt(a, 3))
                .chain(b.peak_pressure_mpa.iter().map(|&p| opt(p, 4)));
            let fields = [
                format!("{:.4}", b.flexion_deg),
                opt(b.medial.chi, 6),
                opt(b.lateral.chi, 6),
                opt(b.medial.chi_path, 6),
                opt(b.lateral.chi_path, 6),
                opt(b.ftf_medial_bw, 5),
                opt(b.ftf_lateral_bw, 5),
                opt(b.ftf_bw, 5),
                opt(b.fq_bw, 5),
                opt(b.fpt_bw, 5),
                opt(b.fpf_bw, 5),
                opt(b.flexion_eq357_deg, 4),
                opt(b.flexion_gs_deg, 4),
                opt(b.flexion_difference_deg, 5),
                opt(b.medial.validity_residual, 9),
                opt(b.lateral.validity_residual, 9),
                b.samples.to_string(),
            ];
            let fields: Vec<String> = fields.into_iter().chain(patch).collect();
            out.push_str(&fields.join(","));
            out.push('\n');
        }
        out
    }

    /// Writes [`csv_string`](Self::csv_string) to `path` atomically
    /// ([`kneesim_io::write_atomically`]).
    ///
    /// # Errors
    /// [`SlideRollError::Io`] naming the file.
    pub fn write_csv(&self, path: &Path) -> Result<(), SlideRollError> {
        kneesim_io::write_atomically(path, self.csv_string().as_bytes()).map_err(|e| {
            SlideRollError::Io {
                path: e.path,
                cause: e.source,
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(edges: &[f64]) -> ChiTable {
        ChiTable {
            bin_width_deg: 5.0,
            bins: edges
                .windows(2)
                .map(|w| ChiBin {
                    flexion_deg: 0.5 * (w[0] + w[1]),
                    flexion_lo_deg: w[0],
                    flexion_hi_deg: w[1],
                    ..ChiBin::default()
                })
                .collect(),
            ..ChiTable::default()
        }
    }

    #[test]
    fn reported_at_takes_the_containing_bin_then_the_one_ending_there() {
        let t = table(&[20.0, 25.0, 30.0]);
        assert_eq!(t.reported_at(20.0).map(|b| b.flexion_deg), Some(22.5));
        assert_eq!(t.reported_at(25.0).map(|b| b.flexion_deg), Some(27.5));
        // The descent ends at 30°: its last bin is reported there, and nothing beyond.
        assert!(t.at(30.0).is_none());
        assert_eq!(t.reported_at(30.0).map(|b| b.flexion_deg), Some(27.5));
        assert!(t.reported_at(31.0).is_none());
        assert!(t.reported_at(19.0).is_none());
    }
}
