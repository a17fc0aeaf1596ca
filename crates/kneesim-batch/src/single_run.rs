//! [`run_one`]: simulate one run of a plan and write its outputs and record.

use std::path::Path;

use kneesim_report::SquatReport;
use kneesim_slideroll::{ChiTable, CompartmentBin, SlideRollAnalysis};
use kneesim_squat::{SquatError, SquatSimulation};
use kneesim_trajectory::{ForceRow, Trajectory};

use crate::{
    CurvePoint, Plan, ProsthesisSource, RunObserver, RunRecord, RunSpec, RunStatus, SideResult,
    fit_cubic,
};

/// Flexion range (°) of the bins the cubics are fitted to: the thesis's active functional arc.
pub const FIT_RANGE_DEG: [f64; 2] = [20.0, 120.0];

/// An error and its causes, `outer: inner: …`.
pub(crate) fn error_chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cur = e.source();
    while let Some(c) = cur {
        let t = c.to_string();
        if !s.contains(&t) {
            s.push_str(": ");
            s.push_str(&t);
        }
        cur = c.source();
    }
    s
}

/// Simulates `spec` and writes, into `out/<id>/`, the squat outputs of `kneesim-report`
/// (`forces.csv/.svg/.png`, `chi.csv/.svg/.png`, `contact_path.svg/.png`, `summary.json`) and, if the plan says so,
/// `trajectory.json` (`trajectory-partial.json` when a health check stopped the squat), then
/// `out/records/<id>.json`. The outputs are assembled in `out/.staging/` and moved into place
/// when complete, so a crash never leaves a half-written run directory under its id.
///
/// Never fails: an unreadable prosthesis, invalid settings, a squat that cannot start or a
/// report that cannot be written give a [`RunStatus::Failed`] record (also written, when
/// possible), so one bad input does not stop a batch. `observer` hears the start, the
/// progress (about every 0.05 s of simulated time) and the end.
pub fn run_one(plan: &Plan, spec: &RunSpec, out: &Path, observer: &dyn RunObserver) -> RunRecord {
    let record = simulate(plan, spec, out, observer)
        .unwrap_or_else(|e| RunRecord::failed(&plan.hash, spec, e));
    if let Err(e) = record.write(out) {
        let mut failed = RunRecord::failed(&plan.hash, spec, format!("writing its record: {e}"));
        failed.input_sha256 = record.input_sha256.clone();
        observer.finished(spec, &failed);
        return failed;
    }
    observer.finished(spec, &record);
    record
}

