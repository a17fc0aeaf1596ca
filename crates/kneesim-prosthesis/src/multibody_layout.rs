//! [`MultibodyLayout`]: the bodies, joints, force elements and contacts of the squat model,
//! independent of any physics engine.

use serde::{Deserialize, Serialize};

use crate::{Anthropometry, ComponentKind};

/// A kinematic joint to ground and how many degrees of freedom it removes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointSpec {
    /// Name for reports.
    pub name: String,
    /// The body it constrains (to ground).
    pub body: ComponentKind,
    /// Degrees of freedom removed.
    pub removed_dof: u32,
}

/// A force element between two bodies (springs, tendons, ligaments); removes no DoF.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForceElementSpec {
    /// Name for reports.
    pub name: String,
    /// First body.
    pub body1: ComponentKind,
    /// Second body.
    pub body2: ComponentKind,
}

/// A contact ("higher pair") between two bodies; removes no DoF in the count.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactSpec {
    /// Name for reports.
    pub name: String,
    /// First body.
    pub body1: ComponentKind,
    /// Second body.
    pub body2: ComponentKind,
}

/// The thesis's multibody model (`docs/model.md` §1): three rigid bodies; an ankle spherical joint
/// (tibia to ground) and a hip point held on a vertical line (femur to ground); the quadriceps
/// spring and the patellar tendon; femur–tibia contact per compartment and femur–patella
/// contact. Gruebler count: 6 × 3 − (3 + 2) = 13 degrees of freedom.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MultibodyLayout {
    /// Bodies with their masses (kg).
    pub bodies: Vec<(ComponentKind, f64)>,
    /// Joints to ground.
    pub joints: Vec<JointSpec>,
    /// Force elements.
    pub force_elements: Vec<ForceElementSpec>,
    /// Contacts.
    pub contacts: Vec<ContactSpec>,
}

impl MultibodyLayout {
    /// The thesis model for the given segment properties; `ligaments` adds the collateral
    /// ligaments (thesis 4.2.2.1); `intercondylar` adds the cam–post contact.
    pub fn thesis(a: &Anthropometry, ligaments: bool, intercondylar: bool) -> Self {
        use ComponentKind::*;
        let f = |name: &str, body1, body2| ForceElementSpec {
            name: name.into(),
            body1,
            body2,
        };
        let c = |name: &str, body1, body2| ContactSpec {
            name: name.into(),
            body1,
            body2,
        };
        let mut force_elements = vec![
            f("quadriceps", Patella, Femur),
            f("patellar tendon", Patella, Tibia),
        ];
        if ligaments {
            force_elements.push(f("medial collateral ligament", Femur, Tibia));
            force_elements.push(f("lateral collateral ligament", Femur, Tibia));
        }
        let mut contacts = vec![
            c("femur–tibia medial", Femur, Tibia),
            c("femur–tibia lateral", Femur, Tibia),
            c("femur–patella", Femur, Patella),
        ];
        if intercondylar {
            contacts.push(c("cam–post", Femur, Tibia));
        }
        Self {
            bodies: vec![
                (Femur, a.femur.mass),
                (Tibia, a.tibia.mass),
                (Patella, a.patella.mass),
            ],
            joints: vec![
                JointSpec {
                    name: "ankle spherical joint".into(),
                    body: Tibia,
                    removed_dof: 3,
                },
                JointSpec {
                    name: "hip point on vertical line".into(),
                    body: Femur,
                    removed_dof: 2,
                },
            ],
            force_elements,
            contacts,
        }
    }

    /// Degrees of freedom by the Gruebler count: 6 per body minus those the joints remove.
    pub fn degrees_of_freedom(&self) -> i64 {
        6 * self.bodies.len() as i64
            - self
                .joints
                .iter()
                .map(|j| j.removed_dof as i64)
                .sum::<i64>()
    }
}
