//! [`ContactModel`]: which articular contact the squat uses.

use serde::{Deserialize, Serialize};

/// The articular contact between femur and tibia and between femur and patella
/// (`[squat] contact = "elastic-foundation" | "rapier"`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactModel {
    /// Compliant contact (the default): an elastic foundation per femoral surface element on
    /// the insert and the patellar button ([`kneesim_contact::ArticularContact`]), the
    /// material from the prosthesis's `[contact]` table; its forces enter rapier's bodies each
    /// step. A femoral cam and tibial post, if any, keep rapier's rigid contact.
    #[default]
    ElasticFoundation,
    /// Rapier's rigid trimesh–trimesh contact with one-sided normals and Coulomb friction
    /// ([`crate::ContactHook`]): the reference path.
    Rapier,
}

impl ContactModel {
    /// Both models, the default first.
    pub const ALL: [ContactModel; 2] = [ContactModel::ElasticFoundation, ContactModel::Rapier];

    /// The name used in settings files.
    pub fn name(self) -> &'static str {
        match self {
            ContactModel::ElasticFoundation => "elastic-foundation",
            ContactModel::Rapier => "rapier",
        }
    }
}
