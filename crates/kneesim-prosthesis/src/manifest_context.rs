//! [`ManifestContext`]: the stages of building a [`Prosthesis`](crate::Prosthesis) from a
//! manifest — its frame and placements, the components read and converted, the landmarks
//! resolved and the patella read or generated.

use std::path::Path;

use kneesim_mesh::{RepairReport, RepairSettings, StlDocument, SurfaceMesh, repair, split_shells};
use nalgebra::{Isometry3, Point3, Rotation3};

use crate::load_warning::own_superior_axis;
use crate::plausibility_checks::check_units;
use crate::raw_components::{RawComponents, stray_vertex};
use crate::{
    Anthropometry, Component, ComponentFiles, ComponentKind, FemurLandmarks, GeneratedPatella,
    LandmarkInputs, Landmarks, Manifest, PatellaLandmarkOverrides, PatellaLandmarks, PatellaSource,
    ProsthesisError, Units,
};

/// What the stages of [`Prosthesis::from_manifest`] share: the manifest, the files named in
/// errors, and the manifest's frame and placements.
pub(crate) struct ManifestContext<'m> {
    manifest: &'m Manifest,
    /// The manifest file (named in manifest errors).
    manifest_path: &'m Path,
    /// The file the user gave (named in mesh and landmark errors).
    source: &'m Path,
    /// The manifest's `frame`: file axes → project axes.
    pub(crate) rotation: Rotation3<f64>,
    /// Each component's `[placement.…]` pose (file units and frame), by `ComponentKind`.
    pub(crate) placements: [Isometry3<f64>; 3],
}

impl<'m> ManifestContext<'m> {
    /// Reads the manifest's `frame` rotation and its `[placement.…]` poses.
    pub(crate) fn new(
        manifest: &'m Manifest,
        manifest_path: &'m Path,
        source: &'m Path,
    ) -> Result<Self, ProsthesisError> {
        let rotation = manifest
            .frame
            .rotation()
            .map_err(|e| ProsthesisError::Frame {
                path: manifest_path.to_path_buf(),
                cause: e,
            })?;
        let placements =
            manifest
                .placement
                .isometries()
                .map_err(|(kind, e)| ProsthesisError::Placement {
                    path: manifest_path.to_path_buf(),
                    component: kind.name(),
                    cause: e,
                })?;
        Ok(Self {
            manifest,
            manifest_path,
            source,
            rotation,
            placements,
        })
    }

    /// Reads the meshes the manifest names, relative paths resolved against `base`, or, given
    /// the `combined` STL document of all three components, takes them from it.
    pub(crate) fn raw(
        &self,
        base: &Path,
        combined: Option<StlDocument>,
    ) -> Result<RawComponents, ProsthesisError> {
        match combined {
            Some(doc) => {
                RawComponents::from_combined(doc, self.source, self.manifest.units, &self.rotation)
            }
            None => RawComponents::read(self.manifest, self.manifest_path, base, &self.rotation),
        }
    }

    /// The femur, the tibia and (unless `patella_generated`) the patella of `raw`, each
    /// placed, repaired, checked and converted to metres in the project frame.
    pub(crate) fn components(
        &self,
        raw: &RawComponents,
        patella_generated: bool,
    ) -> Result<(Component, Component, Option<Component>), ProsthesisError> {
        let build = |kind: ComponentKind| {
            build_component(
                kind,
                raw,
                &self.placements[kind as usize],
                (self.manifest.units, &self.rotation),
                self.manifest_path,
            )
        };
        let femur = build(ComponentKind::Femur)?;
        let tibia = build(ComponentKind::Tibia)?;
        let patella_file = if patella_generated {
            None
        } else {
            Some(build(ComponentKind::Patella)?)
        };
        Ok((femur, tibia, patella_file))
    }

