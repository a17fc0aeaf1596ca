//! [`KneeImport`]: a knee found in an OpenSim model — femur, tibia and patella contact meshes
//! placed at the default pose, the side, the ground's axis convention, the insert's
//! material and the ligament bundles — and the kneesim manifest it writes.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use kneesim_mesh::read_stl_file;
use kneesim_prosthesis::{
    ComponentFiles, ContactMaterial, Frame, GeneratedPatella, Manifest, NamedFrame, PatellaSource,
    Placement, Placements, Side, Units,
};
use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

use kneesim_ligament::KneeBody;

use crate::ligament_import::KneeBodyFrame;
use crate::{ContactMesh, FrameKind, Joint, LigamentImport, OsimError, OsimModel};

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
///   ([`GeneratedPatella::default`]).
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

/// How the first line of a manifest written by [`KneeImport::write_manifest`] starts: an
/// existing file at the manifest's path is replaced only if it starts so.
pub const MANIFEST_HEADER: &str = "# Written by import_osim from ";

/// `text` with its control characters escaped (`\n` as the two characters `\` `n`): safe
/// on one line of a TOML comment, where a newline from a model's names would start live TOML.
pub(crate) fn comment_safe(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// `text` as a TOML basic string on one line: `"` and `\` escaped, and every control
/// character (`\n`, `\r`, `\t`, DEL …) written as an escape.
fn basic_string(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", u32::from(c))),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// `toml_text` (as the `toml` serialiser wrote it) with every string value rewritten as a
/// one-line basic string ([`basic_string`]). The serialiser writes a string holding a newline
/// (a model's name with `&#10;`) as a multi-line string, whose lines would read like TOML
/// keys and tables to a person or a line-based tool; the strings' spans come from parsing
/// the text back, so nothing else changes.
fn one_line_strings(toml_text: &str) -> String {
    fn walk(v: &toml::Spanned<toml::de::DeValue>, out: &mut Vec<(std::ops::Range<usize>, String)>) {
        match v.get_ref() {
            toml::de::DeValue::String(s) => out.push((v.span(), basic_string(s))),
            toml::de::DeValue::Array(a) => a.iter().for_each(|x| walk(x, out)),
            toml::de::DeValue::Table(t) => t.values().for_each(|x| walk(x, out)),
            _ => {}
        }
    }
    let Ok(doc) = toml::de::DeTable::parse(toml_text) else {
        return toml_text.to_string();
    };
    let mut strings = Vec::new();
    doc.get_ref().values().for_each(|v| walk(v, &mut strings));
    strings.sort_by_key(|(span, _)| span.start);
    let mut out = String::with_capacity(toml_text.len());
    let mut at = 0;
    for (span, string) in strings {
        if span.start < at || span.end > toml_text.len() {
            return toml_text.to_string();
        }
        out.push_str(&toml_text[at..span.start]);
        out.push_str(&string);
        at = span.end;
    }
    out.push_str(&toml_text[at..]);
    out
}

/// Whether two paths are one file: the same device and inode (links and hard links
/// included) on Unix, the same canonical path elsewhere.
fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return x.dev() == y.dev() && x.ino() == y.ino();
        }
    }
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

/// The signed coordinate axis nearest `v`.
fn snap(v: Vector3<f64>) -> Vector3<f64> {
    let i = v.iamax();
    let mut out = Vector3::zeros();
    out[i] = v[i].signum();
    out
}

fn axis_name(v: &Vector3<f64>) -> String {
    let i = v.iamax();
    format!(
        "{}{}",
        if v[i] > 0.0 { "+" } else { "-" },
        ["x", "y", "z"][i]
    )
}

/// Euler angles `[a, b, c]` (rad) with `R = Rx(a)·Ry(b)·Rz(c)`.
pub(crate) fn xyz_angles(m: &Matrix3<f64>) -> [f64; 3] {
    let b = m[(0, 2)].clamp(-1.0, 1.0).asin();
    if m[(0, 2)].abs() < 1.0 - 1e-12 {
        [
            (-m[(1, 2)]).atan2(m[(2, 2)]),
            b,
            (-m[(0, 1)]).atan2(m[(0, 0)]),
        ]
    } else {
        [m[(2, 1)].atan2(m[(1, 1)]), b, 0.0]
    }
}

