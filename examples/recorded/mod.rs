//! What the replay examples share: a recorded squat with the settings it ran with and the
//! prosthesis it simulated.

use std::path::{Path, PathBuf};

use anyhow::Context;
use kneesim::prosthesis::{ContactSurfaces, CropSettings, Prosthesis};
use kneesim::squat::{CompliantContacts, SquatSettings};
use kneesim::trajectory::{BodyState, Trajectory};

/// A finished run read back.
pub struct RecordedSquat {
    /// Its `trajectory.json`.
    pub trajectory: Trajectory,
    /// The settings recorded in it.
    pub settings: SquatSettings,
    /// The prosthesis.
    pub prosthesis: Prosthesis,
    /// Its articular surfaces, cropped as the squat crops them.
    pub surfaces: ContactSurfaces,
}

/// Reads the run in `run` (a directory holding `trajectory.json`) and loads `prosthesis`
/// (STL or manifest; default: the shipped default prosthesis).
pub fn load(run: &Path, prosthesis: Option<PathBuf>) -> anyhow::Result<RecordedSquat> {
    let path = run.join("trajectory.json");
    let trajectory = Trajectory::read_json(&path)
        .with_context(|| format!("reading the recorded squat {}", path.display()))?;
    let settings: SquatSettings = serde_json::from_value(trajectory.settings.clone())
        .with_context(|| format!("the squat settings recorded in {}", path.display()))?;
    let input = prosthesis.unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/multi-radius-primary.stl")
    });
    let prosthesis = Prosthesis::load(&input)
        .with_context(|| format!("loading the prosthesis {}", input.display()))?;
    let surfaces = ContactSurfaces::new(&prosthesis, &CropSettings::default());
    Ok(RecordedSquat {
        trajectory,
        settings,
        prosthesis,
        surfaces,
    })
}

impl RecordedSquat {
    /// The run's three compliant contacts, built afresh with its settings.
    pub fn contacts(&self) -> anyhow::Result<CompliantContacts> {
        CompliantContacts::new(
            &self.surfaces,
            &self.prosthesis.contact_material,
            &self.settings,
        )
        .context("building the compliant contacts")
    }

    /// The femur's, tibia's and patella's states of every recorded sample.
    pub fn states(&self) -> impl Iterator<Item = (f64, [BodyState; 3])> + '_ {
        self.trajectory
            .samples
            .iter()
            .map(|s| (s.time_s, [s.femur, s.tibia, s.patella]))
    }
}
