//! [`LigamentImport`]: an OpenSim model's `Blankevoort1991Ligament`s as the manifest's
//! `[ligaments]` table, with every bundle that cannot be represented and why
//! ([`SkippedBundle`]).

use std::collections::{HashMap, HashSet};

use kneesim_ligament::{
    BundleEntry, DEFAULT_DAMPING_COEFFICIENT, DEFAULT_TRANSITION_STRAIN, KneeBody, LigamentsTable,
    PointEntry, WrapEntry, WrapQuadrant, WrapShapeName,
};
use kneesim_prosthesis::xyz_body_fixed;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::knee_manifest::xyz_angles;
use crate::poser::Poser;
use crate::{ImportedMesh, Joint, OsimError, OsimLigament, OsimWrapObject};

/// A `Blankevoort1991Ligament` the import left out, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct SkippedBundle {
    /// The bundle's name in the model.
    pub name: String,
    /// Why kneesim cannot hold it (one line).
    pub reason: String,
}

/// The ligaments of an OpenSim model as kneesim reads them.
///
/// Every `Blankevoort1991Ligament` becomes a `[[ligaments.bundle]]` or a [`SkippedBundle`]:
/// - **Points:** each `PathPoint`'s `socket_parent_frame` (a body or a chain of
///   `PhysicalOffsetFrame`s) must be fixed to the femur, tibia or patella body the import found
///   (the one carrying the contact mesh) — directly, or through joints without coordinates
///   (`WeldJoint`s, such as OpenSim-JAM's `femur_r`–`femur_distal_r`), never through ground.
///   The point is written in that body's mesh (STL) coordinates, the ones its
///   `[placement.…]` applies to: `p_stl = X_B,mesh⁻¹ · X_B,F · p_F` through the body's frames
///   when `F` is on the mesh's body `B`, else `X_G,mesh⁻¹ · X_G,F · p_F` with both ground poses
///   at the default coordinates (the two bodies are fixed together, so the result does not
///   depend on the pose).
/// - **Wraps:** `PathWrap`s over a `WrapCylinder` or `WrapEllipsoid` on such a body, over the
///   whole path (`range` absent, `-1 -1`, or covering every point), become
///   `[[ligaments.wrap]]` entries in the same mesh coordinates (`translation`,
///   `xyz_body_rotation`, `radius` or `dimensions` as `radii`, `quadrant`); inactive wrap
///   objects are left out, as OpenSim ignores them.
/// - **Parameters:** `linear_stiffness`, `slack_length` (m), `transition_strain` and
///   `damping_coefficient` (OpenSim's defaults 0.06 and 0.003 where absent).
/// - **Group:** [`bundle_group`] of the name.
/// - **Not represented** (listed with the reason): `appliesForce` false, fewer than two
///   points, a `ConditionalPathPoint` / `MovingPathPoint` (or any other point type), a point or
///   wrap object on another body (pelvis, a fibula on its own joint …, or a patella when the
///   model has no patellar mesh and kneesim generates the button), a wrap object of another
///   type (`WrapTorus`, `WrapSphere` …) or missing, a partial `range`, a missing or invalid
///   parameter, a repeated name.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LigamentImport {
    /// The manifest's `[ligaments]` (metres, the bodies' mesh coordinates).
    pub table: LigamentsTable,
    /// The bundles left out, in file order.
    pub skipped: Vec<SkippedBundle>,
}

/// One of the knee's bodies as the import found it.
pub(crate) struct KneeBodyFrame {
    /// Which body.
    pub(crate) knee_body: KneeBody,
    /// Absolute path of the OpenSim body carrying the contact mesh.
    pub(crate) body: String,
    /// Ground ← mesh (STL) coordinates at the default pose.
    pub(crate) placement: Isometry3<f64>,
    /// Body ← mesh (STL) coordinates.
    pub(crate) in_body: Isometry3<f64>,
    /// The bodies fixed to it (itself included), by absolute path.
    attached: HashSet<String>,
}

impl KneeBodyFrame {
    /// The knee body `knee_body` that carries `mesh`.
    pub(crate) fn new(knee_body: KneeBody, mesh: &ImportedMesh) -> Self {
        Self {
            knee_body,
            attached: HashSet::from([mesh.body_path.clone()]),
            body: mesh.body_path.clone(),
            placement: mesh.placement,
            in_body: mesh.in_body,
        }
    }
}

