//! [`BatchReport`]: the cross-prosthesis outputs of a batch: `summary.csv`, `average.json`,
//! `report.md` and `figures/`.

use std::path::Path;

use kneesim_io::write_atomically;
use kneesim_plot::{LineChart, PlotError};
use serde::{Deserialize, Serialize};

use crate::toml_paths::display_value;
use crate::{
    BatchError, ChiDefinition, DefinitionAverage, FEKETE2013_EQ_4_3, GroupAverage, Plan, RunRecord,
    RunStatus, batch_figures as fig, summary_csv,
};

/// `average.json`: the averaged medial cubics (like thesis Eq. 4.3) with their SD bands, per
/// group of runs, and the options that decided what was averaged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AverageFile {
    /// Study name.
    pub study: String,
    /// Plan hash.
    pub plan_hash: String,
    /// The averaging rules used.
    pub options: crate::AverageOptions,
    /// Thesis Eq. 4.3, for comparison.
    pub fekete2013_eq_4_3: kneesim_analytic::CubicFit,
    /// One per group (same swept values and ligaments).
    pub groups: Vec<GroupAverage>,
}

/// What a finished batch report says about the runs.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchOutcome {
    /// Runs that reached their end.
    pub complete: usize,
    /// Runs a health check stopped (outputs up to there).
    pub partial: usize,
    /// Runs without results.
    pub failed: usize,
    /// The averages written to `average.json`.
    pub averages: Vec<GroupAverage>,
    /// Figures written (file stems under `figures/`).
    pub figures: Vec<String>,
}

impl BatchOutcome {
    /// Whether every run completed.
    pub fn all_complete(&self) -> bool {
        self.partial == 0 && self.failed == 0
    }
}

/// The cross-prosthesis report of a plan's records (all of them, in plan order).
pub struct BatchReport<'a> {
    /// The plan.
    pub plan: &'a Plan,
    /// One record per run of the plan, in plan order.
    pub records: &'a [RunRecord],
}

/// Groups of records with equal swept values and ligament setting, in plan order of their
/// first run.
type Group<'r> = (String, &'r RunRecord, Vec<&'r RunRecord>);

fn groups(records: &[RunRecord]) -> Vec<Group<'_>> {
    let mut out: Vec<Group<'_>> = Vec::new();
    for r in records {
        let mut label: Vec<String> = r
            .parameters
            .iter()
            .map(|p| {
                format!(
                    "{}={}",
                    crate::run_spec::short_key(&p.key),
                    display_value(&p.value)
                )
            })
            .collect();
        if r.ligaments {
            label.push("ligaments".into());
        }
        let label = label.join(", ");
        match out.iter_mut().find(|g| g.0 == label) {
            Some(g) => g.2.push(r),
            None => out.push((label, r, vec![r])),
        }
    }
    out
}

fn file_tag(label: &str) -> String {
    if label.is_empty() {
        return String::new();
    }
    let t: String = label
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._=-".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("-{t}")
}

/// The figures written so far and those skipped (no data), by file stem.
struct FigureSink<'a> {
    dir: &'a Path,
    figures: Vec<String>,
    skipped: Vec<String>,
}

impl FigureSink<'_> {
    /// Writes `chart` as `<stem>.svg|png`, or records the stem as skipped when there is no chart
    /// or nothing to draw.
    fn put(&mut self, chart: Option<LineChart>, stem: String) -> Result<(), BatchError> {
        let Some(chart) = chart else {
            self.skipped.push(stem);
            return Ok(());
        };
        match chart.write_both(self.dir, &stem) {
            Ok(()) => {
                self.figures.push(stem);
                Ok(())
            }
            Err(PlotError::Empty { .. }) => {
                self.skipped.push(stem);
                Ok(())
            }
            Err(e) => Err(e.into()),
        }
    }
}

