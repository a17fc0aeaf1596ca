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
        // The controlled drive's tension comes from a second seating 2° deeper: both are
        // seated at once, the second on its own thread (the seating's wall time halves on two
        // cores; each pose is what it would be alone).
        let controlled = matches!(settings.drive, Drive::Controlled { .. });
        let (seated, next) = std::thread::scope(|scope| {
            let next = controlled.then(|| {
                scope.spawn(|| {
                    SeatedPose::seat(
                        p,
                        &surfaces,
                        &SquatSimulation::virtual_work_seating(&seating),
                    )
                })
            });
            let seated = SeatedPose::seat(p, &surfaces, &seating);
            (seated, next.map(|h| h.join()))
        });
        let seated = seated?;
        let lm = p.landmarks;
        let quadriceps_length_m = lm.quadriceps_path(&seated.femur, &seated.patella).length_m;
        let preload_n = match (settings.drive, next) {
            (Drive::LoadDriven { preload_n, .. }, _) => preload_n,
            (Drive::Controlled { .. }, Some(Ok(next))) => {
                SquatSimulation::virtual_work_tension_between(
                    p,
                    &seated,
                    &next?,
                    p.anthropometry.body_weight,
                )?
            }
            (Drive::Controlled { .. }, _) => {
                return Err(SquatError::Build(
                    "the seating at 2° more flexion (for the quadriceps' initial tension) panicked"
                        .into(),
                ));
            }
        };
        Ok(Self {
            surfaces,
            seated,
            quadriceps_length_m,
            preload_n,
        })
    }
}
