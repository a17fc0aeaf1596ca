//! [`Prosthesis`]: a loaded, checked prosthesis model, and how it is read from files.

use std::path::{Path, PathBuf};

use kneesim_mesh::{
    RepairReport, RepairSettings, StlDocument, SurfaceMesh, read_stl_file, repair, split_shells,
};
use nalgebra::{Isometry3, Point3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{
    Anthropometry, Component, ComponentFiles, ComponentKind, ContactMaterial, FemurLandmarks,
    GeneratedPatella, LandmarkInputs, Landmarks, Manifest, PatellaLandmarkOverrides,
    PatellaLandmarks, PatellaSource, ProsthesisError, STRAY_SHELL_GAP_RELATIVE, Side, Units,
    classify_shells,
};

/// A prosthesis ready to simulate: three components in metres in the project frame (x
/// medio-lateral, y superior, z anterior) at their as-assembled pose (the model frame), with
/// landmarks and segment properties.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Prosthesis {
    /// Name (manifest `name`, else the file stem).
    pub name: String,
    /// Free text from the manifest.
    pub description: Option<String>,
    /// Leg side.
    pub side: Side,
    /// The file the user gave (STL or manifest).
    pub source: PathBuf,
    /// Femoral component.
    pub femur: Component,
    /// Tibial component.
    pub tibia: Component,
    /// Patellar component.
    pub patella: Component,
    /// Landmarks (m, model frame).
    pub landmarks: Landmarks,
    /// Segment lengths and mass properties.
    pub anthropometry: Anthropometry,
    /// The elastic layer of the articular contact (manifest `[contact]`, UHMWPE by default).
    pub contact_material: ContactMaterial,
    /// Raw `[squat]` table of the manifest, for the simulation settings.
    pub squat_settings: Option<toml::Table>,
    /// Ligament bundles of the manifest's `[ligaments]` (m, the bodies' model frames; empty
    /// without one). The squat models them with `[squat] ligaments = "full"`.
    pub ligaments: kneesim_ligament::LigamentModel,
}

/// Meshes of one or more files in file units, before conversion.
struct RawComponents {
    meshes: [Vec<SurfaceMesh>; 3],
    sources: [PathBuf; 3],
}

fn solid_kind(name: &str) -> Option<ComponentKind> {
    let n = name.to_ascii_lowercase();
    if n.contains("femur") || n.contains("femoral") {
        Some(ComponentKind::Femur)
    } else if n.contains("tibia") || n.contains("tibial") || n.contains("insert") {
        Some(ComponentKind::Tibia)
    } else if n.contains("patella") || n.contains("patellar") {
        Some(ComponentKind::Patella)
    } else {
        None
    }
}

impl Prosthesis {
    /// Loads a prosthesis from a `.stl` (all three components; a `name.toml` beside it is read
    /// as its sidecar manifest) or a `.toml` manifest.
    pub fn load(path: &Path) -> Result<Self, ProsthesisError> {
        if path.is_dir() {
            return Err(ProsthesisError::IsDirectory {
                path: path.to_path_buf(),
            });
        }
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let (manifest, manifest_path) = match ext.as_deref() {
            Some("toml") => (Manifest::read(path)?, path.to_path_buf()),
            Some("stl") => {
                // The OS's own reason: "no such file", or a symbolic-link loop, or no
                // permission (`exists()` says "no" to all three).
                if let Err(source) = std::fs::metadata(path) {
                    return Err(ProsthesisError::Io {
                        path: path.to_path_buf(),
                        source,
                    });
                }
                let sidecar = path.with_extension("toml");
                let mut m = if sidecar.is_file() {
                    Manifest::read(&sidecar)?
                } else {
                    Manifest::default()
                };
                if m.components.is_none() {
                    m.stl = Some(path.file_name().map(PathBuf::from).unwrap_or_default());
                }
                (m, sidecar)
            }
            _ => {
                return Err(ProsthesisError::UnknownInputType {
                    path: path.to_path_buf(),
                });
            }
        };
        let base = path.parent().unwrap_or(Path::new("."));
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Self::from_manifest(manifest, &manifest_path, base, &stem, path)
    }

