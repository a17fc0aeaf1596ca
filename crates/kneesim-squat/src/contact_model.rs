//! [`ContactModel`]: which articular contact the squat uses.

use serde::{Deserialize, Serialize};

/// The articular contact between femur and tibia and between femur and patella
/// (`[squat] contact = "elastic-foundation" | "rapier"`; default: `"elastic-foundation"`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactModel {
    /// Compliant contact, the default: an elastic foundation per femoral surface element on
    /// the insert and the patellar button ([`kneesim_contact::ArticularContact`]), the
    /// material from the prosthesis's `[contact]` table; its load enters rapier's bodies each
    /// step as an implicit spring–damper ([`crate::ContactJoint`]). A femoral cam and tibial
    /// post, if any, keep rapier's rigid contact. It gives a centre of pressure, contact areas
    /// and pressure maps, and on the default stand-in costs about 0.1 ms per step (102–132 µs
    /// in `cargo run --release --example squat`) against 5.1 ms with rapier's contact
    /// (`BENCHMARKS.md`, "Contact models", sessions 7 and 8).
    #[default]
    ElasticFoundation,
    /// Rapier's rigid trimesh–trimesh contact with one-sided normals and Coulomb friction
    /// ([`crate::ContactHook`]): the reference path (`[squat] contact = "rapier"`).
    Rapier,
}
