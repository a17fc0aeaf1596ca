//! How [`KneeImport`] reads the model's ground axis convention: superior from the meshes'
//! centres, medio-lateral from the knee's flexion axis, anterior from the patella or the
//! flexion's sense, and the manifest's `frame` from the three.

use kneesim_prosthesis::{Frame, NamedFrame};
use nalgebra::Vector3;

use crate::knee_import::ImportedMesh;
use crate::poser::Poser;
use crate::{Joint, KneeImport, OsimError};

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

impl KneeImport {
    /// The ground's axes as a kneesim frame (see the type's documentation).
    ///
    /// Stages: superior from the meshes' centres, [`Self::medio_lateral`] from the knee's
    /// flexion axis, [`Self::anterior`] from the patella or the flexion's sense, and
    /// [`Self::frame_of_axes`] for the manifest's `frame`.
    pub(crate) fn frame(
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
    pub(crate) fn medio_lateral<'j>(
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
    pub(crate) fn anterior_to_patella(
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
    pub(crate) fn anterior(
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
    pub(crate) fn frame_of_axes(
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
    pub(crate) fn knee_joint<'m>(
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
}
