//! [`ModelCheck`]: `verify`, in the spirit of MSC.ADAMS's MODEL VERIFY used by the thesis.

use nalgebra::Isometry3;
use parry3d_f64::query;
use serde::{Deserialize, Serialize};

use crate::parry_bridge::{to_pose, to_trimesh};
use crate::{
    ComponentKind, ContactSurfaces, LoadWarning, MultibodyLayout, Prosthesis, ProsthesisError,
    SeatedPose,
};

/// What `verify` found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelCheck {
    /// Number of rigid bodies.
    pub bodies: usize,
    /// Degrees of freedom removed by joints.
    pub removed_dof: i64,
    /// Remaining degrees of freedom (Gruebler count).
    pub degrees_of_freedom: i64,
    /// Bodies connected to nothing (no joint, force element or contact).
    pub unconstrained_bodies: Vec<ComponentKind>,
    /// Bodies with zero or negative mass or inertia.
    pub massless_bodies: Vec<ComponentKind>,
    /// Pairs whose surfaces intersect at the seated pose.
    pub initial_penetrations: Vec<String>,
    /// Contacts whose surfaces are farther apart than the tolerance at the seated pose.
    pub missing_contacts: Vec<(String, f64)>,
    /// What the prosthesis loaded with but is probably a mistake ([`Prosthesis::warnings`]).
    pub warnings: Vec<LoadWarning>,
}

impl ModelCheck {
    /// True when nothing is wrong.
    pub fn is_ok(&self) -> bool {
        self.unconstrained_bodies.is_empty()
            && self.massless_bodies.is_empty()
            && self.initial_penetrations.is_empty()
            && self.missing_contacts.is_empty()
            && self.warnings.is_empty()
    }

    /// Checks a layout at a seated pose; contacts farther apart than `tolerance` (m) are
    /// reported missing.
    pub fn verify(
        p: &Prosthesis,
        layout: &MultibodyLayout,
        surfaces: &ContactSurfaces,
        seated: &SeatedPose,
        tolerance: f64,
    ) -> Result<Self, ProsthesisError> {
        let removed_dof = layout.joints.iter().map(|j| j.removed_dof as i64).sum();
        Ok(Self {
            bodies: layout.bodies.len(),
            removed_dof,
            degrees_of_freedom: layout.degrees_of_freedom(),
            unconstrained_bodies: unconstrained_bodies(layout),
            massless_bodies: massless_bodies(p),
            initial_penetrations: initial_penetrations(p, seated)?,
            missing_contacts: missing_contacts(surfaces, seated, tolerance)?,
            warnings: p.warnings.clone(),
        })
    }
}

/// Bodies of the layout that no joint, force element or contact connects.
fn unconstrained_bodies(layout: &MultibodyLayout) -> Vec<ComponentKind> {
    let connected = |k: ComponentKind| {
        layout.joints.iter().any(|j| j.body == k)
            || layout
                .force_elements
                .iter()
                .any(|f| f.body1 == k || f.body2 == k)
            || layout.contacts.iter().any(|c| c.body1 == k || c.body2 == k)
    };
    layout
        .bodies
        .iter()
        .map(|b| b.0)
        .filter(|&k| !connected(k))
        .collect()
}

/// Bodies without a positive mass and inertia.
fn massless_bodies(p: &Prosthesis) -> Vec<ComponentKind> {
    let a = &p.anthropometry;
    [
        (ComponentKind::Femur, &a.femur),
        (ComponentKind::Tibia, &a.tibia),
        (ComponentKind::Patella, &a.patella),
    ]
    .into_iter()
    .filter(|(_, m)| !(m.mass > 0.0 && m.inertia.min() > 0.0))
    .map(|(k, _)| k)
    .collect()
}