/// The structure a bundle belongs to, from its name: the name up to and including its last
/// capital letter — the structure's abbreviation with any lower-case prefix, without the
/// fibre label and number (`PCLal1` → `PCL`, `MCLd2` → `MCL`, `pCAPl3` → `pCAP`,
/// `mPFL1` → `mPFL`, `PT1` → `PT`, `ITB` → `ITB`, OpenSim-JAM's naming). A name without
/// capitals loses its trailing digits and separators (`fibre_12` → `fibre`); one with nothing
/// left keeps its name.
pub fn bundle_group(name: &str) -> String {
    let group = match name.rfind(|c: char| c.is_uppercase()) {
        Some(i) => {
            let end = i + name[i..].chars().next().map_or(1, char::len_utf8);
            &name[..end]
        }
        None => name.trim_end_matches(|c: char| c.is_ascii_digit() || "_-. ".contains(c)),
    };
    if group.is_empty() { name } else { group }.to_string()
}

/// Whether a joint fixes its child to its parent: no coordinate moves it.
fn is_rigid(joint: &Joint) -> bool {
    joint.coordinates.is_empty()
        && joint
            .transform
            .rotations
            .iter()
            .chain(&joint.transform.translations)
            .all(|a| a.coordinate.is_none())
}

/// The message of a model error without the file name (the notes name the file once).
fn message(e: OsimError) -> String {
    e.detail()
}

/// The last segment of a component path.
fn leaf(path: &str) -> &str {
    path.rsplit('/').next().unwrap_or(path)
}

impl LigamentImport {
    /// Reads every ligament of `poser`'s model onto the knee's `bodies` (see the type's
    /// documentation). A bundle that cannot be represented is skipped with its reason; the
    /// import itself does not fail.
    pub(crate) fn new(poser: &Poser, mut bodies: Vec<KneeBodyFrame>) -> Self {
        // The bodies fixed to each knee body: a breadth-first walk over the rigid links
        // (linear in their number, whatever their order in the file).
        let mut links: HashMap<String, Vec<String>> = HashMap::new();
        for (p, c) in Self::rigid_links(poser) {
            links.entry(p.clone()).or_default().push(c.clone());
            links.entry(c).or_default().push(p);
        }
        for b in &mut bodies {
            let mut queue: Vec<String> = b.attached.iter().cloned().collect();
            while let Some(body) = queue.pop() {
                for next in links.get(&body).into_iter().flatten() {
                    if b.attached.insert(next.clone()) {
                        queue.push(next.clone());
                    }
                }
            }
        }
        let reader = Reader { poser, bodies };
        let mut out = Self::default();
        let mut names: HashSet<&str> = HashSet::new();
        for lig in &poser.model.ligaments {
            let result = if names.contains(lig.name.as_str()) {
                Err("a bundle of that name is already imported: names must be unique".into())
            } else {
                reader.bundle(lig, &out.table.wrap)
            };
            match result {
                Ok((bundle, wraps)) => {
                    names.insert(&lig.name);
                    out.table.bundle.push(bundle);
                    out.table.wrap.extend(wraps);
                }
                Err(reason) => out.skipped.push(SkippedBundle {
                    name: lig.name.clone(),
                    reason,
                }),
            }
        }
        out
    }

    /// Pairs of bodies (absolute paths) that a joint without coordinates fixes together,
    /// ground excluded.
    fn rigid_links(poser: &Poser) -> Vec<(String, String)> {
        poser
            .model
            .joints
            .iter()
            .filter(|j| is_rigid(j))
            .filter_map(|j| {
                let p = poser.on_body(&j.parent_frame).ok()?.0;
                let c = poser.on_body(&j.child_frame).ok()?.0;
                (p != "/ground" && c != "/ground").then_some((p, c))
            })
            .collect()
    }

    /// The number of imported bundles per group, in order of first appearance.
    pub fn group_counts(&self) -> Vec<(String, usize)> {
        let mut out: Vec<(String, usize)> = Vec::new();
        for b in &self.table.bundle {
            match out.iter_mut().find(|(g, _)| *g == b.group) {
                Some((_, n)) => *n += 1,
                None => out.push((b.group.clone(), 1)),
            }
        }
        out
    }
}

/// Reads one ligament at a time onto the knee's bodies.
struct Reader<'a, 'm> {
    poser: &'a Poser<'m>,
    bodies: Vec<KneeBodyFrame>,
}

