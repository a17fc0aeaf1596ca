//! What the benches share: the contact models to compare, the tessellations of the femoral
//! component, and the loaded, seated knee they all start from.
//!
//! Every bench includes this module with `mod support;`; `examples/peer_scene.rs` includes it by
//! path so that the MuJoCo peer is built from exactly the scene the benches step.
#![allow(dead_code)] // each bench uses its own part of it

use std::path::Path;

use anyhow::Context;
use kneesim::design::{ProsthesisDesign, Resolution};
use kneesim::prosthesis::{ContactSurfaces, CropSettings, Prosthesis, SeatedPose, SeatingSettings};
use kneesim::squat::{
    AdamsStep, ContactModel, DescentController, SquatSettings, SquatSimulation, SquatWorld,
};

/// What the contact benches time: wall-clock time (criterion's default), or with
/// `KNEESIM_BENCH_CLOCK=cpu` the CPU time of the benchmarking thread, which on a shared,
/// oversubscribed machine leaves out the time other processes held the core (it still includes
/// their cache and memory-bandwidth interference).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Clock {
    /// Wall-clock time (`std::time::Instant`).
    Wall,
    /// This thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`).
    ThreadCpu,
}

impl Clock {
    /// The clock chosen by `KNEESIM_BENCH_CLOCK` (`wall`, the default, or `cpu`).
    pub fn from_env() -> Self {
        match std::env::var("KNEESIM_BENCH_CLOCK").as_deref() {
            Ok("cpu") => Clock::ThreadCpu,
            _ => Clock::Wall,
        }
    }

    /// Time since an arbitrary fixed origin of this clock.
    pub fn now(self) -> std::time::Duration {
        match self {
            Clock::Wall => {
                static ORIGIN: std::sync::OnceLock<std::time::Instant> = std::sync::OnceLock::new();
                ORIGIN.get_or_init(std::time::Instant::now).elapsed()
            }
            Clock::ThreadCpu => {
                let mut ts = libc::timespec {
                    tv_sec: 0,
                    tv_nsec: 0,
                };
                // SAFETY: `ts` is a valid, writable timespec; CLOCK_THREAD_CPUTIME_ID exists on
                // every Linux, and a failure leaves `ts` at zero.
                unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
                std::time::Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32)
            }
        }
    }

    /// The name used in the bench group ids ("" for wall time, "cpu/" for CPU time).
    pub fn id_prefix(self) -> &'static str {
        match self {
            Clock::Wall => "",
            Clock::ThreadCpu => "cpu/",
        }
    }
}

/// The contact models every contact bench runs, by the name used in the bench ids and in
/// BENCHMARKS.md. Adding a model is one line here.
pub fn contact_models() -> Vec<(&'static str, SquatSettings)> {
    vec![
        (
            "rapier",
            SquatSettings {
                contact: ContactModel::Rapier,
                ..SquatSettings::default()
            },
        ),
        (
            "elastic-foundation",
            SquatSettings {
                contact: ContactModel::ElasticFoundation,
                ..SquatSettings::default()
            },
        ),
    ]
}

/// The settings of a contact model of [`contact_models`] by its name.
pub fn contact_model(name: &str) -> anyhow::Result<SquatSettings> {
    contact_models()
        .into_iter()
        .find(|(n, _)| *n == name)
        .map(|(_, s)| s)
        .with_context(|| {
            format!("unknown contact model {name:?}: use rapier or elastic-foundation")
        })
}

/// Knee flexions (°) at which the contact benches step the loaded knee.
pub const FLEXIONS_DEG: [f64; 3] = [20.0, 60.0, 100.0];

/// Tessellations of the default stand-in, by the bench id, and the triangulation edge length
/// (m) that gives a femoral component of about that many triangles (measured: 4,892, 19,734,
/// 79,516 and 319,730; the tibial insert and patellar button have about 0.35 and 0.33 times the
/// femoral count each).
pub const TESSELLATIONS: [(&str, f64); 4] = [
    ("5k", 2.2e-3),
    ("20k", 1.06e-3),
    ("80k", 0.515e-3),
    ("320k", 0.255e-3),
];

/// Edge length (m) at which the knee is seated and loaded once per flexion: the 5k
/// tessellation. The finer tessellations of the same geometry start from these poses (seating
/// and loading the 20k one already takes minutes, the 320k one far longer). Their facets lie
/// up to the chord sag of the coarse one, e²/8R ≈ 34 µm on the 18 mm radius, further out, which
/// the settling steps of [`LoadedKnee::world`] push out at the solver's corrective velocity.
pub const SEATING_EDGE_M: f64 = 2.2e-3;

/// Simulated steps of the load ramp that brings the seated knee to full body weight before the
/// loaded pose is taken.
const RAMP_STEPS: usize = 200;

/// Steps at full load after the ramp.
const HOLD_STEPS: usize = 40;

/// A prosthesis generated from the default design at a given edge length, loaded through the
/// same files and loader as a user's STL, with its cropped contact surfaces.
pub struct BenchProsthesis {
    /// The loaded prosthesis (metres, project frame).
    pub prosthesis: Prosthesis,
    /// Its articular contact surfaces.
    pub surfaces: ContactSurfaces,
    /// Triangles of the generated femoral component.
    pub femur_triangles: usize,
    /// Triangles of the generated tibial and patellar components.
    pub other_triangles: usize,
}