    /// Builds a prosthesis from a parsed manifest; relative paths are resolved against `base`.
    ///
    /// Stages: the manifest's frame and placements are read ([`ManifestContext::new`]); the
    /// component meshes are read, placed (`[placement.…]`, file units and frame), repaired,
    /// checked for units, converted to metres in the project frame
    /// ([`ManifestContext::components`]); the assembly is checked (assembled, femur above
    /// tibia, patella in front); the segments and the contact material are checked; the
    /// tibia's and the femur's landmarks are resolved, the patella is read or generated on the
    /// trochlea, and its landmarks resolved ([`ManifestContext::landmarks`]).
    pub fn from_manifest(
        manifest: Manifest,
        manifest_path: &Path,
        base: &Path,
        default_name: &str,
        source: &Path,
    ) -> Result<Self, ProsthesisError> {
        let context = ManifestContext::new(&manifest, manifest_path, source)?;
        let generated = generated_patella(&manifest, manifest_path)?;
        let (femur, tibia, patella_file) = context.components(base, generated.is_some())?;
        check_assembled(&femur, &tibia, patella_file.as_ref(), source)?;
        check_plausible(&femur, &tibia, patella_file.as_ref(), source, &manifest)?;
        let anthropometry = Anthropometry::from_overrides(&manifest.segments, manifest_path)?;
        if let Some(problem) = manifest.contact.problem() {
            return Err(ProsthesisError::ContactMaterial {
                path: manifest_path.to_path_buf(),
                problem,
            });
        }
        let (patella, landmarks) =
            context.landmarks(&anthropometry, &femur, &tibia, patella_file, generated)?;
        let ligaments = crate::ligament_placement::ligament_model(
            &manifest,
            manifest_path,
            &context.rotation,
            &context.placements,
        )?;
        Ok(Self {
            name: manifest
                .name
                .clone()
                .unwrap_or_else(|| default_name.to_string()),
            description: manifest.description.clone(),
            side: manifest.side,
            source: source.to_path_buf(),
            femur,
            tibia,
            patella,
            landmarks,
            anthropometry,
            contact_material: manifest.contact,
            squat_settings: manifest.squat.clone(),
            ligaments,
        })
    }

    /// Reads the meshes the manifest names, in file units and frame (a generated patella has
    /// none).
    fn read_raw(
        manifest: &Manifest,
        manifest_path: &Path,
        base: &Path,
        rotation: &Rotation3<f64>,
    ) -> Result<RawComponents, ProsthesisError> {
        match (&manifest.stl, &manifest.components) {
            (Some(_), Some(_)) => Err(ProsthesisError::ManifestFiles {
                path: manifest_path.to_path_buf(),
                message: "gives both `stl` and [components]: keep one".into(),
            }),
            (None, None) => Err(ProsthesisError::ManifestFiles {
                path: manifest_path.to_path_buf(),
                message: "names no mesh: add `stl = \"file.stl\"` or a [components] table with femur, tibia and patella".into(),
            }),
            (Some(stl), None) => {
                let path = base.join(stl);
                check_named_file(manifest_path, "stl", &path)?;
                Self::read_combined(&path, manifest.units, rotation)
            }
            (None, Some(c)) => {
                let mut meshes: [Vec<SurfaceMesh>; 3] = Default::default();
                let patella = match &c.patella {
                    PatellaSource::File(p) => Some(base.join(p)),
                    PatellaSource::Generated(_) => None,
                };
                let sources = [
                    base.join(&c.femur),
                    base.join(&c.tibia),
                    patella.clone().unwrap_or_else(|| manifest_path.to_path_buf()),
                ];
                let keys = ["components.femur", "components.tibia", "components.patella"];
                for (k, p) in sources.iter().enumerate() {
                    if k == 2 && patella.is_none() {
                        continue;
                    }
                    check_named_file(manifest_path, keys[k], p)?;
                    let doc = Self::read_doc(p)?;
                    meshes[k] = vec![doc.merged_mesh()];
                }
                Ok(RawComponents { meshes, sources })
            }
        }
    }

    fn read_doc(path: &Path) -> Result<StlDocument, ProsthesisError> {
        if path.is_dir() {
            return Err(ProsthesisError::IsDirectory {
                path: path.to_path_buf(),
            });
        }
        Ok(read_stl_file(path)?)
    }

