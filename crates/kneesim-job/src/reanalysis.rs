//! [`Reanalysis`]: the report of a recorded trajectory again, with other post-processing.

use std::path::{Path, PathBuf};

use kneesim_mesh::SurfaceMesh;
use kneesim_report::{Provenance, ReportSummary, SquatReport};
use kneesim_slideroll::SlideRollSettings;
use kneesim_squat::SquatSettings;
use kneesim_trajectory::Trajectory;

use kneesim_io::{OutputMarker, TemporaryName};

use crate::{JobError, OUTPUT_TOOL, OutputLock, TRAJECTORY_FILE, TRAJECTORY_PARTIAL_FILE};

/// The names in `dir` (none if it cannot be listed).
fn entries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|d| {
            d.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default()
}

/// Re-analyses the trajectory of an earlier job's output directory (`trajectory.json`, else
/// `trajectory-partial.json`) without simulating, and rewrites the report there (each file
/// replaced atomically); the simulation summary is left out of the new `summary.json`, whose
/// provenance records the trajectory file as the input.
pub struct Reanalysis<'a> {
    /// The earlier output directory.
    pub dir: &'a Path,
    /// The post-processing settings to use.
    pub post_processing: SlideRollSettings,
    /// The tibial component (tibia model frame, m) to draw under the contact paths, if known.
    pub tibia_mesh: Option<&'a SurfaceMesh>,
}

impl Reanalysis<'_> {
    /// The trajectory file of the directory: the complete one if present.
    pub fn trajectory_path(&self) -> PathBuf {
        let full = self.dir.join(TRAJECTORY_FILE);
        if full.exists() {
            full
        } else {
            self.dir.join(TRAJECTORY_PARTIAL_FILE)
        }
    }

    /// Reads the trajectory and writes the report; returns its summary. Holds the
    /// directory's [`OutputLock`] meanwhile, and adds the files it wrote that the earlier
    /// report had not to the directory's marker.
    ///
    /// # Errors
    /// [`JobError::OutputDirectory`] if another run writes the directory,
    /// [`JobError::Trajectory`] if no trajectory can be read, [`JobError::Report`] if the
    /// report cannot be written.
    pub fn run(&self) -> Result<ReportSummary, JobError> {
        // Not while a job writes the same directory.
        let _lock = OutputLock::acquire(self.dir)?;
        let before = entries(self.dir);
        let summary = self.write_report()?;
        // Files this report has and the earlier one had not become the job's: the marker
        // lists them, so the next job may replace the directory.
        if let Some(mut marker) = OutputMarker::read(self.dir)
            && marker.tool == OUTPUT_TOOL
        {
            let added: Vec<String> = entries(self.dir)
                .into_iter()
                .filter(|n| !before.contains(n) && !marker.entries.contains(n))
                .filter(|n| n != OutputMarker::FILE && TemporaryName::owner(n).is_none())
                .collect();
            if !added.is_empty() {
                marker.entries.extend(added);
                marker.entries.sort();
                marker.write(self.dir).map_err(|e| JobError::Io {
                    path: e.path,
                    source: e.source,
                })?;
            }
        }
        Ok(summary)
    }

    fn write_report(&self) -> Result<ReportSummary, JobError> {
        let path = self.trajectory_path();
        let trajectory = Trajectory::read_json(&path)?;
        // The descent start from the settings recorded with the trajectory.
        let recorded: Option<SquatSettings> =
            serde_json::from_value(trajectory.settings.clone()).ok();
        let provenance = Provenance::new(
            serde_json::json!({
                "squat": trajectory.settings,
                "post_processing": self.post_processing,
            }),
            &[path],
        )
        .map_err(JobError::Report)?;
        SquatReport {
            trajectory: &trajectory,
            settings: self.post_processing.clone(),
            descent_from_s: recorded
                .as_ref()
                .map_or(0.0, SquatSettings::descent_start_s),
        }
        .write_with_provenance(self.dir, None, self.tibia_mesh, Some(provenance))
        .map_err(JobError::Report)
    }
}