/// The component pairs (femur–tibia, femur–patella) that intersect at the seated pose.
fn initial_penetrations(
    p: &Prosthesis,
    seated: &SeatedPose,
) -> Result<Vec<String>, ProsthesisError> {
    let pose_of = |k: ComponentKind| match k {
        ComponentKind::Femur => seated.femur,
        ComponentKind::Tibia => seated.tibia,
        ComponentKind::Patella => seated.patella,
    };
    let intersects = |a: ComponentKind, b: ComponentKind| -> Result<bool, ProsthesisError> {
        let ma = to_trimesh(&p.component(a).mesh)?;
        let mb = to_trimesh(&p.component(b).mesh)?;
        let (pa, pb) = (to_pose(&pose_of(a)), to_pose(&pose_of(b)));
        // GJK can report nearly parallel triangles a micrometre apart (conforming open
        // surfaces of real implants) as intersecting: an intersection counts only where
        // the contact query confirms a penetration.
        Ok(
            query::intersection_test(&pa, &ma, &pb, &mb).is_ok_and(|r| r.intersecting)
                && query::contact(&pa, &ma, &pb, &mb, 0.0)
                    .is_ok_and(|c| c.is_some_and(|c| c.dist <= 0.0)),
        )
    };
    let mut found = Vec::new();
    for (a, b) in [
        (ComponentKind::Femur, ComponentKind::Tibia),
        (ComponentKind::Femur, ComponentKind::Patella),
    ] {
        if intersects(a, b)? {
            found.push(format!("{}–{}", a.name(), b.name()));
        }
    }
    Ok(found)
}

/// The articular contacts (medial, lateral, patellofemoral) whose surfaces are farther apart
/// than `tolerance` (m) at the seated pose, with their gaps.
fn missing_contacts(
    surfaces: &ContactSurfaces,
    seated: &SeatedPose,
    tolerance: f64,
) -> Result<Vec<(String, f64)>, ProsthesisError> {
    let gap = |m1: &kneesim_mesh::SurfaceMesh,
               p1: &Isometry3<f64>,
               m2: &kneesim_mesh::SurfaceMesh,
               p2: &Isometry3<f64>| {
        let (a, b) = (to_trimesh(m1)?, to_trimesh(m2)?);
        Ok::<f64, ProsthesisError>(
            query::distance(&to_pose(p1), &a, &to_pose(p2), &b)
                .map_or(f64::INFINITY, |d| d.distance),
        )
    };
    let mut missing = Vec::new();
    for (name, m1, m2, p2) in [
        (
            "femur–tibia medial",
            &surfaces.femur_medial,
            &surfaces.tibia_medial,
            seated.tibia,
        ),
        (
            "femur–tibia lateral",
            &surfaces.femur_lateral,
            &surfaces.tibia_lateral,
            seated.tibia,
        ),
        (
            "femur–patella",
            &surfaces.femur_all(),
            &surfaces.patella,
            seated.patella,
        ),
    ] {
        let d = gap(m1, &seated.femur, m2, &p2)?;
        if !(d <= tolerance) {
            missing.push((name.to_string(), d));
        }
    }
    Ok(missing)
}

impl std::fmt::Display for ModelCheck {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "{} bodies × 6 − {} constrained = {} degrees of freedom",
            self.bodies, self.removed_dof, self.degrees_of_freedom
        )?;
        for b in &self.unconstrained_bodies {
            writeln!(f, "  unconstrained body: {}", b.name())?;
        }
        for b in &self.massless_bodies {
            writeln!(f, "  massless body: {}", b.name())?;
        }
        for p in &self.initial_penetrations {
            writeln!(f, "  initial penetration: {p}")?;
        }
        for (c, d) in &self.missing_contacts {
            writeln!(f, "  missing contact: {c} ({:.3} mm apart)", d * 1e3)?;
        }
        for w in &self.warnings {
            writeln!(f, "  warning: {w}")?;
        }
        if self.is_ok() {
            writeln!(f, "  no problems found")?;
        }
        Ok(())
    }
}
