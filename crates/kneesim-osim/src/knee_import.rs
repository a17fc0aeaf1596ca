//! [`KneeImport`]: a knee found in an OpenSim model — femur, tibia and patella contact meshes
//! placed at the default pose, the side, the ground's axis convention, the insert's
//! material and the ligament bundles. Its frame inference is in `ground_frame.rs`, the
//! manifest it writes in `knee_manifest.rs`, the posing of the model's frames in `poser.rs`.

use std::path::{Path, PathBuf};

use kneesim_mesh::read_stl_file;
use kneesim_prosthesis::{ContactMaterial, Frame, Side};
use nalgebra::{Isometry3, Point3};

use kneesim_ligament::KneeBody;

use crate::knee_manifest::{comment_safe, same_file};
use crate::ligament_import::KneeBodyFrame;
use crate::poser::Poser;
use crate::{ContactMesh, LigamentImport, OsimError, OsimModel};

/// A contact mesh of one body, placed in the model's ground at the default pose.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedMesh {
    /// The body's name (`femur_distal_r`).
    pub body: String,
    /// The body's absolute component path (`/bodyset/femur_distal_r`).
    pub body_path: String,
    /// The `Smith2018ContactMesh`'s name.
    pub mesh: String,
    /// The `Smith2018ContactMesh`'s absolute component path
    /// (`/contactgeometryset/tibia_insert`).
    pub mesh_path: String,
    /// The mesh file, resolved as OpenSim does (beside the model, or in its `Geometry/`);
    /// where it is in neither, the path in `Geometry/` (or beside the model when there is no
    /// `Geometry/`) that the manifest names.
    pub file: PathBuf,
    /// Whether `file` exists. A missing mesh does not stop the import (the ligaments and
    /// placements are read all the same; the notes say so), but the manifest will not load
    /// until the file is there.
    pub file_found: bool,
    /// Ground ← mesh: the body's pose at the default coordinates composed with the frames
    /// and the mesh's `location`/`orientation` (m, ground axes).
    pub placement: Isometry3<f64>,
    /// Body ← mesh: the offset frames between the body and the mesh, and the mesh's
    /// `location`/`orientation` (m, body axes).
    pub in_body: Isometry3<f64>,
    /// The mesh's elastic layer as the model gives it.
    pub material: ContactMaterial,
    /// Bounding-box centre of the placed mesh (m, ground); the mesh frame's origin when the
    /// file is missing.
    pub centre: Point3<f64>,
}