impl BatchReport<'_> {
    /// Writes `summary.csv`, `average.json`, `report.md` and `figures/*.svg|png` into `out`
    /// (every file atomically) and returns the outcome. `out` must be absent, empty or a
    /// batch's output directory ([`claim_output`](crate::claim_output)): a user's
    /// `report.md` or `summary.csv` is never overwritten.
    pub fn write(&self, out: &Path) -> Result<BatchOutcome, BatchError> {
        crate::claim_output(out)?;
        let (plan, records) = (self.plan, self.records);
        let figures_dir = out.join("figures");
        std::fs::create_dir_all(&figures_dir).map_err(BatchError::io(&figures_dir))?;
        write_atomically(
            &out.join("summary.csv"),
            summary_csv(plan, records).as_bytes(),
        )?;
        let mut sink = FigureSink {
            dir: &figures_dir,
            figures: Vec::new(),
            skipped: Vec::new(),
        };
        let averages = self.group_averages(&mut sink)?;
        self.ligament_figures(&mut sink)?;
        self.write_average_file(out, &averages)?;
        let count = |f: fn(&RunStatus) -> bool| records.iter().filter(|r| f(&r.status)).count();
        let outcome = BatchOutcome {
            complete: count(|s| matches!(s, RunStatus::Complete)),
            partial: count(|s| matches!(s, RunStatus::Partial { .. })),
            failed: count(|s| matches!(s, RunStatus::Failed { .. })),
            averages,
            figures: sink.figures,
        };
        let md = crate::markdown_report(plan, records, &outcome, &sink.skipped);
        write_atomically(&out.join("report.md"), md.as_bytes())?;
        Ok(outcome)
    }

    /// The averages per group of runs with the same parameters, and their Figs. 4.17–4.19.
    fn group_averages(&self, sink: &mut FigureSink) -> Result<Vec<GroupAverage>, BatchError> {
        let mut averages = Vec::new();
        for (label, first, members) in groups(self.records) {
            let tag = file_tag(&label);
            let mut definitions = Vec::new();
            for def in ChiDefinition::ALL {
                let avg = DefinitionAverage::of(&members, def, &self.plan.average);
                sink.put(
                    Some(fig::medial_cubics_chart(&members, def, &avg, &label)),
                    format!("fig4-17-{}{tag}", def.tag()),
                )?;
                sink.put(
                    fig::average_chart(&avg, &label),
                    format!("fig4-18-{}{tag}", def.tag()),
                )?;
                if def == ChiDefinition::ChiPath {
                    sink.put(
                        fig::literature_chart(&avg, &label),
                        format!("fig4-19-{}{tag}", def.tag()),
                    )?;
                }
                definitions.push(avg);
            }
            averages.push(GroupAverage {
                label,
                parameters: first.parameters.clone(),
                ligaments: first.ligaments,
                definitions,
            });
        }
        Ok(averages)
    }

    /// Figs. 4.21–4.23: runs that differ only in the ligaments.
    fn ligament_figures(&self, sink: &mut FigureSink) -> Result<(), BatchError> {
        let records = self.records;
        for without in records.iter().filter(|r| !r.ligaments) {
            let Some(with) = records.iter().find(|r| {
                r.ligaments && r.stem == without.stem && r.parameters == without.parameters
            }) else {
                continue;
            };
            for def in ChiDefinition::ALL {
                sink.put(
                    Some(fig::ligament_chart(without, with, def)),
                    format!("fig4-21-{}-{}", without.id, def.tag()),
                )?;
                sink.put(
                    Some(fig::ligament_difference_chart(without, with, def)),
                    format!("ligament-difference-{}-{}", without.id, def.tag()),
                )?;
            }
        }
        Ok(())
    }

    /// `average.json`: the study, the plan's hash, the averaging options, Eq. 4.3 and the
    /// group averages.
    fn write_average_file(&self, out: &Path, averages: &[GroupAverage]) -> Result<(), BatchError> {
        let plan = self.plan;
        let file = AverageFile {
            study: plan.study.clone(),
            plan_hash: plan.hash.clone(),
            options: plan.average.clone(),
            fekete2013_eq_4_3: FEKETE2013_EQ_4_3,
            groups: averages.to_vec(),
        };
        let path = out.join("average.json");
        let text = serde_json::to_string_pretty(&file).map_err(|source| BatchError::Json {
            path: path.clone(),
            source,
        })?;
        write_atomically(&path, text.as_bytes())?;
        Ok(())
    }
}