    /// Reads one STL holding all three components: named solids if every solid's name says
    /// which component it is, else connected shells classified by position.
    fn read_combined(
        path: &Path,
        units: Units,
        rotation: &Rotation3<f64>,
    ) -> Result<RawComponents, ProsthesisError> {
        let doc = Self::read_doc(path)?;
        let sources = [path.to_path_buf(), path.to_path_buf(), path.to_path_buf()];
        let kinds: Vec<Option<ComponentKind>> = doc
            .solids
            .iter()
            .map(|s| s.name.as_deref().and_then(solid_kind))
            .collect();
        if doc.solids.len() >= 3 && kinds.iter().all(Option::is_some) {
            let mut meshes: [Vec<SurfaceMesh>; 3] = Default::default();
            for (s, k) in doc.solids.iter().zip(&kinds) {
                if let Some(k) = k {
                    meshes[*k as usize].push(s.mesh.clone());
                }
            }
            if let Some(missing) = ComponentKind::ALL
                .iter()
                .find(|k| meshes[**k as usize].is_empty())
            {
                return Err(ProsthesisError::Components {
                    path: path.to_path_buf(),
                    message: format!(
                        "named solids give no {}: name one solid `{}`",
                        missing.name(),
                        missing.name()
                    ),
                });
            }
            return Ok(RawComponents { meshes, sources });
        }
        // Classify in the project frame and metres, then hand back file-unit meshes.
        // Weld and drop degenerate triangles only: orientation does not matter for splitting
        // and classifying, and leaving it to each component's repair below keeps the flips
        // in that component's report.
        let merged = doc.merged_mesh();
        let weld_only = RepairSettings {
            orient: false,
            ..RepairSettings::default()
        };
        let (welded, _) = repair(&merged, &weld_only);
        if welded.triangle_count() == 0 {
            return Err(ProsthesisError::DegenerateMesh {
                path: path.to_path_buf(),
                what: "file",
                triangles: merged.triangle_count(),
                stray_vertex: stray_vertex(&merged),
            });
        }
        let scale = units.to_metres();
        let mut shells = split_shells(&welded);
        for s in &mut shells {
            s.scale(scale);
            s.rotate(rotation);
        }
        let classified = classify_shells(shells, path)?;
        let inv = rotation.inverse();
        let meshes = classified.map(|group| {
            group
                .into_iter()
                .map(|mut m| {
                    m.rotate(&inv);
                    m.scale(1.0 / scale);
                    m
                })
                .collect()
        });
        Ok(RawComponents { meshes, sources })
    }

    /// The component of the given kind.
    pub fn component(&self, kind: ComponentKind) -> &Component {
        match kind {
            ComponentKind::Femur => &self.femur,
            ComponentKind::Tibia => &self.tibia,
            ComponentKind::Patella => &self.patella,
        }
    }

    /// Every file this prosthesis was read from, in a fixed order without repeats: the file
    /// the user gave, its sidecar manifest (if one was read), then the component STLs. These
    /// are the inputs whose hashes a run's provenance records.
    pub fn input_files(&self) -> Vec<PathBuf> {
        let mut out = vec![self.source.clone()];
        let is_stl = self
            .source
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("stl"));
        let sidecar = self.source.with_extension("toml");
        if is_stl && sidecar.is_file() {
            out.push(sidecar);
        }
        for c in [&self.femur, &self.tibia, &self.patella] {
            if !out.contains(&c.source) {
                out.push(c.source.clone());
            }
        }
        out
    }

    /// Total triangle count of the three components.
    pub fn triangle_count(&self) -> usize {
        self.femur.mesh.triangle_count()
            + self.tibia.mesh.triangle_count()
            + self.patella.mesh.triangle_count()
    }

    /// What the repairs changed, per component.
    pub fn repairs(&self) -> [(ComponentKind, &RepairReport); 3] {
        [
            (ComponentKind::Femur, &self.femur.repair),
            (ComponentKind::Tibia, &self.tibia.repair),
            (ComponentKind::Patella, &self.patella.repair),
        ]
    }
}

