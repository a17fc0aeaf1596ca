//! [`StartState`]: what the descent of a squat run starts from.

use kneesim_prosthesis::{ContactSurfaces, CropSettings, Prosthesis, SeatedPose, SeatingSettings};

use crate::{Drive, SquatError, SquatSettings, SquatSimulation};

/// What the descent starts from: cropped surfaces, the seated pose, the quadriceps length
/// there, and the initial quadriceps tension.
pub(crate) struct StartState {
    /// The cropped articular surfaces.
    pub surfaces: ContactSurfaces,
    /// The seated pose at the initial flexion.
    pub seated: SeatedPose,
    /// Length of the whole quadriceps path there (m).
    pub quadriceps_length_m: f64,
    /// Initial quadriceps tension (N).
    pub preload_n: f64,
}

impl StartState {
    /// Seats the prosthesis at the initial flexion and finds the initial tension: the
    /// drive's preload, or the virtual-work estimate for the controlled drive.
    pub(crate) fn prepare(p: &Prosthesis, settings: &SquatSettings) -> Result<Self, SquatError> {
        let surfaces = ContactSurfaces::new(p, &CropSettings::default());
        let seating = SeatingSettings {
            flexion_deg: settings.initial_flexion_deg,
            ..SeatingSettings::default()
        };
        let seated = SeatedPose::seat(p, &surfaces, &seating)?;
        let lm = p.landmarks;
        let quadriceps_length_m = lm.quadriceps_path(&seated.femur, &seated.patella).length_m;
        let preload_n = match settings.drive {
            Drive::LoadDriven { preload_n, .. } => preload_n,
            Drive::Controlled { .. } => SquatSimulation::virtual_work_tension(
                p,
                &surfaces,
                &seating,
                &seated,
                p.anthropometry.body_weight,
            )?,
        };
        Ok(Self {
            surfaces,
            seated,
            quadriceps_length_m,
            preload_n,
        })
    }
}
