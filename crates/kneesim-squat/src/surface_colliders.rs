//! [`SurfaceColliders`]: the rapier trimesh colliders of the articular surfaces.

use kneesim_mesh::SurfaceMesh;
use kneesim_prosthesis::ContactSurfaces;
use kneesim_prosthesis::parry_bridge::to_glam_point;
use rapier3d_f64::prelude::*;

use crate::knee_bodies::KneeBodies;
use crate::{ContactModel, SquatError};

/// Collider handles of the bodies' articular surfaces. Compartments without a collider are in
/// compliant contact.
pub(crate) struct SurfaceColliders {
    /// The femoral colliders: medial and lateral compartments (rigid contact only) and the cam.
    pub femur: Vec<ColliderHandle>,
    /// Medial tibial compartment (rigid contact).
    pub tibia_medial: Option<ColliderHandle>,
    /// Lateral tibial compartment (rigid contact).
    pub tibia_lateral: Option<ColliderHandle>,
    /// Tibial post, if any.
    pub tibia_intercondylar: Option<ColliderHandle>,
    /// Patellar dome (rigid contact).
    pub patella: Option<ColliderHandle>,
}

/// The collision groups: femur 1 meets tibia 2 and patella 3; tibia and patella never meet.
struct ColliderGroups {
    femur: InteractionGroups,
    tibia: InteractionGroups,
    patella: InteractionGroups,
}

impl ColliderGroups {
    fn new() -> Self {
        let g = |m: Group, f: Group| InteractionGroups::new(m, f, InteractionTestMode::And);
        Self {
            femur: g(Group::GROUP_1, Group::GROUP_2 | Group::GROUP_3),
            tibia: g(Group::GROUP_2, Group::GROUP_1),
            patella: g(Group::GROUP_3, Group::GROUP_1),
        }
    }
}

/// A frictionless, massless trimesh collider of `mesh` whose solver contacts the
/// [`ContactHook`](crate::ContactHook) modifies.
fn collider(
    mesh: &SurfaceMesh,
    groups: InteractionGroups,
    name: &str,
) -> Result<Collider, SquatError> {
    if mesh.is_empty() {
        return Err(SquatError::Build(format!(
            "the {name} articular surface is empty"
        )));
    }
    let vertices = mesh.vertices.iter().map(to_glam_point).collect();
    let builder = ColliderBuilder::trimesh_with_flags(
        vertices,
        mesh.triangles.clone(),
        TriMeshFlags::MERGE_DUPLICATE_VERTICES,
    )
    .map_err(|e| SquatError::Build(format!("{name} collision mesh: {e:?}")))?;
    Ok(builder
        .density(0.0)
        .friction(0.0)
        .collision_groups(groups)
        .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS)
        .build())
}

/// Inserts the collider of `mesh` on `body`; `None` for an empty mesh.
fn insert_surface(
    world: &mut PhysicsWorld,
    (mesh, name): (&SurfaceMesh, &str),
    groups: InteractionGroups,
    body: RigidBodyHandle,
) -> Result<Option<ColliderHandle>, SquatError> {
    if mesh.is_empty() {
        return Ok(None);
    }
    let c = collider(mesh, groups, name)?;
    Ok(Some(world.colliders.insert_with_parent(
        c,
        body,
        &mut world.bodies,
    )))
}

/// Inserts the collider of a surface the rigid contact model needs: an error if it is empty.
fn insert_required(
    world: &mut PhysicsWorld,
    (mesh, name): (&SurfaceMesh, &str),
    groups: InteractionGroups,
    body: RigidBodyHandle,
) -> Result<ColliderHandle, SquatError> {
    insert_surface(world, (mesh, name), groups, body)?
        .ok_or_else(|| SquatError::Build(format!("the {name} articular surface is empty")))
}

impl SurfaceColliders {
    /// Rapier's trimesh colliders: one per femoral and tibial compartment and the patellar
    /// dome for the rigid contact model; only the cam and post (if any) for the compliant
    /// one. Groups: femur 1 meets tibia 2 and patella 3; tibia and patella never meet.
    pub(crate) fn insert(
        world: &mut PhysicsWorld,
        bodies: &KneeBodies,
        surfaces: &ContactSurfaces,
        model: ContactModel,
    ) -> Result<Self, SquatError> {
        let groups = ColliderGroups::new();
        let rigid = model == ContactModel::Rapier;
        let mut femur = Vec::new();
        if rigid {
            for surface in [
                (&surfaces.femur_medial, "medial femoral"),
                (&surfaces.femur_lateral, "lateral femoral"),
            ] {
                femur.extend(insert_surface(world, surface, groups.femur, bodies.femur)?);
            }
        }
        femur.extend(insert_surface(
            world,
            (&surfaces.femur_intercondylar, "femoral cam"),
            groups.femur,
            bodies.femur,
        )?);
        let (tibia_medial, tibia_lateral, patella) = if rigid {
            let mut tibial = |surface| insert_required(world, surface, groups.tibia, bodies.tibia);
            let medial = tibial((&surfaces.tibia_medial, "medial tibial"))?;
            let lateral = tibial((&surfaces.tibia_lateral, "lateral tibial"))?;
            let patellar = (&surfaces.patella, "patellar");
            let patella = insert_required(world, patellar, groups.patella, bodies.patella)?;
            (Some(medial), Some(lateral), Some(patella))
        } else {
            (None, None, None)
        };
        let tibia_intercondylar = insert_surface(
            world,
            (&surfaces.tibia_intercondylar, "tibial post"),
            groups.tibia,
            bodies.tibia,
        )?;
        Ok(Self {
            femur,
            tibia_medial,
            tibia_lateral,
            tibia_intercondylar,
            patella,
        })
    }

    /// The tibial colliders (medial, lateral, post) that the [`ContactHook`](crate::ContactHook)
    /// makes one-sided.
    pub(crate) fn tibial_references(&self) -> Vec<ColliderHandle> {
        let mut reference: Vec<ColliderHandle> = self.tibia_medial.into_iter().collect();
        reference.extend(self.tibia_lateral);
        reference.extend(self.tibia_intercondylar);
        reference
    }
}
