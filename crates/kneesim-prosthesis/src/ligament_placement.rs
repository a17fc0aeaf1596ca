//! The manifest's `[ligaments]` in metres in the bodies' model frames.

use std::path::Path;

use kneesim_ligament::{KneeBody, LigamentModel};
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion};

use crate::{ComponentKind, Manifest, ProsthesisError};

/// The component a ligament body is.
fn component(body: KneeBody) -> ComponentKind {
    match body {
        KneeBody::Femur => ComponentKind::Femur,
        KneeBody::Tibia => ComponentKind::Tibia,
        KneeBody::Patella => ComponentKind::Patella,
    }
}

/// Converts `manifest.ligaments` as the loader converts landmarks: a body's file
/// coordinates `p` (manifest units) go to `R_frame · (s · (placement · p))` in its model
/// frame (m), `s` the unit's size in metres; wrap surfaces' frames turn with them.
///
/// # Errors
/// [`ProsthesisError::Ligaments`] naming the manifest and the bundle.
pub(crate) fn ligament_model(
    manifest: &Manifest,
    manifest_path: &Path,
    rotation: &Rotation3<f64>,
    placements: &[Isometry3<f64>; 3],
) -> Result<LigamentModel, ProsthesisError> {
    let scale = manifest.units.to_metres();
    let frame = UnitQuaternion::from_rotation_matrix(rotation);
    let to_model = |body: KneeBody| {
        let placed = placements[component(body) as usize];
        Isometry3::from_parts(
            Translation3::from(rotation * (placed.translation.vector * scale)),
            frame * placed.rotation,
        )
    };
    manifest
        .ligaments
        .resolve(to_model, scale)
        .map_err(|source| ProsthesisError::Ligaments {
            path: manifest_path.to_path_buf(),
            cause: source,
        })
}
