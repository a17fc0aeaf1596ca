//! [`SquatResult`]: a squat simulated in memory, as the Python package reads it — the texts of
//! `forces.csv`, `chi.csv` and `summary.json`, the pressure maps and the trajectory as flat
//! columns (`kneesim/__init__.py` turns them into DataFrames and numpy arrays), and
//! `write(dir)` for the usual output directory.

use std::path::PathBuf;

use kneesim::job::{JobStatus, SquatJob, SquatOutcome};
use kneesim::trajectory::{ForceRow, PressureElement};
use pyo3::prelude::*;

use crate::error_mapping::job_error;

/// One squat's results (native part of `kneesim.SquatResult`).
#[pyclass(module = "kneesim._kneesim", frozen)]
pub struct SquatResult {
    pub(crate) job: SquatJob,
    pub(crate) outcome: SquatOutcome,
}

/// A pressure map's elements as rows of 5 floats: the element's point on the loaded
/// surface x, y, z (m, the surface's body frame), pressure (Pa), area (m²).
fn element_rows(elements: &[PressureElement]) -> Vec<f64> {
    elements
        .iter()
        .flat_map(|e| {
            [
                e.on_surface.x,
                e.on_surface.y,
                e.on_surface.z,
                e.pressure_pa,
                e.area_m2,
            ]
        })
        .collect()
}

#[pymethods]
impl SquatResult {
    /// `"complete"` or `"stopped"`.
    #[getter]
    fn status(&self) -> &'static str {
        match self.outcome.status {
            JobStatus::Complete => "complete",
            JobStatus::Stopped { .. } => "stopped",
        }
    }

    /// The status as a sentence: `"complete"`, or `"stopped at t = … s, flexion …°: why"`.
    #[getter]
    fn status_message(&self) -> String {
        self.outcome.status.to_string()
    }

    /// The prosthesis's name.
    #[getter]
    fn prosthesis(&self) -> String {
        self.job.prosthesis.name.clone()
    }

    /// The text of `forces.csv`: every sample's forces over body weight against flexion.
    fn forces_csv(&self) -> String {
        self.job.report(&self.outcome.trajectory).forces_csv()
    }

    /// The text of `chi.csv`: χ and χ_path per flexion bin, medial and lateral.
    fn chi_csv(&self) -> String {
        self.outcome.analysis.table.csv_string()
    }

    /// `summary.json` as JSON text (wall-clock times left out).
    fn summary_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.outcome.summary)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
    }

    /// The simulation's own summary with its wall-clock times (steps, µs per step, seating
    /// time, …) as JSON text; `None` for a stopped run.
    fn run_json(&self) -> PyResult<Option<String>> {
        self.outcome
            .run
            .as_ref()
            .map(serde_json::to_string)
            .transpose()
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
    }

    /// The whole trajectory as the JSON of `trajectory.json`.
    fn trajectory_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.outcome.trajectory)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
    }

    /// The pressure maps: per map its flexion (°), time (s) and, for the medial, lateral
    /// (tibia frame) and patellofemoral (patella frame) contacts, the loaded elements as flat
    /// rows of x, y, z (m), pressure (Pa), area (m²).
    #[allow(clippy::type_complexity)]
    fn pressure_maps(&self) -> Vec<(f64, f64, Vec<f64>, Vec<f64>, Vec<f64>)> {
        self.outcome
            .trajectory
            .pressure_maps
            .iter()
            .map(|m| {
                (
                    m.flexion_deg,
                    m.time_s,
                    element_rows(&m.medial),
                    element_rows(&m.lateral),
                    element_rows(&m.patellofemoral),
                )
            })
            .collect()
    }

    /// Per-sample columns of the trajectory: (name with its unit, flat values, values per
    /// sample) — time, flexion, the three bodies' positions (m) and orientations (unit
    /// quaternions w, x, y, z) in the ground frame, the contact forces (N, ground frame), the
    /// tendon forces (N) and the hip and ankle reactions (N).
    fn trajectory_columns(&self) -> Vec<(String, Vec<f64>, usize)> {
        let samples = &self.outcome.trajectory.samples;
        let scalar = |name: &str, f: &dyn Fn(&kneesim::trajectory::Sample) -> f64| {
            (name.to_string(), samples.iter().map(f).collect(), 1)
        };
        let vector = |name: &str, f: &dyn Fn(&kneesim::trajectory::Sample) -> [f64; 3]| {
            (name.to_string(), samples.iter().flat_map(f).collect(), 3)
        };
        let quaternion = |name: &str, f: &dyn Fn(&kneesim::trajectory::Sample) -> [f64; 4]| {
            (name.to_string(), samples.iter().flat_map(f).collect(), 4)
        };
        let v = |v: kneesim::nalgebra::Vector3<f64>| [v.x, v.y, v.z];
        let q = |b: &kneesim::trajectory::BodyState| {
            let r = b.pose.rotation;
            [r.w, r.i, r.j, r.k]
        };
        vec![
            scalar("time_s", &|s| s.time_s),
            scalar("flexion_deg", &|s| ForceRow::flexion(s).to_degrees()),
            vector("femur_position_m", &|s| v(s.femur.pose.translation.vector)),
            vector("tibia_position_m", &|s| v(s.tibia.pose.translation.vector)),
            vector("patella_position_m", &|s| {
                v(s.patella.pose.translation.vector)
            }),
            quaternion("femur_orientation_wxyz", &|s| q(&s.femur)),
            quaternion("tibia_orientation_wxyz", &|s| q(&s.tibia)),
            quaternion("patella_orientation_wxyz", &|s| q(&s.patella)),
            vector("medial_force_n", &|s| v(s.medial.total_force())),
            vector("lateral_force_n", &|s| v(s.lateral.total_force())),
            vector("patellofemoral_force_n", &|s| {
                v(s.patellofemoral.total_force())
            }),
            scalar("quadriceps_force_n", &|s| s.quadriceps.force_n),
            scalar("patellar_tendon_force_n", &|s| s.patellar_tendon.force_n),
            vector("hip_reaction_n", &|s| v(s.hip_reaction)),
            vector("ankle_reaction_n", &|s| v(s.ankle_reaction)),
        ]
    }

    /// Writes the usual output directory (`forces.csv`, `chi.csv`, figures, pressure maps,
    /// `summary.json`, `trajectory.json`) into `directory`, which must be absent, empty or an
    /// earlier kneesim output; returns it.
    fn write(&self, py: Python<'_>, directory: PathBuf) -> PyResult<PathBuf> {
        py.detach(|| self.job.write(&directory, &self.outcome))
            .map_err(|e| job_error(&e))
    }
}