impl Reader<'_, '_> {
    /// The knee body `frame` is fixed to, and `local` (m, in `frame`) in its mesh
    /// coordinates; or why there is none.
    fn locate(
        &self,
        frame: &str,
        local: Isometry3<f64>,
    ) -> Result<(KneeBody, Isometry3<f64>), String> {
        let (body, in_body) = self.poser.on_body(frame).map_err(message)?;
        let Some(knee) = self.bodies.iter().find(|b| b.attached.contains(&body)) else {
            return Err(self.not_on_the_knee(&body));
        };
        if body == knee.body {
            // On the mesh's own body: through the body's frames, free of the pose.
            return Ok((knee.knee_body, knee.in_body.inverse() * in_body * local));
        }
        let ground = self.poser.pose(frame).map_err(message)? * local;
        Ok((knee.knee_body, knee.placement.inverse() * ground))
    }

    /// Why a point or wrap on `body` cannot be held.
    fn not_on_the_knee(&self, body: &str) -> String {
        let name = leaf(body);
        let has = |k: KneeBody| self.bodies.iter().any(|b| b.knee_body == k);
        if name.to_ascii_lowercase().contains("patella") && !has(KneeBody::Patella) {
            return format!(
                "it is fixed to `{name}`, but the model has no patellar contact mesh: kneesim generates the patellar button, which has no frame for the point"
            );
        }
        let found: Vec<String> = self
            .bodies
            .iter()
            .map(|b| format!("{} `{}`", b.knee_body.name(), leaf(&b.body)))
            .collect();
        format!(
            "it is fixed to `{name}`, which is none of the knee's bodies ({}) nor fixed to one by a joint without coordinates",
            found.join(", ")
        )
    }

    /// The manifest entry of one ligament and the wrap entries it adds to `known`; or why it
    /// cannot be represented.
    fn bundle(
        &self,
        lig: &OsimLigament,
        known: &[WrapEntry],
    ) -> Result<(BundleEntry, Vec<WrapEntry>), String> {
        if !lig.applies_force {
            return Err("appliesForce is false: the model switches it off".into());
        }
        if lig.points.len() < 2 {
            return Err(format!(
                "its path has {} point(s): a bundle needs two or more",
                lig.points.len()
            ));
        }
        let (linear_stiffness_n, slack_length, transition_strain, damping_coefficient_ns) =
            Self::parameters(lig)?;
        let mut points = Vec::with_capacity(lig.points.len());
        for p in &lig.points {
            if p.kind != "PathPoint" {
                return Err(format!(
                    "point `{}` is a {}, which moves with the coordinates: kneesim holds fixed PathPoints only",
                    p.name, p.kind
                ));
            }
            let local =
                Isometry3::from_parts(p.location_m.coords.into(), UnitQuaternion::identity());
            let (body, at) = self
                .locate(&p.frame, local)
                .map_err(|why| format!("point `{}`: {why}", p.name))?;
            let at = at.translation.vector;
            points.push(PointEntry {
                body,
                at: [at.x, at.y, at.z],
            });
        }
        let (wrap, new_wraps) = self.wraps(lig, known)?;
        Ok((
            BundleEntry {
                name: lig.name.clone(),
                group: bundle_group(&lig.name),
                points,
                wrap,
                linear_stiffness_n,
                slack_length: Some(slack_length),
                reference_strain: None,
                transition_strain,
                damping_coefficient_ns,
            },
            new_wraps,
        ))
    }

    /// Stiffness (N), slack length (m), transition strain and damping (N·s), checked.
    fn parameters(lig: &OsimLigament) -> Result<(f64, f64, f64, f64), String> {
        let need = |v: Option<f64>, tag: &str| v.ok_or_else(|| format!("it has no <{tag}>"));
        let k = need(lig.linear_stiffness_n, "linear_stiffness")?;
        let l0 = need(lig.slack_length_m, "slack_length")?;
        let et = lig.transition_strain.unwrap_or(DEFAULT_TRANSITION_STRAIN);
        let c = lig
            .damping_coefficient_ns
            .unwrap_or(DEFAULT_DAMPING_COEFFICIENT);
        for (value, ok, what) in [
            (k, k >= 0.0, "linear_stiffness must be ≥ 0"),
            (l0, l0 > 0.0, "slack_length must be > 0"),
            (et, et > 0.0, "transition_strain must be > 0"),
            (c, c >= 0.0, "damping_coefficient must be ≥ 0"),
        ] {
            if !(value.is_finite() && ok) {
                return Err(format!("{what} (it is {value})"));
            }
        }
        Ok((k, l0, et, c))
    }