/// What the stages of [`Prosthesis::from_manifest`] share: the manifest, the files named in
/// errors, and the manifest's frame and placements.
struct ManifestContext<'m> {
    manifest: &'m Manifest,
    /// The manifest file (named in manifest errors).
    manifest_path: &'m Path,
    /// The file the user gave (named in mesh and landmark errors).
    source: &'m Path,
    /// The manifest's `frame`: file axes → project axes.
    rotation: Rotation3<f64>,
    /// Each component's `[placement.…]` pose (file units and frame), by `ComponentKind`.
    placements: [Isometry3<f64>; 3],
}

impl<'m> ManifestContext<'m> {
    /// Reads the manifest's `frame` rotation and its `[placement.…]` poses.
    fn new(
        manifest: &'m Manifest,
        manifest_path: &'m Path,
        source: &'m Path,
    ) -> Result<Self, ProsthesisError> {
        let rotation = manifest
            .frame
            .rotation()
            .map_err(|e| ProsthesisError::Frame {
                path: manifest_path.to_path_buf(),
                source: e,
            })?;
        let placements =
            manifest
                .placement
                .isometries()
                .map_err(|(kind, e)| ProsthesisError::Placement {
                    path: manifest_path.to_path_buf(),
                    component: kind.name(),
                    source: e,
                })?;
        Ok(Self {
            manifest,
            manifest_path,
            source,
            rotation,
            placements,
        })
    }