fn simulate(
    plan: &Plan,
    spec: &RunSpec,
    out: &Path,
    observer: &dyn RunObserver,
) -> Result<RunRecord, String> {
    let source = ProsthesisSource::new(&spec.prosthesis);
    let p = source
        .load(&spec.segments)
        .map_err(|e| format!("loading {}: {}", spec.prosthesis.display(), error_chain(&e)))?;
    let settings = spec
        .settings(p.squat_settings.as_ref())
        .map_err(|e| format!("settings of {}: {e}", spec.prosthesis.display()))?;
    let sha = source
        .sha256(&p)
        .map_err(|e| format!("reading {}: {e}", spec.prosthesis.display()))?;
    let staging = out
        .join(".staging")
        .join(format!("{}-{}", spec.id, std::process::id()));
    let _ = std::fs::remove_dir_all(&staging);
    // Another shard finishing may remove the empty `.staging` parent between the two mkdirs of
    // create_dir_all; try again.
    let mut made = std::fs::create_dir_all(&staging);
    for _ in 0..3 {
        if made.is_ok() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
        made = std::fs::create_dir_all(&staging);
    }
    made.map_err(|e| format!("creating {}: {e}", staging.display()))?;

    let descent_from_s = settings.descent_start_s();
    observer.started(spec, &settings);
    let result = SquatSimulation::run(&p, &settings, &mut |pr| observer.progress(spec, pr));
    let (trajectory, status, simulation) = match result {
        Ok(run) => (
            run.trajectory,
            RunStatus::Complete,
            serde_json::to_value(&run.summary).ok(),
        ),
        Err(SquatError::Unhealthy {
            time,
            flexion_deg,
            problem,
            trajectory,
        }) => (
            *trajectory,
            RunStatus::Partial {
                reason: format!("stopped at t = {time:.4} s, flexion {flexion_deg:.1}°: {problem}"),
                stopped_at_deg: flexion_deg,
            },
            None,
        ),
        Err(e) => {
            let _ = std::fs::remove_dir_all(&staging);
            return Err(error_chain(&e));
        }
    };
    let written = write_outputs(
        plan,
        &trajectory,
        &status,
        &staging,
        descent_from_s,
        simulation,
        &p.tibia.mesh,
    );
    // Publish what was written, complete or not (a partial trajectory helps diagnosis).
    let dir = out.join(&spec.id);
    let moved = (|| {
        if dir.exists() {
            std::fs::remove_dir_all(&dir)?;
        }
        std::fs::rename(&staging, &dir)
    })()
    .map_err(|e| format!("moving {} to {}: {e}", staging.display(), dir.display()));
    let (summary, table) = match (written, moved) {
        (Ok(w), Ok(())) => w,
        (Err(e), _) | (Ok(_), Err(e)) => {
            let _ = std::fs::remove_dir_all(&staging);
            let mut r = RunRecord::failed(
                &plan.hash,
                spec,
                match &status {
                    RunStatus::Partial { reason, .. } => format!("{reason}; then {e}"),
                    _ => e,
                },
            );
            r.prosthesis = p.name.clone();
            r.input_sha256 = Some(sha);
            return Ok(r);
        }
    };

    let descent: Vec<ForceRow> = ForceRow::table(&trajectory)
        .into_iter()
        .filter(|r| r.time_s >= descent_from_s)
        .collect();
    let side = |medial: bool| {
        let force = |r: &ForceRow| {
            if medial {
                r.ftf_medial_bw
            } else {
                r.ftf_lateral_bw
            }
        };
        let peak = descent
            .iter()
            .fold(None, |acc: Option<(f64, f64)>, r| match acc {
                Some((f, _)) if f >= force(r) => acc,
                _ => Some((force(r), r.flexion_deg)),
            });
        let comp = |b: &kneesim_slideroll::ChiBin| -> CompartmentBin {
            if medial { b.medial } else { b.lateral }
        };
        let (chi_cubic, chi_range) = fit(&table, |b| {
            let c = comp(b);
            c.chi.map(|v| (v, c.ds_tibia.abs()))
        });
        let (chi_path_cubic, chi_path_range) = fit(&table, |b| {
            let c = comp(b);
            c.chi_path.map(|v| (v, c.ds_path_femur.abs()))
        });
        SideResult {
            chi_cubic,
            chi_path_cubic,
            chi_fit_range_deg: chi_range,
            chi_path_fit_range_deg: chi_path_range,
            peak_ftf_bw: peak.map(|p| p.0),
            peak_ftf_flexion_deg: peak.map(|p| p.1),
        }
    };
    Ok(RunRecord {
        plan_hash: plan.hash.clone(),
        id: spec.id.clone(),
        index: spec.index,
        prosthesis: p.name.clone(),
        stem: spec.stem.clone(),
        parameters: spec.parameters.clone(),
        ligaments: settings.ligaments,
        input_sha256: Some(sha),
        status,
        flexion_range_deg: Some(summary.flexion_range_deg),
        chi_at: summary.chi.clone(),
        medial: Some(side(true)),
        lateral: Some(side(false)),
        peak_ftf_bw: (!descent.is_empty()).then_some(summary.peak_ftf_bw),
        peak_ftf_flexion_deg: (!descent.is_empty()).then_some(summary.peak_ftf_flexion_deg),
        curve: table
            .bins
            .iter()
            .map(|b| CurvePoint {
                flexion_deg: b.flexion_deg,
                chi_medial: b.medial.chi,
                chi_lateral: b.lateral.chi,
                chi_path_medial: b.medial.chi_path,
                chi_path_lateral: b.lateral.chi_path,
            })
            .collect(),
    })
}

/// Writes the trajectory and the squat report into `dir`; returns the report's summary and
/// the χ table.
fn write_outputs(
    plan: &Plan,
    trajectory: &Trajectory,
    status: &RunStatus,
    dir: &Path,
    descent_from_s: f64,
    simulation: Option<serde_json::Value>,
    tibia_mesh: &kneesim_mesh::SurfaceMesh,
) -> Result<(kneesim_report::ReportSummary, ChiTable), String> {
    if plan.write_trajectory {
        let name = match status {
            RunStatus::Complete => "trajectory.json",
            _ => "trajectory-partial.json",
        };
        trajectory
            .write_json(&dir.join(name))
            .map_err(|e| format!("writing {name}: {}", error_chain(&e)))?;
    }
    let summary = SquatReport {
        trajectory,
        settings: plan.analysis.clone(),
        descent_from_s,
    }
    .write_with_tibia(dir, simulation, Some(tibia_mesh))
    .map_err(|e| format!("writing the report: {}", error_chain(&e)))?;
    let analysis = SlideRollAnalysis::run(trajectory, &plan.analysis)
        .map_err(|e| format!("χ analysis: {}", error_chain(&e)))?;
    Ok((summary, analysis.table))
}

/// Fits a cubic to the `(value, weight)` that `pick` gives for each bin centred in
/// [`FIT_RANGE_DEG`]; returns it with the flexion range of the bins used.
fn fit(
    table: &ChiTable,
    pick: impl Fn(&kneesim_slideroll::ChiBin) -> Option<(f64, f64)>,
) -> (Option<kneesim_analytic::CubicFit>, Option<[f64; 2]>) {
    let pts: Vec<(f64, f64, f64)> = table
        .bins
        .iter()
        .filter(|b| b.flexion_deg >= FIT_RANGE_DEG[0] && b.flexion_deg <= FIT_RANGE_DEG[1])
        .filter_map(|b| pick(b).map(|(v, w)| (b.flexion_deg, v, w)))
        .filter(|&(_, v, w)| v.is_finite() && w.is_finite() && w > 0.0)
        .collect();
    match fit_cubic(&pts) {
        Some(f) => {
            let lo = pts.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
            let hi = pts.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
            (Some(f), Some([lo, hi]))
        }
        None => (None, None),
    }
}
