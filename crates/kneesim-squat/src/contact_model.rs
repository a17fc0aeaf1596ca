//! [`ContactModel`]: which articular contact the squat uses.

use serde::{Deserialize, Serialize};

/// The articular contact between femur and tibia and between femur and patella
/// (`[squat] contact = "elastic-foundation" | "rapier"`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactModel {
    /// Compliant contact: an elastic foundation per femoral surface element on
    /// the insert and the patellar button ([`kneesim_contact::ArticularContact`]), the
    /// material from the prosthesis's `[contact]` table; its forces enter rapier's bodies each
    /// step. A femoral cam and tibial post, if any, keep rapier's rigid contact. Not yet the
    /// default: on the default stand-in it carries the knee to about 87° with the right
    /// forces, then the femur climbs the posterior rim of the dish (see
    /// `docs/notes/compliant-contact.md`).
    ElasticFoundation,
    /// Rapier's rigid trimesh–trimesh contact with one-sided normals and Coulomb friction
    /// ([`crate::ContactHook`]): the default and the reference path.
    #[default]
    Rapier,
}
