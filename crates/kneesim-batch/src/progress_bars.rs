//! [`ProgressBars`]: indicatif bars, one per run plus the total.

use std::collections::HashMap;
use std::io::IsTerminal;
use std::sync::Mutex;

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use kneesim_squat::{Drive, Progress, SquatSettings};

use crate::{RunObserver, RunRecord, RunSpec, RunStatus};

/// Terminal progress: a bar per run (flexion reached, in tenths of a degree, from the initial
/// to the final flexion, with steps/s) and a total bar of finished runs. When stderr is not a
/// terminal (a SLURM log) the bars are hidden and one line per finished run is printed.
pub struct ProgressBars {
    multi: MultiProgress,
    total: ProgressBar,
    bars: Mutex<HashMap<usize, (ProgressBar, f64)>>,
    plain: bool,
}

impl ProgressBars {
    /// Bars for a batch of `runs` runs.
    pub fn new(runs: usize) -> Self {
        let multi = MultiProgress::new();
        let total = multi.add(ProgressBar::new(runs as u64));
        if let Ok(style) = ProgressStyle::with_template(
            "{prefix:>42} [{bar:30}] {pos}/{len} runs, {elapsed} {msg}",
        ) {
            total.set_style(style.progress_chars("=> "));
        }
        total.set_prefix("total");
        Self {
            multi,
            total,
            bars: Mutex::new(HashMap::new()),
            plain: !std::io::stderr().is_terminal(),
        }
    }

    /// Finishes the total bar.
    pub fn finish(&self) {
        self.total.finish();
    }
}

impl RunObserver for ProgressBars {
    fn started(&self, spec: &RunSpec, settings: &SquatSettings) {
        let end = match settings.drive {
            Drive::Controlled {
                final_flexion_deg, ..
            } => final_flexion_deg,
            Drive::LoadDriven { .. } => 120.0,
        };
        let start = settings.initial_flexion_deg;
        let len = ((end - start).max(1.0) * 10.0).round() as u64;
        let bar = self.multi.insert_before(&self.total, ProgressBar::new(len));
        if let Ok(style) = ProgressStyle::with_template("{prefix:>42} [{bar:30}] {msg}") {
            bar.set_style(style.progress_chars("=> "));
        }
        let mut name = spec.id.clone();
        if name.chars().count() > 42 {
            name = name.chars().take(41).collect::<String>() + "…";
        }
        bar.set_prefix(name);
        bar.set_message(format!("seating at {start:.0}°"));
        if let Ok(mut bars) = self.bars.lock() {
            bars.insert(spec.index, (bar, start));
        }
    }

    fn progress(&self, spec: &RunSpec, p: &Progress) {
        if let Ok(bars) = self.bars.lock()
            && let Some((bar, start)) = bars.get(&spec.index)
        {
            bar.set_position(((p.flexion_deg - start).max(0.0) * 10.0) as u64);
            bar.set_message(format!(
                "{:6.1}° (target {:6.1}°) {:4.0} steps/s",
                p.flexion_deg, p.target_flexion_deg, p.steps_per_second
            ));
        }
    }

    fn finished(&self, spec: &RunSpec, record: &RunRecord) {
        let reached = record
            .max_flexion_deg()
            .map_or("–".to_string(), |f| format!("{f:.1}°"));
        let line = match &record.status {
            RunStatus::Complete => format!("done, {reached}"),
            RunStatus::Partial { reason, .. } => format!("partial, {reached}: {reason}"),
            RunStatus::Failed { error } => format!("FAILED: {error}"),
        };
        if let Ok(bars) = self.bars.lock()
            && let Some((bar, _)) = bars.get(&spec.index)
        {
            bar.finish_with_message(line.clone());
        }
        self.total.inc(1);
        if self.plain {
            eprintln!("{}: {line}", spec.id);
        }
    }
}