/// The knee of an OpenSim model, ready to become a kneesim manifest.
///
/// - **Bodies:** the bodies whose names contain `femur`, `tibia` and `patella` (any case) that
///   carry a `Smith2018ContactMesh` (through any chain of `PhysicalOffsetFrame`s); where a body
///   carries several, the one an articular contact force uses, else the first.
/// - **Placement:** each body's ground pose follows the joint tree from ground, with every
///   joint's `SpatialTransform` at its coordinates' `default_value`s (0 where none is given):
///   `X_G,child = X_G,P · X_PC(q₀) · X_child,C⁻¹`; the mesh's is that composed with its frame's
///   offsets and its own `location` and `orientation` (body-fixed XYZ).
/// - **Side:** from the femur body's name (`…_r`, `…right…`; `…_l`, `…left…`), else the
///   model's name.
/// - **Frame:** superior is the ground axis nearest the direction from the tibial to the
///   femoral mesh's centre; medio-lateral the ground axis nearest the knee's flexion axis (the
///   rotation driven by the knee joint's coordinate named `…flex…`, else its first rotation);
///   anterior the side of the patellar mesh if there is one, else the side towards which
///   increasing knee flexion does *not* move the far end of the child segment (flexion moves
///   the tibia's distal end, or the femur's proximal end, posteriorly). When that is OpenSim's
///   convention (x anterior, y superior, z right) the manifest says `frame = "opensim"`, else
///   it gives the rotation.
/// - **Material:** `[contact]` from the tibial mesh (the insert): `elastic_modulus`,
///   `poissons_ratio`, `thickness` (kneesim's defaults where missing).
/// - **No patellar mesh:** the manifest asks for a generated dome
///   ([`GeneratedPatella::default`](kneesim_prosthesis::GeneratedPatella::default)).
/// - **Missing mesh file:** the import goes on with the mesh frame's origin as the mesh's
///   centre and says so in the notes; the manifest names the file where it should be.
/// - **Ligaments:** every `Blankevoort1991Ligament` on the femur, tibia and patella bodies
///   becomes a `[[ligaments.bundle]]` in the bodies' mesh coordinates, and every one that
///   cannot be represented is named in the notes with its reason ([`LigamentImport`]).
/// - **Notes:** model, mesh and bundle names are written with control characters escaped, so
///   that no name can end a header comment line and inject TOML.
#[derive(Debug, Clone, PartialEq)]
pub struct KneeImport {
    /// The model file.
    pub source: PathBuf,
    /// The model's name.
    pub model: String,
    /// Leg side.
    pub side: Side,
    /// The femoral mesh.
    pub femur: ImportedMesh,
    /// The tibial mesh (insert).
    pub tibia: ImportedMesh,
    /// The patellar mesh, if the model has one.
    pub patella: Option<ImportedMesh>,
    /// The ground's axis convention, as a kneesim `frame`.
    pub frame: Frame,
    /// The insert's elastic layer.
    pub contact: ContactMaterial,
    /// The ligament bundles, and those left out with their reasons.
    pub ligaments: LigamentImport,
    /// How each inference was made, for the manifest's header and the user (control
    /// characters escaped).
    pub notes: Vec<String>,
}

/// Farthest a contact mesh may be placed from the model's ground origin (m): 100. Models
/// stand at their ground's origin (a knee is about 0.5 m from it); a knee farther away is a
/// model in the wrong unit or a corrupt coordinate, and the manifest would fail at the squat.
pub const MAX_PLACEMENT_M: f64 = 100.0;

impl KneeImport {
    /// Reads a `.osim` file ([`OsimModel::read`]) and finds its knee ([`Self::from_model`]).
    ///
    /// # Errors
    /// Every [`OsimError`]: the file refused or unreadable, the model malformed or hostile
    /// (each message names the element and the fix), or no knee the import can place.
    pub fn read(path: &Path) -> Result<Self, OsimError> {
        Self::from_model(&OsimModel::read(path)?)
    }

    /// Finds the knee of a parsed model (see the type's documentation).
    pub fn from_model(model: &OsimModel) -> Result<Self, OsimError> {
        let poser = Poser::new(model);
        Self::check_joint_values(&poser)?;
        let mut notes = Vec::new();
        let femur = Self::body_mesh(&poser, "femur")?
            .ok_or_else(|| poser.err(Self::missing("femur", model)))?;
        let tibia = Self::body_mesh(&poser, "tibia")?
            .ok_or_else(|| poser.err(Self::missing("tibia", model)))?;
        let patella = Self::body_mesh(&poser, "patella")?;
        Self::check_distinct_files(&poser, [Some(&femur), Some(&tibia), patella.as_ref()])?;
        let side = Self::side(model, &femur.body).ok_or_else(|| {
            poser.err(format!(
                "cannot tell the side from the body `{}` or the model `{}`: name them …_r or …_l",
                femur.body, model.name
            ))
        })?;
        notes.push(format!(
            "side {} from the body and model names",
            match side {
                Side::Right => "right",
                Side::Left => "left",
            }
        ));
        let frame = Self::frame(&poser, &femur, &tibia, patella.as_ref(), &mut notes)?;
        let contact = tibia.material;
        if let Some(problem) = contact.problem() {
            return Err(OsimError::InvalidMaterial {
                path: model.path.clone(),
                mesh: tibia.mesh_path.clone(),
                problem,
            });
        }
        notes.push(format!(
            "[contact] from the tibial mesh `{}` (E {:.0} MPa, ν {}, {} mm)",
            tibia.mesh,
            contact.elastic_modulus_pa * 1e-6,
            contact.poissons_ratio,
            contact.thickness_m * 1e3
        ));
        if patella.is_none() {
            notes.push(
                "no patellar contact mesh: a dome button is generated on the trochlea".into(),
            );
        }
        Self::missing_mesh_notes([Some(&femur), Some(&tibia), patella.as_ref()], &mut notes);
        let bodies = [
            (KneeBody::Femur, Some(&femur)),
            (KneeBody::Tibia, Some(&tibia)),
            (KneeBody::Patella, patella.as_ref()),
        ]
        .into_iter()
        .filter_map(|(k, m)| m.map(|m| KneeBodyFrame::new(k, m)))
        .collect();
        let ligaments = LigamentImport::new(&poser, bodies);
        Self::ligament_notes(&ligaments, model.ligaments.len(), &mut notes);
        let knee = Self {
            source: model.path.clone(),
            model: model.name.clone(),
            side,
            femur,
            tibia,
            patella,
            frame,
            contact,
            ligaments,
            notes: notes.iter().map(|n| comment_safe(n)).collect(),
        };
        knee.check_manifest_numbers()?;
        Ok(knee)
    }