    /// The names of the wraps of `lig`'s path and the entries not yet in `known`.
    fn wraps(
        &self,
        lig: &OsimLigament,
        known: &[WrapEntry],
    ) -> Result<(Vec<String>, Vec<WrapEntry>), String> {
        let (mut names, mut new) = (Vec::new(), Vec::<WrapEntry>::new());
        let n = lig.points.len() as i64;
        for pw in &lig.wraps {
            let name = &pw.wrap_object;
            let object = self
                .poser
                .model
                .wrap_objects
                .iter()
                .find(|w| &w.name == name)
                .ok_or_else(|| {
                    format!("it wraps over `{name}`, which no frame's WrapObjectSet defines")
                })?;
            if !object.active {
                continue;
            }
            if let Some([a, b]) = pw.range {
                let whole = (a == -1 || a <= 1) && (b == -1 || b >= n);
                if !whole {
                    return Err(format!(
                        "its wrap over `{name}` has range {a} {b} on a path of {n} points: kneesim wraps whole paths only"
                    ));
                }
            }
            if !known.iter().chain(&new).any(|w| &w.name == name) {
                new.push(self.wrap_entry(object)?);
            }
            names.push(name.clone());
        }
        Ok((names, new))
    }

    /// The manifest entry of a wrap object; or why it cannot be represented.
    fn wrap_entry(&self, w: &OsimWrapObject) -> Result<WrapEntry, String> {
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let (shape, radius, radii) = match w.kind.as_str() {
            "WrapCylinder" => match w.radius_m {
                Some(r) if positive(r) => (WrapShapeName::Cylinder, Some(r), None),
                r => {
                    return Err(format!(
                        "wrap cylinder `{}` has radius {r:?}: give one > 0",
                        w.name
                    ));
                }
            },
            "WrapEllipsoid" => match w.dimensions_m {
                Some(d) if d.iter().all(|&r| positive(r)) => {
                    (WrapShapeName::Ellipsoid, None, Some(d))
                }
                d => {
                    return Err(format!(
                        "wrap ellipsoid `{}` has dimensions {d:?}: give three semi-axes > 0",
                        w.name
                    ));
                }
            },
            other => {
                return Err(format!(
                    "it wraps over `{}`, a {other}: kneesim wraps over WrapCylinder and WrapEllipsoid only",
                    w.name
                ));
            }
        };
        let quadrant = WrapQuadrant::parse(&w.quadrant).ok_or_else(|| {
            format!(
                "wrap object `{}` has quadrant `{}`: give all, +x, -x, +y, -y, +z or -z",
                w.name, w.quadrant
            )
        })?;
        let own = Isometry3::from_parts(
            Translation3::from(Vector3::from(w.translation_m)),
            UnitQuaternion::from_rotation_matrix(&xyz_body_fixed(w.xyz_body_rotation_rad)),
        );
        let (body, in_mesh) = self
            .locate(&w.frame, own)
            .map_err(|why| format!("wrap object `{}`: {why}", w.name))?;
        let t = in_mesh.translation.vector;
        let angles = xyz_angles(&in_mesh.rotation.to_rotation_matrix().into_inner());
        Ok(WrapEntry {
            name: w.name.clone(),
            body,
            shape,
            radius,
            radii,
            translation: [t.x, t.y, t.z],
            // `+ 0.0` writes −0.0 as 0.0.
            xyz_body_rotation: angles.map(|a| a + 0.0),
            quadrant,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_follow_opensim_jam_names() {
        for (name, group) in [
            ("PCLal1", "PCL"),
            ("PCLpm5", "PCL"),
            ("MCLd2", "MCL"),
            ("MCLs6", "MCL"),
            ("ACLam3", "ACL"),
            ("LCL4", "LCL"),
            ("pCAPl3", "pCAP"),
            ("pCAP8", "pCAP"),
            ("mPFL1", "mPFL"),
            ("lPFL8", "lPFL"),
            ("PFL2", "PFL"),
            ("PT1", "PT"),
            ("ITB", "ITB"),
            ("ITB1", "ITB"),
            ("fibre_12", "fibre"),
            ("12", "12"),
        ] {
            assert_eq!(bundle_group(name), group, "{name}");
        }
    }
}
