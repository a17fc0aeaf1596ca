//! [`LigamentForces`]: the ligaments of the squat and how their tensions enter the rapier
//! bodies.

use kneesim_ligament::{
    Blankevoort1991Ligament, BodyMotion, KneeBody, KneeKinematics, LigamentBundle, LigamentSet,
    PathPoint, WrapHints,
};
use kneesim_prosthesis::parry_bridge::{to_glam_point, to_glam_vector};
use kneesim_prosthesis::{Prosthesis, SeatedPose};
use kneesim_trajectory::ForceElementState;
use nalgebra::{Point3, Vector3};
use rapier3d_f64::prelude::*;

use crate::body_reading::body_state;
use crate::{LigamentChoice, SquatSettings};

/// The squat's ligament bundles ([`LigamentChoice`]), applied as explicit forces at their
/// path points every step, with their states and net forces of the last step.
#[derive(Debug, Clone, Default)]
pub(crate) struct LigamentForces {
    choice: LigamentChoice,
    set: LigamentSet,
    /// Per bundle, the last [`apply`](Self::apply)'s state: `from` its first path point and
    /// `to` its last (world), its path length, lengthening speed, slack length and tension.
    states: Vec<ForceElementState>,
    /// Net ligament force on femur, tibia and patella of the last step (N, world).
    net_force_n: [Vector3<f64>; 3],
    /// Each bundle's paths over ellipsoids at the last step, where the next step's geodesics
    /// start.
    wrap_hints: WrapHints,
}

/// The group of an imported model's patellar-tendon bundles (`PT1`…, OpenSim-JAM's naming),
/// which `ligaments = "full"` leaves out: the squat's patellar tendon is the thesis's
/// inextensible rope (its length sets the patella's height, thesis 3.5), and bundles beside it
/// would carry the same load twice.
pub const PATELLAR_TENDON_GROUP: &str = "PT";

/// The seated pose as ligament kinematics (at rest).
fn seated_kinematics(seated: &SeatedPose) -> KneeKinematics {
    KneeKinematics::at_rest(seated.femur, seated.tibia, seated.patella)
}

impl LigamentForces {
    /// The ligaments `settings.ligaments` chooses for `p` at the `seated` pose:
    /// - `none`: no ligament;
    /// - `collaterals`: MCL then LCL, straight from the epicondyle to the tibial insertion,
    ///   stiffness `mcl_stiffness_n_per_mm` / `lcl_stiffness_n_per_mm` (N/mm beyond the toe),
    ///   damping `tendon_damping_ns_per_mm`, slack at the seated length;
    /// - `full`: the prosthesis's `[ligaments]` bundles, reference strains taken at the
    ///   seated pose, except those of group [`PATELLAR_TENDON_GROUP`]: the patellar tendon
    ///   stays the thesis's inextensible rope, which such bundles would double.
    pub(crate) fn new(p: &Prosthesis, seated: &SeatedPose, settings: &SquatSettings) -> Self {
        let set = match settings.ligaments {
            LigamentChoice::None => LigamentSet::default(),
            LigamentChoice::Collaterals => collaterals(p, seated, settings),
            LigamentChoice::Full => {
                let mut model = p.ligaments.clone();
                model
                    .bundles
                    .retain(|b| b.bundle.group != PATELLAR_TENDON_GROUP);
                model.at_reference(&seated_kinematics(seated))
            }
        };
        Self {
            choice: settings.ligaments,
            set,
            ..Self::default()
        }
    }

    /// The bundles modelled.
    pub(crate) fn set(&self) -> &LigamentSet {
        &self.set
    }

    /// Which ligaments these are.
    pub(crate) fn choice(&self) -> LigamentChoice {
        self.choice
    }

    /// Applies every bundle's tension (OpenSim's `Blankevoort1991Ligament`) at its path points
    /// to `bodies` (femur, tibia, patella) at the current state, and keeps the states.
    pub(crate) fn apply(&mut self, world: &mut PhysicsWorld, bodies: [RigidBodyHandle; 3]) {
        self.states.clear();
        self.net_force_n = [Vector3::zeros(); 3];
        if self.set.is_empty() {
            return;
        }
        let motion = |h: RigidBodyHandle| {
            let s = body_state(world, h);
            let origin = s.pose.translation.vector;
            BodyMotion {
                pose: s.pose,
                linear_velocity_m_s: s.linvel + s.angvel.cross(&(origin - s.com.coords)),
                angular_velocity_rad_s: s.angvel,
            }
        };
        let knee = KneeKinematics {
            bodies: bodies.map(motion),
        };
        let state = self.set.evaluate_from(&knee, &mut self.wrap_hints);
        for load in &state.loads {
            self.net_force_n[load.body.index()] += load.force_n;
            if let Some(b) = world.bodies.get_mut(bodies[load.body.index()]) {
                b.add_force_at_point(
                    to_glam_vector(&load.force_n),
                    to_glam_point(&load.point_m),
                    true,
                );
            }
        }
        for (bundle, s) in self.set.bundles.iter().zip(&state.bundles) {
            let ends = (bundle.path.first(), bundle.path.last());
            let (Some(first), Some(last)) = ends else {
                continue;
            };
            self.states.push(ForceElementState {
                from: first.world(&knee),
                to: last.world(&knee),
                length_m: s.length_m,
                rate_m_s: s.lengthening_speed_m_s,
                rest_length_m: bundle.law.slack_length_m,
                force_n: s.tension.total_n,
            });
        }
    }

    /// The bundles' states of the last step, in the set's order (empty without ligaments).
    pub(crate) fn states(&self) -> &[ForceElementState] {
        &self.states
    }

    /// Net ligament force on `body` in the last step (N, world).
    pub(crate) fn net_force_n(&self, body: KneeBody) -> Vector3<f64> {
        self.net_force_n[body.index()]
    }
}

/// The thesis's two collaterals as bundles, slack at the seated pose.
fn collaterals(p: &Prosthesis, seated: &SeatedPose, settings: &SquatSettings) -> LigamentSet {
    let c = settings.tendon_damping_ns_per_mm * 1e3;
    let (femur, tibia) = (&p.landmarks.femur, &p.landmarks.tibia);
    let bundle = |name: &str, (f, t): (Point3<f64>, Point3<f64>), k_n_per_mm: f64| {
        let length = ((seated.femur * f) - (seated.tibia * t)).norm();
        LigamentBundle {
            name: name.into(),
            group: name.into(),
            path: vec![
                PathPoint::new(KneeBody::Femur, f),
                PathPoint::new(KneeBody::Tibia, t),
            ],
            wraps: Vec::new(),
            law: Blankevoort1991Ligament::from_stiffness(k_n_per_mm * 1e3, length, c),
        }
    };
    LigamentSet {
        bundles: vec![
            bundle(
                "MCL",
                (femur.medial_epicondyle, tibia.mcl_insertion),
                settings.mcl_stiffness_n_per_mm,
            ),
            bundle(
                "LCL",
                (femur.lateral_epicondyle, tibia.lcl_insertion),
                settings.lcl_stiffness_n_per_mm,
            ),
        ],
        wrap_surfaces: Vec::new(),
    }
}