    /// A note for each mesh whose file is missing.
    fn missing_mesh_notes(meshes: [Option<&ImportedMesh>; 3], notes: &mut Vec<String>) {
        for m in meshes.into_iter().flatten() {
            if !m.file_found {
                notes.push(format!(
                    "the contact mesh `{}` of `{}` is missing (expected at {}): placed and read without it (its centre taken at its frame's origin); put the file there before loading the manifest",
                    m.mesh, m.body, m.file.display()
                ));
            }
        }
    }

    /// The notes on the ligaments: how many were imported per group, and each one left out
    /// with its reason.
    fn ligament_notes(ligaments: &LigamentImport, in_model: usize, notes: &mut Vec<String>) {
        let groups: Vec<String> = ligaments
            .group_counts()
            .iter()
            .map(|(g, n)| format!("{g} {n}"))
            .collect();
        notes.push(format!(
            "ligaments: {} of the model's {in_model} Blankevoort1991Ligament bundles in [ligaments]{}{}",
            ligaments.table.bundle.len(),
            if groups.is_empty() {
                String::new()
            } else {
                format!(" ({})", groups.join(", "))
            },
            if ligaments.skipped.is_empty() {
                String::new()
            } else {
                format!("; {} not imported:", ligaments.skipped.len())
            }
        ));
        for s in &ligaments.skipped {
            notes.push(format!("ligament `{}` not imported: {}", s.name, s.reason));
        }
    }

    fn missing(what: &str, model: &OsimModel) -> String {
        let meshes: Vec<_> = model
            .contact_meshes
            .iter()
            .map(|m| format!("{} on {}", m.name, m.frame))
            .collect();
        format!(
            "no body whose name contains `{what}` carries a Smith2018ContactMesh (bodies: {:?}; contact meshes: {:?}): add the {what}'s contact mesh to the model",
            model.bodies, meshes
        )
    }