    /// Reads the femur, the tibia and (unless `patella_generated`) the patella file, each
    /// placed, repaired, checked and converted to metres in the project frame; relative paths
    /// are resolved against `base`.
    fn components(
        &self,
        base: &Path,
        patella_generated: bool,
    ) -> Result<(Component, Component, Option<Component>), ProsthesisError> {
        let raw = Prosthesis::read_raw(self.manifest, self.manifest_path, base, &self.rotation)?;
        let build = |kind: ComponentKind| {
            build_component(
                kind,
                &raw,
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
    fn landmarks(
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
            tibia_up: tibia_superior(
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

/// The tibia's own superior axis in the model frame: the file frame's superior axis turned by
/// the tibia's placement, `R_frame · R_placement · R_frameᵀ · y`; exactly `y` without a
/// placement rotation.
fn tibia_superior(placement: &Isometry3<f64>, frame: &Rotation3<f64>) -> Vector3<f64> {
    if placement.rotation == nalgebra::UnitQuaternion::identity() {
        return Vector3::y();
    }
    let r = placement.rotation.to_rotation_matrix();
    (frame * r * frame.inverse() * Vector3::y()).normalize()
}

/// The generated patella the manifest asks for, checked; `None` for a patella file.
fn generated_patella(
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

/// Errors when the components look as if each were still in its own implant frame: the
/// femur's bounding-box centre inside the tibia's box and the tibia's inside the femur's (both
/// around one origin; assembled, the femur's centre is above the whole insert), or a component farther from the others than [`STRAY_SHELL_GAP_RELATIVE`] of the
/// largest extent. An assembled knee, in whatever axis convention, has the femur resting on
/// the tibia and the patella on the trochlea.
fn check_assembled(
    femur: &Component,
    tibia: &Component,
    patella: Option<&Component>,
    path: &Path,
) -> Result<(), ProsthesisError> {
    let (Some(fb), Some(tb)) = (femur.mesh.aabb(), tibia.mesh.aabb()) else {
        return Ok(());
    };
    let inside =
        |p: Point3<f64>, b: &kneesim_mesh::Aabb| (0..3).all(|k| p[k] > b.min[k] && p[k] < b.max[k]);
    let err = |problem: String| ProsthesisError::Unassembled {
        path: path.to_path_buf(),
        problem,
    };
    if inside(fb.center(), &tb) && inside(tb.center(), &fb) {
        let (f, t) = (fb.center(), tb.center());
        return Err(err(format!(
            "the femoral and the tibial component overlap (bounding-box centres [{:.1}, {:.1}, {:.1}] and [{:.1}, {:.1}, {:.1}] mm, each inside the other's extent) instead of the femur resting on the tibia",
            f.x * 1e3,
            f.y * 1e3,
            f.z * 1e3,
            t.x * 1e3,
            t.y * 1e3,
            t.z * 1e3
        )));
    }
    let mut boxes = vec![("femur", fb), ("tibia", tb)];
    if let Some(pb) = patella.and_then(|p| p.mesh.aabb()) {
        boxes.push(("patella", pb));
    }
    let largest = boxes
        .iter()
        .map(|(_, b)| b.max_extent())
        .fold(0.0, f64::max);
    for (i, (name, b)) in boxes.iter().enumerate() {
        let nearest = boxes
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(_, (_, o))| box_gap(b, o))
            .fold(f64::INFINITY, f64::min);
        if nearest > STRAY_SHELL_GAP_RELATIVE * largest {
            return Err(err(format!(
                "the {name} is {:.1} mm from the other components (an assembled knee's components touch)",
                nearest * 1e3
            )));
        }
    }
    Ok(())
}

/// Gap between two bounding boxes (0 if they overlap).
fn box_gap(a: &kneesim_mesh::Aabb, b: &kneesim_mesh::Aabb) -> f64 {
    (0..3)
        .map(|k| (a.min[k] - b.max[k]).max(b.min[k] - a.max[k]).max(0.0))
        .map(|d| d * d)
        .sum::<f64>()
        .sqrt()
}

/// A vertex that lies more than [`STRAY_VERTEX_FACTOR`] times the mesh's typical extent
/// from the median vertex (per axis), shown as `(x, y, z)` in the file's unit: one such
/// vertex (a coordinate of 1e20) makes the bounding box so large that every real triangle
/// counts as zero-area. The typical extent is the 90th percentile of the vertices' distances
/// from the median.
fn stray_vertex(mesh: &SurfaceMesh) -> Option<String> {
    let n = mesh.vertices.len();
    if n < 4 {
        return None;
    }
    let median = |axis: usize| {
        let mut c: Vec<f64> = mesh.vertices.iter().map(|v| v[axis]).collect();
        c.sort_by(f64::total_cmp);
        c[n / 2]
    };
    let centre = nalgebra::Point3::new(median(0), median(1), median(2));
    let mut d: Vec<f64> = mesh.vertices.iter().map(|v| (v - centre).norm()).collect();
    d.sort_by(f64::total_cmp);
    let typical = d[(n * 9) / 10];
    let far = mesh
        .vertices
        .iter()
        .max_by(|a, b| (*a - centre).norm().total_cmp(&(*b - centre).norm()))?;
    ((far - centre).norm() > STRAY_VERTEX_FACTOR * typical && typical > 0.0).then(|| {
        let show = |c: f64| {
            if c == 0.0 || (1e-3..1e6).contains(&c.abs()) {
                format!("{c:.3}")
            } else {
                format!("{c:.3e}")
            }
        };
        format!("({}, {}, {})", show(far.x), show(far.y), show(far.z))
    })
}

/// How far (in typical extents of the mesh) a vertex must lie to count as stray.
const STRAY_VERTEX_FACTOR: f64 = 1e3;

/// A path named by the manifest must be an existing file.
fn check_named_file(
    manifest: &Path,
    key: &'static str,
    path: &Path,
) -> Result<(), ProsthesisError> {
    if path.is_dir() {
        return Err(ProsthesisError::ManifestPathIsDirectory {
            manifest: manifest.to_path_buf(),
            key,
            path: path.to_path_buf(),
        });
    }
    match std::fs::metadata(path) {
        Ok(_) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(ProsthesisError::MissingFile {
            manifest: manifest.to_path_buf(),
            key,
            path: path.to_path_buf(),
        }),
        // A symbolic-link loop or no permission: the OS's reason, not "does not exist".
        Err(source) => Err(ProsthesisError::Io {
            path: path.to_path_buf(),
            source,
        }),
    }
}

fn unreachable_err(path: &Path) -> ProsthesisError {
    ProsthesisError::Components {
        path: path.to_path_buf(),
        message: "internal: component missing".into(),
    }
}

/// Errors if the component's size is implausible in its declared unit, naming the unit it
/// looks like.
fn check_units(
    mesh: &SurfaceMesh,
    kind: ComponentKind,
    units: Units,
    path: &Path,
    manifest: &Path,
) -> Result<(), ProsthesisError> {
    let extent = mesh.aabb().map_or(0.0, |b| b.max_extent());
    let (lo, hi) = kind.plausible_extent();
    let fits = |u: Units| {
        let e = extent * u.to_metres();
        e >= lo && e <= hi
    };
    if fits(units) {
        return Ok(());
    }
    let suggested = [Units::Mm, Units::M].into_iter().find(|u| fits(*u));
    match suggested {
        Some(s) => Err(ProsthesisError::Units {
            path: path.to_path_buf(),
            manifest: manifest.to_path_buf(),
            component: kind.name(),
            extent,
            declared: units.name(),
            suggested: s.name(),
        }),
        None => Err(ProsthesisError::Implausible {
            path: path.to_path_buf(),
            problem: format!(
                "the {} is {:.4} {} across, implausible in millimetres and in metres",
                kind.name(),
                extent,
                units.name()
            ),
            fix: format!(
                "check the export scale (expected {:.0}–{:.0} mm)",
                lo * 1e3,
                hi * 1e3
            ),
        }),
    }
}

/// Femur above tibia, patella in front of the femur, condyles on both sides of the tibial
/// mid-plane; otherwise the frame (or the files) are wrong.
fn check_plausible(
    femur: &Component,
    tibia: &Component,
    patella: Option<&Component>,
    path: &Path,
    manifest: &Manifest,
) -> Result<(), ProsthesisError> {
    let centre = |c: &Component| {
        c.mesh
            .aabb()
            .map(|b| b.center())
            .unwrap_or_else(Point3::origin)
    };
    let (f, t) = (centre(femur), centre(tibia));
    let p = patella.map(centre);
    let frame = manifest.frame.describe();
    let axis_name = |v: Vector3<f64>| {
        let i = v.iamax();
        let sign = if v[i] >= 0.0 { "+" } else { "-" };
        format!("{sign}{}", ["x", "y", "z"][i])
    };
    let up = f - t;
    let fix = |what: &str, dir: Vector3<f64>| {
        format!(
            "with frame = {frame} the {what} points along {} of the project frame; set `frame` in the manifest (\"kneesim\": x medio-lateral, y superior, z anterior; \"opensim\": x anterior, y superior, z right; or an explicit rotation)",
            axis_name(dir)
        )
    };
    if up.y < 0.0 && up.y.abs() >= up.x.abs() && up.y.abs() >= up.z.abs() * 0.5 {
        // The femur below the tibia. If the patella sits at the height of the "tibia" (the
        // real femur), the two were swapped; if it sits at the "femur", the whole input is
        // upside down: a frame error, reported below.
        let fix = if manifest.components.is_some() {
            "swap the `femur` and `tibia` entries under [components] in the manifest".to_string()
        } else {
            "rename the solids so that `femur` is the upper and `tibia` the lower component"
                .to_string()
        };
        if p.is_some_and(|p| (p.y - t.y).abs() < (p.y - f.y).abs()) {
            return Err(ProsthesisError::ComponentsSwapped {
                path: path.to_path_buf(),
                first: "femur",
                second: "tibia",
                fix,
            });
        }
    }
    if !(up.y > 0.0 && up.y.abs() >= up.x.abs() && up.y.abs() >= up.z.abs() * 0.5) {
        return Err(ProsthesisError::Implausible {
            path: path.to_path_buf(),
            problem: "the femoral component is not above the tibial component".into(),
            fix: fix("direction from tibia to femur", up),
        });
    }
    if let Some(ant) = p.map(|p| p - f)
        && !(ant.z > 0.0 && ant.z.abs() >= ant.x.abs())
    {
        return Err(ProsthesisError::Implausible {
            path: path.to_path_buf(),
            problem: "the patellar component is not in front of the femoral component".into(),
            fix: fix("direction from femur to patella", ant),
        });
    }
    let fb = femur.mesh.aabb();
    if !fb.is_some_and(|b| b.min.x < t.x && b.max.x > t.x) {
        return Err(ProsthesisError::Implausible {
            path: path.to_path_buf(),
            problem: "the femoral component does not span both sides of the tibial mid-plane (no medial and lateral condyle)".into(),
            fix: "check that x is the medio-lateral axis (`frame`) and that the tibia file is the matching insert".into(),
        });
    }
    Ok(())
}