    /// Resolves the tibia's and the femur's landmarks (detected, or the manifest's converted
    /// to metres in the model frame), then the patella: the file's with its landmarks, or the
    /// dome `generated` on the femur's trochlea with its exact ones.
    pub(crate) fn landmarks(
        &self,
        anthropometry: &Anthropometry,
        femur: &Component,
        tibia: &Component,
        patella_file: Option<Component>,
        generated: Option<GeneratedPatella>,
    ) -> Result<(Component, Landmarks), ProsthesisError> {
        let manifest = self.manifest;
        let scale = manifest.units.to_metres();
        let to_model = |kind: ComponentKind, p: [f64; 3]| {
            let placed = self.placements[kind as usize] * Point3::from(p);
            Point3::from(self.rotation * (placed.coords * scale))
        };
        let inputs = LandmarkInputs {
            side: manifest.side,
            anthropometry,
            overrides: &manifest.landmarks,
            to_model: &to_model,
            path: self.source,
            tibia_up: own_superior_axis(
                &self.placements[ComponentKind::Tibia as usize],
                &self.rotation,
            ),
        };
        let tibia_lm = inputs.tibia(&tibia.mesh)?;
        let femur_lm = inputs.femur(&femur.mesh, inputs.mid_plane(&tibia.mesh)?)?;
        let (patella, patella_lm) = match (patella_file, generated) {
            (Some(p), _) => {
                let lm = inputs.patella(&p.mesh)?;
                (p, lm)
            }
            (None, Some(g)) => generate_patella(&g, &femur_lm, self.manifest_path)?,
            (None, None) => return Err(unreachable_err(self.source)),
        };
        let landmarks = Landmarks {
            femur: femur_lm,
            tibia: tibia_lm,
            patella: patella_lm,
        };
        Ok((patella, landmarks))
    }
}

/// The generated patella the manifest asks for, checked; `None` for a patella file.
pub(crate) fn generated_patella(
    manifest: &Manifest,
    manifest_path: &Path,
) -> Result<Option<GeneratedPatella>, ProsthesisError> {
    let Some(ComponentFiles {
        patella: PatellaSource::Generated(g),
        ..
    }) = &manifest.components
    else {
        return Ok(None);
    };
    let err = |problem: String| ProsthesisError::GeneratedPatella {
        path: manifest_path.to_path_buf(),
        problem,
    };
    if let Some(problem) = g.problem() {
        return Err(err(problem));
    }
    if manifest.placement.patella.is_some() {
        return Err(err("[placement.patella] places a patella file, but the patella is generated (on the trochlea): remove [placement.patella]".into()));
    }
    if manifest.landmarks.patella != PatellaLandmarkOverrides::default() {
        return Err(err("[landmarks.patella] is for a patella file; a generated patella's landmarks are exact: remove [landmarks.patella]".into()));
    }
    Ok(Some(*g))
}

/// Generates the patellar dome on the femur's trochlea, with its exact landmarks.
fn generate_patella(
    g: &GeneratedPatella,
    femur: &FemurLandmarks,
    manifest_path: &Path,
) -> Result<(Component, PatellaLandmarks), ProsthesisError> {
    let button = g
        .build(femur)
        .map_err(|problem| ProsthesisError::GeneratedPatella {
            path: manifest_path.to_path_buf(),
            problem,
        })?;
    let shells = split_shells(&button.mesh);
    let component = Component {
        kind: ComponentKind::Patella,
        mesh: button.mesh,
        shells,
        source: manifest_path.to_path_buf(),
        generated: Some(*g),
        repair: RepairReport::default(),
    };
    Ok((component, button.landmarks))
}

/// Places, repairs, checks and converts one component read from a file.
fn build_component(
    kind: ComponentKind,
    raw: &RawComponents,
    placement: &Isometry3<f64>,
    (units, rotation): (Units, &Rotation3<f64>),
    manifest_path: &Path,
) -> Result<Component, ProsthesisError> {
    let k = kind as usize;
    let mut merged = SurfaceMesh::default();
    for m in &raw.meshes[k] {
        merged.append(m);
    }
    if *placement != Isometry3::identity() {
        merged.transform(placement);
    }
    let (mut mesh, report) = repair(&merged, &RepairSettings::default());
    if mesh.triangle_count() == 0 {
        return Err(ProsthesisError::DegenerateMesh {
            path: raw.sources[k].clone(),
            what: kind.name(),
            triangles: merged.triangle_count(),
            stray_vertex: stray_vertex(&merged),
        });
    }
    check_units(&mesh, kind, units, &raw.sources[k], manifest_path)?;
    mesh.scale(units.to_metres());
    mesh.rotate(rotation);
    let shells = split_shells(&mesh);
    Ok(Component {
        kind,
        mesh,
        shells,
        source: raw.sources[k].clone(),
        generated: None,
        repair: report,
    })
}

/// The error of a component that the earlier stages guarantee (never returned).
fn unreachable_err(path: &Path) -> ProsthesisError {
    ProsthesisError::Components {
        path: path.to_path_buf(),
        message: "internal: component missing".into(),
    }
}