    /// The contact mesh of the body named like `what`, placed in ground.
    fn body_mesh(poser: &Poser, what: &str) -> Result<Option<ImportedMesh>, OsimError> {
        let model = poser.model;
        let mut candidates: Vec<(&ContactMesh, String)> = Vec::new();
        for m in &model.contact_meshes {
            let (body, _) = poser.on_body(&m.frame)?;
            let name = body
                .rsplit('/')
                .next()
                .unwrap_or_default()
                .to_ascii_lowercase();
            if name.contains(what) {
                candidates.push((m, body));
            }
        }
        let Some((mesh, body)) = candidates
            .iter()
            .find(|(m, _)| model.meshes_in_contact.contains(&m.path))
            .or(candidates.first())
            .cloned()
        else {
            return Ok(None);
        };
        if mesh.scale_factors != [1.0; 3] {
            return Err(poser.err(format!(
                "{}: scale_factors {:?} are not supported: scale the mesh file instead",
                mesh.path, mesh.scale_factors
            )));
        }
        let placement = poser.pose(&mesh.frame)? * mesh.offset;
        Self::check_placement(poser, mesh, &placement)?;
        let in_body = poser.on_body(&mesh.frame)?.1 * mesh.offset;
        let (file, centre, file_found) = Self::mesh_file(poser, mesh, &placement)?;
        let d = ContactMaterial::default();
        Ok(Some(ImportedMesh {
            body: body.rsplit('/').next().unwrap_or_default().to_string(),
            mesh: mesh.name.clone(),
            mesh_path: mesh.path.clone(),
            file_found,
            file,
            body_path: body,
            placement,
            in_body,
            material: ContactMaterial {
                elastic_modulus_pa: mesh.elastic_modulus_pa.unwrap_or(d.elastic_modulus_pa),
                poissons_ratio: mesh.poissons_ratio.unwrap_or(d.poissons_ratio),
                thickness_m: mesh.thickness_m.unwrap_or(d.thickness_m),
            },
            centre,
        }))
    }

    /// Where the mesh file of `mesh` is (beside the model or in its `Geometry/` folder, as
    /// OpenSim looks), the centre of its triangles placed by `placement` (or the placement's
    /// origin when the file is missing), and whether it was found.
    fn mesh_file(
        poser: &Poser,
        mesh: &ContactMesh,
        placement: &Isometry3<f64>,
    ) -> Result<(PathBuf, Point3<f64>, bool), OsimError> {
        let model = poser.model;
        let dir = model.path.parent().unwrap_or(Path::new("."));
        let geometry = dir.join("Geometry");
        let candidates = [dir.join(&mesh.mesh_file), geometry.join(&mesh.mesh_file)];
        // A regular file where OpenSim looks; else anything there (a FIFO, a device, a
        // directory), which the STL reader refuses by what it is, not as "missing".
        let found = candidates
            .iter()
            .find(|p| p.is_file())
            .or_else(|| candidates.iter().find(|p| std::fs::metadata(p).is_ok()))
            .cloned();
        let file_found = found.is_some();
        let centre_and_file = match found {
            Some(file) => {
                let stl = read_stl_file(&file).map_err(|error| OsimError::Mesh {
                    path: model.path.clone(),
                    mesh: mesh.path.clone(),
                    error: Box::new(error),
                })?;
                let mut merged = stl.merged_mesh();
                merged.transform(placement);
                let centre = merged.aabb().map(|b| b.center()).ok_or_else(|| {
                    poser.err(format!(
                        "{}: {} has no triangles",
                        mesh.path,
                        file.display()
                    ))
                })?;
                (file, centre)
            }
            None if geometry.is_dir() => (
                geometry.join(&mesh.mesh_file),
                Point3::from(placement.translation.vector),
            ),
            None => (
                dir.join(&mesh.mesh_file),
                Point3::from(placement.translation.vector),
            ),
        };
        let (file, centre) = centre_and_file;
        Ok((file, centre, file_found))
    }

    /// Refuses a mesh placement that is not finite or farther than [`MAX_PLACEMENT_M`] from
    /// the ground's origin, naming the mesh and its frame.
    fn check_placement(
        poser: &Poser,
        mesh: &ContactMesh,
        placement: &Isometry3<f64>,
    ) -> Result<(), OsimError> {
        let t = placement.translation.vector;
        let finite = t.iter().all(|v| v.is_finite())
            && placement.rotation.coords.iter().all(|v| v.is_finite());
        if finite && t.norm() <= MAX_PLACEMENT_M {
            return Ok(());
        }
        Err(OsimError::InvalidNumber {
            path: poser.model.path.clone(),
            element: format!(
                "{} (on {}), placed at the coordinates' defaults,",
                mesh.path, mesh.frame
            ),
            value: format!("translation [{}, {}, {}] m", t.x, t.y, t.z),
            reason: format!(
                "not within {MAX_PLACEMENT_M} m of the ground's origin: check the <default_value>s of the coordinates and the translations of the joints and frames above it (in metres)"
            ),
        })
    }

