//! [`ContactLoad`]: what one evaluation of an [`ArticularContact`](crate::ArticularContact)
//! gives — the load on the rigid body, its linearisation and its record.

use kneesim_trajectory::ContactSet;
use nalgebra::{Point3, Vector3};

use crate::CentreOfPressureMotion;

/// The contact's load on the rigid body, its linearisation, and its record.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContactLoad {
    /// Force on the rigid body, elastic pressure plus friction (N, world); the compliant body
    /// carries its opposite.
    pub force_n: Vector3<f64>,
    /// Moment of that force about the world origin (N·m).
    pub moment_nm: Vector3<f64>,
    /// The resultant of the elastic pressure alone (N, world).
    pub pressure_force_n: Vector3<f64>,
    /// The friction force at the centre of pressure (N, world).
    pub friction_n: Vector3<f64>,
    /// Centre of pressure (m, world).
    pub centre_of_pressure: Point3<f64>,
    /// Normal stiffness `Σ (dp/dδ)·A` of the loaded elements (N/m): the force's growth per
    /// metre of approach along the normal.
    pub normal_stiffness_n_per_m: f64,
    /// The loaded elements' material stiffness for small translations and rotations of the
    /// rigid body (world). Its translation block's normal part is
    /// [`normal_stiffness_n_per_m`](Self::normal_stiffness_n_per_m) for a flat patch; on a
    /// conforming one its tangential part is what centres the rigid body in the dish.
    pub stiffness: crate::ContactStiffness,
    /// The same sums weighted by each element's pressure force `pᵢ·Aᵢ` instead of its
    /// stiffness (N, N·m, N·m²; world): per-element Hunt–Crossley damping `pᵢ·(1 + β·δ̇ᵢ)`
    /// resists a relative velocity `[v; ω]` of the rigid body with `β` times this tensor's
    /// `K(o)·[v; ω]`. Its normal part is the pressure resultant's magnitude for a flat patch.
    pub pressure_tensor: crate::ContactStiffness,
    /// The record: one point at the centre of pressure carrying the whole load, and the patch.
    pub contact: ContactSet,
    /// The sums that carry the centre of pressure to a nearby pose of the rigid body
    /// ([`ArticularContact::carried_point`](crate::ArticularContact::carried_point)).
    pub centre_of_pressure_motion: CentreOfPressureMotion,
}