/// `placement` as a manifest `[placement.…]` with body-fixed XYZ angles.
pub(crate) fn placement_of(iso: &Isometry3<f64>) -> Placement {
    let m = iso.rotation.to_rotation_matrix().into_inner();
    let t = iso.translation.vector;
    let angles = xyz_angles(&m);
    Placement {
        translation: [t.x, t.y, t.z],
        matrix: None,
        xyz_body_rotation: Some(angles.map(|a| if a == 0.0 { 0.0 } else { a })),
    }
}

/// `to` relative to the directory `from` (both made absolute first).
fn relative(from: &Path, to: &Path) -> PathBuf {
    let abs = |p: &Path| {
        std::fs::canonicalize(p).unwrap_or_else(|_| {
            std::env::current_dir()
                .map(|d| d.join(p))
                .unwrap_or_else(|_| p.to_path_buf())
        })
    };
    let (from, to) = (abs(from), abs(to));
    let f: Vec<_> = from.components().collect();
    let t: Vec<_> = to.components().collect();
    let common = f.iter().zip(&t).take_while(|(a, b)| a == b).count();
    if common == 0 {
        return to;
    }
    let mut out = PathBuf::new();
    for _ in common..f.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c.as_os_str());
    }
    out
}

/// Longest chain of `PhysicalOffsetFrame`s between a frame and its body, and of joints
/// between a body and ground, that the import follows: 64. OpenSim models use one or two
/// offset frames per socket and a dozen joints from ground to a foot.
pub const MAX_OFFSET_CHAIN: usize = 64;

/// Farthest a contact mesh may be placed from the model's ground origin (m): 100. Models
/// stand at their ground's origin (a knee is about 0.5 m from it); a knee farther away is a
/// model in the wrong unit or a corrupt coordinate, and the manifest would fail at the squat.
pub const MAX_PLACEMENT_M: f64 = 100.0;

/// Poses frames of a model at its coordinates' default values.
pub(crate) struct Poser<'a> {
    pub(crate) model: &'a OsimModel,
    pub(crate) defaults: HashMap<String, f64>,
    /// For each body, the first joint (index, file order) whose child frame is on it.
    child_joint: HashMap<String, usize>,
    /// The error of the first joint whose child frame leads to no body, reported for a body
    /// that no joint reaches.
    child_error: Option<String>,
}

impl<'a> Poser<'a> {
    /// The poser of `model`: its coordinates' defaults and, once, the joint of each body
    /// (so a walk up the joint tree costs one look-up per joint, not a scan of every joint).
    pub(crate) fn new(model: &'a OsimModel) -> Self {
        let defaults = model
            .joints
            .iter()
            .flat_map(|j| j.coordinates.iter().cloned())
            .collect();
        let mut poser = Self {
            model,
            defaults,
            child_joint: HashMap::new(),
            child_error: None,
        };
        for (i, j) in model.joints.iter().enumerate() {
            match poser.on_body(&j.child_frame) {
                Ok((body, _)) => {
                    poser.child_joint.entry(body).or_insert(i);
                }
                Err(e) => {
                    poser.child_error.get_or_insert(e.detail());
                }
            }
        }
        poser
    }
}

