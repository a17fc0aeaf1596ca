//! [`LigamentFigure`]: the ligament groups' tensions against flexion.

use std::path::Path;

use kneesim_plot::{LineChart, Series};
use kneesim_trajectory::{ForceRow, Trajectory};

use crate::ReportError;
use crate::squat_report::style;

/// `ligaments.svg`/`.png`: each ligament group's total tension (N) against flexion over the
/// descent (samples from `descent_from_s` on, every 10th), for a trajectory recorded with
/// `[squat] ligaments = "full"`; nothing for one without bundles.
pub struct LigamentFigure<'a> {
    /// The recorded squat.
    pub trajectory: &'a Trajectory,
    /// Samples before this time (s) are left out (the load ramp and hold).
    pub descent_from_s: f64,
}

impl LigamentFigure<'_> {
    /// Writes `{stem}.svg` and `{stem}.png` into `dir`, if the trajectory has bundles.
    ///
    /// # Errors
    /// [`ReportError::Plot`] naming the file.
    pub fn write(&self, dir: &Path, stem: &str) -> Result<(), ReportError> {
        let tr = self.trajectory;
        let groups = tr.ligament_groups();
        if groups.is_empty() {
            return Ok(());
        }
        let samples: Vec<_> = tr
            .samples
            .iter()
            .filter(|s| s.time_s >= self.descent_from_s)
            .step_by(10)
            .collect();
        let mut chart = LineChart::new(
            format!("{}: ligament tensions in the squat", tr.prosthesis),
            "flexion (°)",
            "tension (N)",
        );
        for (k, (group, _)) in groups.iter().enumerate() {
            let points = samples
                .iter()
                .map(|s| {
                    let flexion = ForceRow::flexion(s).to_degrees();
                    (flexion, tr.ligament_group_forces_n(s)[k])
                })
                .collect();
            chart = chart.with_series(Series::new(group, points).with_style(style(k, false)));
        }
        chart
            .with_ranges(Some((20.0, 120.0)), None)
            .write_both(dir, stem)?;
        Ok(())
    }
}