impl BenchProsthesis {
    /// Generates the default stand-in at `edge_m` into `dir` and loads it.
    pub fn generate(edge_m: f64, dir: &Path) -> anyhow::Result<Self> {
        let design = ProsthesisDesign::multi_radius_primary();
        let g = design
            .generate(Resolution::Edge(edge_m))
            .with_context(|| format!("generating {} at {edge_m} m", design.name))?;
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        g.write(dir)?;
        let count =
            |v: &[kneesim::mesh::SurfaceMesh]| v.iter().map(|m| m.triangle_count()).sum::<usize>();
        let femur_triangles = count(&g.femur);
        let other_triangles = count(&g.tibia) + count(&g.patella);
        let path = dir.join(format!("{}.stl", g.name));
        let prosthesis =
            Prosthesis::load(&path).with_context(|| format!("loading {}", path.display()))?;
        let surfaces = ContactSurfaces::new(&prosthesis, &CropSettings::default());
        Ok(Self {
            prosthesis,
            surfaces,
            femur_triangles,
            other_triangles,
        })
    }
}

/// The knee seated at a flexion and brought to full body weight: the body poses and the
/// quadriceps rest length that holds them.
#[derive(Debug, Clone)]
pub struct LoadedKnee {
    /// Poses after the load ramp (the seating's other fields as seated).
    pub pose: SeatedPose,
    /// Quadriceps rest length (m) that held the loaded pose at the end of the ramp.
    pub quadriceps_rest_m: f64,
    /// Hip load (N): the body weight.
    pub load_n: f64,
    /// Flexion (°) as seated and after the ramp.
    pub flexion_deg: [f64; 2],
    /// Tibiofemoral contact force (N, magnitude of the medial + lateral + cam–post total) at
    /// the end of the ramp.
    pub tibiofemoral_force_n: f64,
}

impl LoadedKnee {
    /// Seats `p` at `flexion_deg`, estimates the quadriceps tension that holds the load by
    /// virtual work (`F = W·Δh_hip/Δl_quadriceps` between the seated poses at the flexion and
    /// 2° more, as the squat does), ramps the load on over [`RAMP_STEPS`] steps (ADAMS STEP)
    /// while the squat's flexion controller (`DescentController`) holds the seated flexion, holds it [`HOLD_STEPS`]
    /// steps more, and keeps the resulting poses and quadriceps rest length.
    pub fn new(
        p: &BenchProsthesis,
        settings: &SquatSettings,
        flexion_deg: f64,
    ) -> anyhow::Result<Self> {
        let (pr, surfaces) = (&p.prosthesis, &p.surfaces);
        let seating = SeatingSettings {
            flexion_deg,
            ..SeatingSettings::default()
        };
        let seated = SeatedPose::seat(pr, surfaces, &seating)
            .with_context(|| format!("seating {} at {flexion_deg}°", pr.name))?;
        let w = pr.anthropometry.body_weight;
        let preload = SquatSimulation::virtual_work_tension(pr, surfaces, &seating, &seated, w)
            .with_context(|| format!("quadriceps preload of {} at {flexion_deg}°", pr.name))?;
        let k = settings.quadriceps_stiffness_n_per_mm * 1e3;
        let l0 = pr
            .landmarks
            .quadriceps_path(&seated.femur, &seated.patella)
            .length_m;
        let mut world = SquatWorld::new(pr, surfaces, &seated, settings, l0)?;
        let ramp = AdamsStep::new(0.0, 0.0, RAMP_STEPS as f64, w);
        // The squat's controller, which holds the seated flexion until the descent would start
        // (after the squat's load ramp and settling, longer than this ramp and hold).
        let mut controller = DescentController::new(settings, seated.flexion, preload);
        let dt = world.dt();
        let mut rest = l0;
        for i in 1..=RAMP_STEPS + HOLD_STEPS {
            let load = ramp.value(i as f64);
            let correction = controller.step(
                i as f64 * dt,
                dt,
                world.flexion(),
                world.flexion_rate(),
                world.quadriceps().force_n,
            );
            rest = l0 - preload * (load / w) / k + correction;
            world.set_quadriceps_rest_length(rest);
            world.step(load);
        }
        let mut pose = seated;
        pose.femur = world.body_state(world.femur).pose;
        pose.tibia = world.body_state(world.tibia).pose;
        pose.patella = world.body_state(world.patella).pose;
        pose.flexion = world.flexion();
        let c = world.contacts();
        anyhow::ensure!(
            !c.medial.points.is_empty()
                && !c.lateral.points.is_empty()
                && !c.patellofemoral.points.is_empty(),
            "the loaded knee at {flexion_deg}° lost a contact during the ramp"
        );
        Ok(Self {
            pose,
            quadriceps_rest_m: rest,
            load_n: w,
            flexion_deg: [flexion_deg, world.flexion().to_degrees()],
            tibiofemoral_force_n: (c.medial.total_force()
                + c.lateral.total_force()
                + c.cam_post.total_force())
            .norm(),
        })
    }

    /// A fresh world of `p` at the loaded pose (bodies at rest), stepped `settle` steps at full
    /// load so that the contacts carry it.
    pub fn world(
        &self,
        p: &BenchProsthesis,
        settings: &SquatSettings,
        settle: usize,
    ) -> anyhow::Result<SquatWorld> {
        let mut world = SquatWorld::new(
            &p.prosthesis,
            &p.surfaces,
            &self.pose,
            settings,
            self.quadriceps_rest_m,
        )?;
        for _ in 0..settle {
            world.step(self.load_n);
        }
        Ok(world)
    }
}