    /// Refuses a joint whose `TransformAxis` function is not finite (or beyond
    /// [`MAX_NUMBER_MAGNITUDE`](crate::MAX_NUMBER_MAGNITUDE)) at its coordinate's default
    /// value, or has no finite slope there, naming the joint, the axis and the value.
    fn check_joint_values(poser: &Poser) -> Result<(), OsimError> {
        for j in &poser.model.joints {
            let axes = j
                .transform
                .rotations
                .iter()
                .chain(&j.transform.translations);
            for a in axes {
                let q = a
                    .coordinate
                    .as_ref()
                    .and_then(|c| poser.defaults.get(c))
                    .copied()
                    .unwrap_or(0.0);
                let (v, slope) = (a.function.value(q), a.function.slope(q));
                let ok = |x: f64| x.is_finite() && x.abs() <= crate::MAX_NUMBER_MAGNITUDE;
                if !(ok(v) && slope.is_finite()) {
                    return Err(OsimError::InvalidNumber {
                        path: poser.model.path.clone(),
                        element: format!(
                            "joint `{}` TransformAxis {} at {} = {q}",
                            j.name,
                            a.name,
                            a.coordinate.as_deref().unwrap_or("(no coordinate) 0")
                        ),
                        value: format!("{v} (slope {slope})"),
                        reason: format!(
                            "its function's value must be finite and at most {:e} in magnitude at the coordinate's default: check the function's numbers and the coordinate's <default_value>",
                            crate::MAX_NUMBER_MAGNITUDE
                        ),
                    });
                }
            }
        }
        Ok(())
    }

    /// Refuses two of the knee's meshes that are one file (the same path, a link to it, or a
    /// hard link): the femur's STL given as the tibia's.
    fn check_distinct_files(
        poser: &Poser,
        meshes: [Option<&ImportedMesh>; 3],
    ) -> Result<(), OsimError> {
        let found: Vec<&ImportedMesh> = meshes
            .into_iter()
            .flatten()
            .filter(|m| m.file_found)
            .collect();
        for (i, a) in found.iter().enumerate() {
            for b in &found[i + 1..] {
                if same_file(&a.file, &b.file) {
                    return Err(OsimError::SameMeshFile {
                        path: poser.model.path.clone(),
                        first: format!("`{}` of `{}`", a.mesh, a.body),
                        second: format!("`{}` of `{}`", b.mesh, b.body),
                        file: b.file.clone(),
                    });
                }
            }
        }
        Ok(())
    }

    /// Refuses a manifest with a number that is not finite: a last check that nothing the
    /// model gave reaches the file as NaN or infinity, naming the manifest key.
    fn check_manifest_numbers(&self) -> Result<(), OsimError> {
        let Ok(value) = toml::Value::try_from(self.manifest(Path::new("."))) else {
            return Ok(());
        };
        match kneesim_prosthesis::first_non_finite(&value, "manifest") {
            Some((key, v)) => Err(OsimError::InvalidNumber {
                path: self.source.clone(),
                element: format!("`{key}` of the manifest it would write"),
                value: v.to_string(),
                reason: "not finite: check the model's numbers behind it".into(),
            }),
            None => Ok(()),
        }
    }

    fn side(model: &OsimModel, body: &str) -> Option<Side> {
        [body, model.name.as_str()].iter().find_map(|n| {
            let n = n.to_ascii_lowercase();
            if n.ends_with("_r") || n.contains("_r_") || n.contains("right") {
                Some(Side::Right)
            } else if n.ends_with("_l") || n.contains("_l_") || n.contains("left") {
                Some(Side::Left)
            } else {
                None
            }
        })
    }
}