impl Poser<'_> {
    pub(crate) fn err(&self, message: String) -> OsimError {
        OsimError::Model {
            path: self.model.path.clone(),
            message,
        }
    }

    /// The body (or ground) a frame is fixed to, and the frame's pose in it, through any
    /// chain of offset frames: a frame met twice is [`OsimError::FrameCycle`], a chain longer
    /// than [`MAX_OFFSET_CHAIN`] without a cycle [`OsimError::FrameChainTooDeep`] (the walk
    /// goes on past the limit only to tell the two apart; each frame is visited once).
    pub(crate) fn on_body(&self, frame: &str) -> Result<(String, Isometry3<f64>), OsimError> {
        let mut chain: Vec<&str> = Vec::new();
        let mut index: HashMap<&str, usize> = HashMap::new();
        let mut pose = Isometry3::identity();
        let mut current = frame;
        loop {
            match self.model.frames.get(current) {
                Some(FrameKind::Ground | FrameKind::Body) => {
                    if chain.len() > MAX_OFFSET_CHAIN {
                        return Err(OsimError::FrameChainTooDeep {
                            path: self.model.path.clone(),
                            frame: frame.to_string(),
                            body: current.to_string(),
                            depth: chain.len(),
                            limit: MAX_OFFSET_CHAIN,
                        });
                    }
                    return Ok((current.to_string(), pose));
                }
                Some(FrameKind::Offset { parent, offset }) => {
                    if let Some(&i) = index.get(current) {
                        let mut frames: Vec<String> =
                            chain[i..].iter().map(|c| c.to_string()).collect();
                        frames.push(current.to_string());
                        return Err(OsimError::FrameCycle {
                            path: self.model.path.clone(),
                            frames,
                        });
                    }
                    index.insert(current, chain.len());
                    chain.push(current);
                    pose = offset * pose;
                    current = parent;
                }
                None => {
                    return Err(self.err(format!(
                        "the frame `{current}` a socket names is not in the model (no ground, body or PhysicalOffsetFrame at that path)"
                    )));
                }
            }
        }
    }

    /// Ground pose of a frame at the default coordinates: up the joint tree from the frame's
    /// body to ground, through at most [`MAX_OFFSET_CHAIN`] joints.
    pub(crate) fn pose(&self, frame: &str) -> Result<Isometry3<f64>, OsimError> {
        let mut bodies: Vec<String> = Vec::new();
        let mut pose = Isometry3::identity();
        let mut current = frame.to_string();
        loop {
            let (body, in_body) = self.on_body(&current)?;
            pose = in_body * pose;
            if body == "/ground" {
                return Ok(pose);
            }
            if let Some(i) = bodies.iter().position(|b| *b == body) {
                let mut cycle = bodies[i..].to_vec();
                cycle.push(body);
                return Err(OsimError::JointTree {
                    path: self.model.path.clone(),
                    message: format!(
                        "the joints form a loop: each of the bodies {} is the child of a joint whose parent is on the next, so `{frame}` never reaches /ground: make one of those joints' parent a body on the way to /ground",
                        cycle.join(" → ")
                    ),
                });
            }
            bodies.push(body.clone());
            if bodies.len() > MAX_OFFSET_CHAIN {
                return Err(OsimError::JointTree {
                    path: self.model.path.clone(),
                    message: format!(
                        "`{frame}` is more than {MAX_OFFSET_CHAIN} joints from /ground (the import's limit; a leg has a dozen), or on a loop of joints longer than that (from `{}`): shorten the chain of joints",
                        bodies[0]
                    ),
                });
            }
            let joint = self.joint_of(&body)?;
            let (_, child_in_body) = self.on_body(&joint.child_frame)?;
            pose = joint.transform.pose(&self.defaults) * child_in_body.inverse() * pose;
            current = joint.parent_frame.clone();
        }
    }

    /// The joint whose child frame is on `body` (the first in file order).
    fn joint_of(&self, body: &str) -> Result<&Joint, OsimError> {
        if let Some(&i) = self.child_joint.get(body) {
            return Ok(&self.model.joints[i]);
        }
        Err(self.err(match &self.child_error {
            Some(e) => format!(
                "no joint has `{body}` as its child, so its pose is unknown; a joint's child frame leads to no body: {e}"
            ),
            None => format!(
                "no joint has `{body}` as its child, so its pose is unknown: connect it to the model"
            ),
        }))
    }
}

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

    /// The ground's axes as a kneesim frame (see the type's documentation).
    ///
    /// Stages: superior from the meshes' centres, [`Self::medio_lateral`] from the knee's
    /// flexion axis, [`Self::anterior`] from the patella or the flexion's sense, and
    /// [`Self::frame_of_axes`] for the manifest's `frame`.
    fn frame(
        poser: &Poser,
        femur: &ImportedMesh,
        tibia: &ImportedMesh,
        patella: Option<&ImportedMesh>,
        notes: &mut Vec<String>,
    ) -> Result<Frame, OsimError> {
        let superior = snap(femur.centre - tibia.centre);
        notes.push(format!(
            "superior = ground {} (from the tibial to the femoral mesh)",
            axis_name(&superior)
        ));
        let (knee, tibia_is_child) = Self::knee_joint(poser, &femur.body, &tibia.body)?;
        let (flexion, medio_lateral) = Self::medio_lateral(poser, knee, &superior)?;
        let anterior = match patella {
            Some(p) => Self::anterior_to_patella(&superior, &medio_lateral, femur, p, notes),
            None => Self::anterior(
                &superior,
                &medio_lateral,
                knee,
                flexion,
                tibia_is_child,
                notes,
            ),
        };
        Ok(Self::frame_of_axes(&superior, &anterior, notes))
    }

    /// The knee's flexion coordinate (named `…flex…`, else the first rotation's) and the
    /// ground axis nearest its rotation axis (unit, ground), which must not be `superior`.
    fn medio_lateral<'j>(
        poser: &Poser,
        knee: &'j Joint,
        superior: &Vector3<f64>,
    ) -> Result<(&'j str, Vector3<f64>), OsimError> {
        let flexion = knee
            .coordinates
            .iter()
            .map(|c| c.0.as_str())
            .find(|c| c.to_ascii_lowercase().contains("flex"))
            .or_else(|| {
                knee.transform
                    .rotations
                    .first()
                    .and_then(|a| a.coordinate.as_deref())
            })
            .ok_or_else(|| poser.err(format!("joint `{}` has no flexion coordinate", knee.name)))?;
        let axis_p = knee
            .transform
            .rotation_axis_of(flexion, &poser.defaults)
            .ok_or_else(|| {
                poser.err(format!(
                    "joint `{}`: coordinate `{flexion}` drives no rotation",
                    knee.name
                ))
            })?;
        let parent = poser.pose(&knee.parent_frame)?;
        let flexion_g = parent.rotation * axis_p;
        let medio_lateral = snap(flexion_g);
        if medio_lateral.dot(superior) != 0.0 {
            return Err(poser.err(format!(
                "the knee's flexion axis ({}) is along the superior axis ({}): check the model's knee joint",
                axis_name(&medio_lateral),
                axis_name(superior)
            )));
        }
        Ok((flexion, medio_lateral))
    }

    /// Anterior (unit, ground): `superior × medio_lateral`, turned towards the patellar mesh.
    fn anterior_to_patella(
        superior: &Vector3<f64>,
        medio_lateral: &Vector3<f64>,
        femur: &ImportedMesh,
        patella: &ImportedMesh,
        notes: &mut Vec<String>,
    ) -> Vector3<f64> {
        let mut anterior = superior.cross(medio_lateral);
        if (patella.centre - femur.centre).dot(&anterior) < 0.0 {
            anterior = -anterior;
        }
        notes.push(format!(
            "anterior = ground {} (towards the patella)",
            axis_name(&anterior)
        ));
        anterior
    }

    /// Anterior (unit, ground) without a patella: `superior × medio_lateral`, turned so that
    /// increasing knee flexion moves the child segment's far end posteriorly.
    fn anterior(
        superior: &Vector3<f64>,
        medio_lateral: &Vector3<f64>,
        knee: &Joint,
        flexion: &str,
        tibia_is_child: bool,
        notes: &mut Vec<String>,
    ) -> Vector3<f64> {
        let mut anterior = superior.cross(medio_lateral);
        // Rotating the child by +θ about f moves its far end (−superior for the
        // tibia, +superior for the femur) by θ f × end, posteriorly.
        let end = if tibia_is_child { -superior } else { *superior };
        if medio_lateral.cross(&end).dot(&anterior) > 0.0 {
            anterior = -anterior;
        }
        notes.push(format!(
            "anterior = ground {} (knee flexion `{flexion}` of joint `{}` moves the {} posteriorly)",
            axis_name(&anterior),
            knee.name,
            if tibia_is_child { "tibia's distal end" } else { "femur's proximal end" }
        ));
        anterior
    }

    /// The manifest `frame` whose rows are the ground's project x, `superior` and `anterior`
    /// (unit ground axes): `opensim` when that is OpenSim's convention, else the rotation.
    fn frame_of_axes(
        superior: &Vector3<f64>,
        anterior: &Vector3<f64>,
        notes: &mut Vec<String>,
    ) -> Frame {
        let x = superior.cross(anterior);
        let rows = [x, *superior, *anterior];
        // `+ 0.0` turns the −0.0 of the cross products into 0.0.
        let rotation = rows.map(|r| [r.x + 0.0, r.y + 0.0, r.z + 0.0]);
        let opensim = [[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]];
        if rotation == opensim {
            notes.push(
                "the ground follows OpenSim's convention (x anterior, y superior, z right)".into(),
            );
            Frame::Named(NamedFrame::Opensim)
        } else {
            notes.push(format!(
                "the ground does not follow OpenSim's convention: project x (subject's left), y (superior), z (anterior) are ground {}, {}, {}",
                axis_name(&x),
                axis_name(superior),
                axis_name(anterior)
            ));
            Frame::Rotation { rotation }
        }
    }

    /// The joint between the femur and the tibia, and whether the tibia is its child.
    fn knee_joint<'m>(
        poser: &Poser<'m>,
        femur: &str,
        tibia: &str,
    ) -> Result<(&'m Joint, bool), OsimError> {
        let name = |frame: &str| -> Result<String, OsimError> {
            Ok(poser
                .on_body(frame)?
                .0
                .rsplit('/')
                .next()
                .unwrap_or_default()
                .to_string())
        };
        for j in &poser.model.joints {
            let (p, c) = (name(&j.parent_frame)?, name(&j.child_frame)?);
            if p == femur && c == tibia {
                return Ok((j, true));
            }
            if p == tibia && c == femur {
                return Ok((j, false));
            }
        }
        Err(poser.err(format!(
            "no joint connects `{femur}` and `{tibia}` directly: the knee's flexion axis cannot be found"
        )))
    }

    /// The kneesim manifest for this knee, with paths relative to `manifest_dir`.
    pub fn manifest(&self, manifest_dir: &Path) -> Manifest {
        let placed = |m: &ImportedMesh| Some(placement_of(&m.placement));
        Manifest {
            name: Some(self.model.clone()),
            description: Some(format!(
                "imported from {} by import_osim",
                self.source
                    .file_name()
                    .map(|f| f.to_string_lossy().into_owned())
                    .unwrap_or_default()
            )),
            units: Units::M,
            frame: self.frame,
            side: self.side,
            components: Some(ComponentFiles {
                femur: relative(manifest_dir, &self.femur.file),
                tibia: relative(manifest_dir, &self.tibia.file),
                patella: match &self.patella {
                    Some(p) => PatellaSource::File(relative(manifest_dir, &p.file)),
                    None => PatellaSource::Generated(GeneratedPatella::default()),
                },
            }),
            placement: Placements {
                femur: placed(&self.femur),
                tibia: placed(&self.tibia),
                patella: self.patella.as_ref().and_then(placed),
            },
            contact: self.contact,
            ligaments: self.ligaments.table.clone(),
            ..Manifest::default()
        }
    }

    /// The manifest's text: a header saying where it came from and what was inferred, then
    /// the TOML.
    pub fn manifest_text(&self, manifest_dir: &Path) -> String {
        let mut s = comment_safe(&format!(
            "{MANIFEST_HEADER}{} (model `{}`).",
            self.source.display(),
            self.model
        )) + "\n";
        for n in &self.notes {
            s += &format!("# {}\n", comment_safe(n));
        }
        // Inline arrays (`translation = [0.0, 0.008, -0.02]`) read better than the pretty
        // printer's one number per line; serialising plain data cannot fail. Every string
        // (names and paths from the model) one basic string on one line.
        s + &one_line_strings(&toml::to_string(&self.manifest(manifest_dir)).unwrap_or_default())
    }

    /// Writes the manifest to `path` atomically ([`kneesim_io::write_atomically`]): an error
    /// leaves no partial file. An existing `path` is replaced only if it is an earlier
    /// import's manifest (its first line starts with [`MANIFEST_HEADER`]): never an input of
    /// this import (the model, a mesh) nor a hand-written manifest.
    ///
    /// # Errors
    /// [`OsimError::Output`] naming the file if it exists and is not an earlier import's
    /// manifest; [`OsimError::Io`] naming the file if it cannot be written.
    pub fn write_manifest(&self, path: &Path) -> Result<(), OsimError> {
        self.check_manifest_destination(path)?;
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        kneesim_io::write_atomically(path, self.manifest_text(dir).as_bytes()).map_err(|e| {
            OsimError::Io {
                path: e.path,
                action: "cannot write",
                source: e.source,
            }
        })
    }
}

impl KneeImport {
    /// The input files of the import: the model and the meshes it names that were found.
    fn input_files(&self) -> Vec<(&'static str, &Path)> {
        let mut inputs = vec![("the OpenSim model", self.source.as_path())];
        for (what, mesh) in [
            ("the femoral mesh", Some(&self.femur)),
            ("the tibial mesh", Some(&self.tibia)),
            ("the patellar mesh", self.patella.as_ref()),
        ] {
            if let Some(m) = mesh.filter(|m| m.file_found) {
                inputs.push((what, m.file.as_path()));
            }
        }
        inputs
    }

    /// Refuses a manifest path that exists and is not an earlier import's manifest.
    fn check_manifest_destination(&self, path: &Path) -> Result<(), OsimError> {
        let refuse = |message: String| OsimError::Output {
            path: path.to_path_buf(),
            message,
        };
        let Ok(meta) = std::fs::metadata(path) else {
            // Absent (or a dangling link, which the write replaces): nothing to lose.
            return Ok(());
        };
        if let Some((what, _)) = self
            .input_files()
            .into_iter()
            .find(|(_, f)| same_file(path, f))
        {
            return Err(refuse(format!(
                "is {what} of this import, which the manifest would replace; give the manifest another name with --out, e.g. --out prosthesis.toml"
            )));
        }
        if !meta.is_file() {
            return Err(refuse(
                "exists and is not a regular file; give the manifest another name with --out"
                    .into(),
            ));
        }
        if !Self::is_earlier_manifest(path) {
            return Err(refuse(format!(
                "exists and was not written by import_osim (its first line does not start with `{}`), so it would be lost; give the manifest another name with --out, or delete the file if it may go",
                MANIFEST_HEADER.trim_end()
            )));
        }
        Ok(())
    }

    /// Whether the regular file `path` starts with an import's header line.
    fn is_earlier_manifest(path: &Path) -> bool {
        use std::io::Read;
        let mut head = Vec::new();
        std::fs::File::open(path)
            .and_then(|f| f.take(MANIFEST_HEADER.len() as u64).read_to_end(&mut head))
            .is_ok_and(|_| head == MANIFEST_HEADER.as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use kneesim_prosthesis::xyz_body_fixed;

    #[test]
    fn euler_angles_round_trip() {
        for a in [[0.1, -0.4, 0.7], [0.0, 0.0, 0.0], [-2.0, 1.2, 3.0]] {
            let m = xyz_body_fixed(a).into_inner();
            let b = xyz_angles(&m);
            assert!(
                (xyz_body_fixed(b).into_inner() - m).norm() < 1e-12,
                "{a:?} → {b:?}"
            );
        }
    }

    #[test]
    fn relative_paths() {
        let d = std::env::temp_dir();
        assert_eq!(
            relative(&d.join("a"), &d.join("a/b/c.stl")),
            PathBuf::from("b/c.stl")
        );
        assert_eq!(
            relative(&d.join("a/x"), &d.join("a/b/c.stl")),
            PathBuf::from("../b/c.stl")
        );
    }
}
