//! [`SquatSimulation`]: seats a prosthesis, drives it through the squat and records the
//! trajectory, checking its health every step.

use std::time::Instant;

use kneesim_ligament::KneeBody;
use kneesim_prosthesis::{ContactSurfaces, CropSettings, Prosthesis, SeatedPose, SeatingSettings};
use kneesim_trajectory::{
    BodyMasses, ForceRow, LigamentBundleInfo, Sample, TRAJECTORY_FORMAT, Trajectory,
};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::{
    AdamsStep, DescentController, Drive, HealthMonitor, LigamentChoice, SquatError, SquatSettings,
    SquatWorld,
};

/// Progress report, passed to the caller's callback about every 0.05 s of simulated time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Simulated time (s).
    pub time: f64,
    /// Knee flexion (°).
    pub flexion_deg: f64,
    /// Target flexion of the drive (°).
    pub target_flexion_deg: f64,
    /// Steps taken.
    pub steps: usize,
    /// Steps per wall-clock second so far.
    pub steps_per_second: f64,
}

/// One-screen summary of a run, with what the settings imply for its validity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Steps simulated.
    pub steps: usize,
    /// Samples recorded.
    pub samples: usize,
    /// Wall-clock time of the simulation loop (s), seating excluded.
    pub wall_time_s: f64,
    /// Wall-clock time of seating (s).
    pub seating_time_s: f64,
    /// Simulated time (s).
    pub simulated_time_s: f64,
    /// Flexion at the start and at the end (°).
    pub flexion_range_deg: [f64; 2],
    /// Fraction of recorded descent samples whose flexion increased over the previous one.
    pub monotonic_fraction: f64,
    /// Largest kinetic energy over the work done by the load, during the descent (quasi-static
    /// when ≪ 1).
    pub kinetic_to_work: f64,
    /// Largest femur–tibia or femur–patella penetration (m).
    pub max_penetration_m: f64,
    /// Peak total tibiofemoral force over body weight, and its flexion (°).
    pub peak_tibiofemoral_bw: [f64; 2],
    /// Peak quadriceps force over body weight, and its flexion (°).
    pub peak_quadriceps_bw: [f64; 2],
    /// Peak patellofemoral force over body weight, and its flexion (°).
    pub peak_patellofemoral_bw: [f64; 2],
    /// Initial quadriceps tension from the virtual-work estimate (N).
    pub initial_quadriceps_tension_n: f64,
    /// Collider triangle count.
    pub triangles: usize,
    /// Whether the drive reached its final flexion.
    pub reached_final_flexion: bool,
}

/// The result of a squat: the trajectory and its summary.
#[derive(Debug, Clone, PartialEq)]
pub struct SquatRun {
    /// The recorded trajectory.
    pub trajectory: Trajectory,
    /// The summary.
    pub summary: RunSummary,
}

/// Runs the squat of docs/model.md §1 on a prosthesis.
pub struct SquatSimulation;

impl SquatSimulation {
    /// Estimates the quadriceps tension that holds the seated knee under the load `w` by
    /// virtual work: `F = w · Δh_hip / Δl_quadriceps` between the seated poses at the initial
    /// flexion and 2° more (friction neglected). `seated` is the pose at `seating`; N.
    ///
    /// # Errors
    /// Seating at the larger flexion fails, or the quadriceps does not lengthen (or the hip
    /// not sink) as the knee flexes.
    pub fn virtual_work_tension(
        p: &Prosthesis,
        surfaces: &ContactSurfaces,
        seating: &SeatingSettings,
        seated: &SeatedPose,
        w: f64,
    ) -> Result<f64, SquatError> {
        let lm = &p.landmarks;
        let next = SeatedPose::seat(
            p,
            surfaces,
            &SeatingSettings {
                flexion_deg: seating.flexion_deg + 2.0,
                ..*seating
            },
        )?;
        let hip = |s: &SeatedPose| (s.femur * lm.femur.hip).y;
        let quad = |s: &SeatedPose| lm.quadriceps_path(&s.femur, &s.patella).length_m;
        let dh = hip(seated) - hip(&next);
        let dl = quad(&next) - quad(seated);
        if !(dl > 1e-6 && dh > 0.0) {
            return Err(SquatError::Build(format!(
                "the quadriceps does not lengthen as the knee flexes (Δl = {:.3} mm, Δh = {:.3} mm over 2°): check the quadriceps origin and patellar landmarks",
                dl * 1e3,
                dh * 1e3
            )));
        }
        Ok(w * dh / dl)
    }

    /// Seats the prosthesis, runs the squat and records it. `progress` is called about every
    /// 0.05 s of simulated time.
    pub fn run(
        p: &Prosthesis,
        settings: &SquatSettings,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<SquatRun, SquatError> {
        settings.validate()?;
        let mut p = p.clone();
        if let Some(bw) = settings.body_weight_n {
            p.anthropometry.body_weight = bw;
        }
        let t_seat = Instant::now();
        let start = StartState::prepare(&p, settings)?;
        let seating_time_s = t_seat.elapsed().as_secs_f64();
        let mut world = SquatWorld::new(
            &p,
            &start.surfaces,
            &start.seated,
            settings,
            start.quadriceps_length_m,
        )?;
        let mut trajectory = new_trajectory(&p, settings, &start.seated, world.dt());
        if world.ligament_choice() == LigamentChoice::Full {
            trajectory.ligament_bundles = world
                .ligament_set()
                .bundles
                .iter()
                .map(|b| LigamentBundleInfo {
                    name: b.name.clone(),
                    group: b.group.clone(),
                    slack_length_m: b.law.slack_length_m,
                    linear_stiffness_n: b.law.linear_stiffness_n,
                })
                .collect();
        }
        let mut descent = Descent::new(&p, settings, &start, trajectory);
        let wall = Instant::now();
        while descent.t < descent.duration_s {
            descent.advance(&mut world, &p)?;
            descent.report_progress(&wall, progress);
            if descent.reached_final_flexion() {
                descent.reached = true;
                break;
            }
        }
        let wall_time_s = wall.elapsed().as_secs_f64();
        let summary = summarise(
            &descent,
            RunCosts {
                wall_time_s,
                seating_time_s,
                triangles: start.surfaces.triangle_count(),
            },
        );
        Ok(SquatRun {
            trajectory: descent.trajectory,
            summary,
        })
    }
}

/// Flexions at which the pressure fields of a compliant contact are recorded (°).
pub const PRESSURE_MAP_FLEXIONS_DEG: [f64; 4] = [30.0, 60.0, 90.0, 120.0];

/// A pressure map is asked for once the flexion is this close below its target (°).
const PRESSURE_MAP_LEAD_DEG: f64 = 0.25;

/// Wall-clock costs of a run and its contact surfaces' size.
struct RunCosts {
    wall_time_s: f64,
    seating_time_s: f64,
    triangles: usize,
}

/// What the descent starts from: cropped surfaces, the seated pose, the quadriceps length
/// there, and the initial quadriceps tension.
struct StartState {
    surfaces: ContactSurfaces,
    seated: SeatedPose,
    quadriceps_length_m: f64,
    preload_n: f64,
}

impl StartState {
    /// Seats the prosthesis at the initial flexion and finds the initial tension: the
    /// drive's preload, or the virtual-work estimate for the controlled drive.
    fn prepare(p: &Prosthesis, settings: &SquatSettings) -> Result<Self, SquatError> {
        let surfaces = ContactSurfaces::new(p, &CropSettings::default());
        let seating = SeatingSettings {
            flexion_deg: settings.initial_flexion_deg,
            ..SeatingSettings::default()
        };
        let seated = SeatedPose::seat(p, &surfaces, &seating)?;
        let lm = p.landmarks;
        let quadriceps_length_m = lm.quadriceps_path(&seated.femur, &seated.patella).length_m;
        let preload_n = match settings.drive {
            Drive::LoadDriven { preload_n, .. } => preload_n,
            Drive::Controlled { .. } => SquatSimulation::virtual_work_tension(
                p,
                &surfaces,
                &seating,
                &seated,
                p.anthropometry.body_weight,
            )?,
        };
        Ok(Self {
            surfaces,
            seated,
            quadriceps_length_m,
            preload_n,
        })
    }
}

/// An empty trajectory with the run's metadata.
fn new_trajectory(
    p: &Prosthesis,
    settings: &SquatSettings,
    seated: &SeatedPose,
    dt: f64,
) -> Trajectory {
    let a = &p.anthropometry;
    Trajectory {
        format: TRAJECTORY_FORMAT,
        tool_version: env!("CARGO_PKG_VERSION").to_string(),
        prosthesis: p.name.clone(),
        side: p.side,
        landmarks: p.landmarks,
        body_weight: a.body_weight,
        initial_flexion: seated.flexion,
        dt,
        masses: BodyMasses {
            mass: [a.femur.mass, a.tibia.mass, a.patella.mass],
            inertia: [a.femur.inertia, a.tibia.inertia, a.patella.inertia],
        },
        settings: serde_json::to_value(settings).unwrap_or_default(),
        samples: Vec::new(),
        aborted: None,
        pressure_maps: Vec::new(),
        ligament_bundles: Vec::new(),
    }
}

/// The state of the descent loop: time, the drive, the health checks and the recording.
struct Descent {
    t: f64,
    dt: f64,
    steps: usize,
    duration_s: f64,
    ramp: AdamsStep,
    body_weight_n: f64,
    quadriceps_length_m: f64,
    quadriceps_stiffness_n_per_m: f64,
    preload_n: f64,
    controller: DescentController,
    health: HealthMonitor,
    gravity: Vector3<f64>,
    record_every: usize,
    hip_height0: f64,
    prev_velocities: [Vector3<f64>; 3],
    flexion: f64,
    target: f64,
    next_progress_s: f64,
    kinetic_to_work: f64,
    pending_maps: Vec<f64>,
    /// The load is fully on and the descent under way after this time (s).
    loaded_after_s: f64,
    reached: bool,
    trajectory: Trajectory,
}

impl Descent {
    fn new(
        p: &Prosthesis,
        settings: &SquatSettings,
        start: &StartState,
        trajectory: Trajectory,
    ) -> Self {
        let w = p.anthropometry.body_weight;
        let alpha0 = start.seated.flexion;
        let duration_s = match settings.drive {
            Drive::LoadDriven { duration_s, .. } => duration_s.min(settings.max_time_s),
            Drive::Controlled { .. } => settings.max_time_s,
        };
        Self {
            t: 0.0,
            dt: trajectory.dt,
            steps: 0,
            duration_s,
            ramp: AdamsStep::new(0.0, 0.0, settings.load_ramp_s, w),
            body_weight_n: w,
            quadriceps_length_m: start.quadriceps_length_m,
            quadriceps_stiffness_n_per_m: settings.quadriceps_stiffness_n_per_mm * 1e3,
            preload_n: start.preload_n,
            controller: DescentController::new(settings, alpha0, start.preload_n),
            health: HealthMonitor::new(settings),
            gravity: if settings.gravity {
                Vector3::new(0.0, -kneesim_prosthesis::STANDARD_GRAVITY, 0.0)
            } else {
                Vector3::zeros()
            },
            record_every: settings.record_every,
            hip_height0: (start.seated.femur * p.landmarks.femur.hip).y,
            prev_velocities: [Vector3::zeros(); 3],
            flexion: alpha0,
            target: alpha0,
            next_progress_s: 0.0,
            kinetic_to_work: 0.0,
            pending_maps: PRESSURE_MAP_FLEXIONS_DEG.to_vec(),
            loaded_after_s: settings.descent_start_s(),
            reached: false,
            trajectory,
        }
    }

    /// One step: command the quadriceps, step the world, record and check the sample.
    fn advance(&mut self, world: &mut SquatWorld, p: &Prosthesis) -> Result<(), SquatError> {
        self.t += self.dt;
        self.steps += 1;
        let load = self.ramp.value(self.t);
        self.target = self.controller.target(self.t);
        let correction = self.controller.step(
            self.t,
            self.dt,
            self.flexion,
            world.flexion_rate(),
            world.quadriceps().force,
        );
        // The preload builds up with the load: rest length l − F0·ramp(t)/W/k.
        let rest = self.quadriceps_length_m
            - self.preload_n * (load / self.body_weight_n) / self.quadriceps_stiffness_n_per_m
            + correction;
        world.set_quadriceps_rest_length(rest);
        let mapping = self.request_pressure_map(world);
        world.step(load);
        self.flexion = world.flexion();
        if mapping {
            self.keep_pressure_map(world);
        }
        let sample = self.measure(world, p, load);
        self.check_and_record(sample, p)
    }

    /// Asks the world for a pressure map when the flexion is about to reach the next map
    /// flexion; returns whether it did.
    fn request_pressure_map(&mut self, world: &mut SquatWorld) -> bool {
        let next = self.pending_maps.first().copied();
        let due = next.is_some_and(|f| self.flexion.to_degrees() >= f - PRESSURE_MAP_LEAD_DEG);
        if due {
            self.pending_maps.remove(0);
            world.capture_pressure_next_step();
        }
        due
    }

    fn keep_pressure_map(&mut self, world: &mut SquatWorld) {
        if let Some(mut map) = world.take_pressure_map() {
            map.time = self.t;
            map.flexion_deg = self.flexion.to_degrees();
            self.trajectory.pressure_maps.push(map);
        }
    }

    /// The sample after a step: states, contacts, force elements, and the hip and ankle
    /// reactions by Newton's second law on the femur and the tibia.
    fn measure(&mut self, world: &SquatWorld, p: &Prosthesis, load: f64) -> Sample {
        let a = &p.anthropometry;
        let (dt, g) = (self.dt, self.gravity);
        let femur = world.body_state(world.femur);
        let tibia = world.body_state(world.tibia);
        let patella = world.body_state(world.patella);
        let c = world.contacts();
        let quadriceps = world.quadriceps();
        let patellar_tendon = world.patellar_tendon();
        let ligs = world.ligaments();
        let collaterals = world.ligament_choice() == LigamentChoice::Collaterals;
        let applied_load = Vector3::new(0.0, -load, 0.0);
        let acc = |v: Vector3<f64>, v0: Vector3<f64>| (v - v0) / dt;
        let quad_on_femur = (quadriceps.to - quadriceps.from).normalize() * quadriceps.force;
        let tendon_on_tibia =
            (patellar_tendon.to - patellar_tendon.from).normalize() * patellar_tendon.force;
        let lig_on_femur = world.ligament_net_force(KneeBody::Femur);
        // 0 − F (not −F) so that no ligament gives +0, as the sum over none did.
        let tibia_pull_on_ligaments = Vector3::zeros() - world.ligament_net_force(KneeBody::Tibia);
        let tf = c.medial.total_force() + c.lateral.total_force() + c.cam_post.total_force();
        let pf = c.patellofemoral.total_force();
        let [v_femur, v_tibia, _] = self.prev_velocities;
        let hip_reaction = a.femur.mass * (acc(femur.linvel, v_femur) - g)
            - applied_load
            - tf
            - pf
            - quad_on_femur
            - lig_on_femur;
        let ankle_reaction = a.tibia.mass * (acc(tibia.linvel, v_tibia) - g) + tf - tendon_on_tibia
            + tibia_pull_on_ligaments;
        self.prev_velocities = [femur.linvel, tibia.linvel, patella.linvel];
        Sample {
            time: self.t,
            femur,
            tibia,
            patella,
            medial: c.medial,
            lateral: c.lateral,
            cam_post: c.cam_post,
            patellofemoral: c.patellofemoral,
            quadriceps,
            patellar_tendon,
            mcl: collaterals.then(|| ligs.first().copied()).flatten(),
            lcl: collaterals.then(|| ligs.get(1).copied()).flatten(),
            ligaments: if collaterals {
                Vec::new()
            } else {
                ligs.to_vec()
            },
            applied_load,
            hip_reaction,
            ankle_reaction,
        }
    }

    /// Health-checks the sample (stopping the run with the partial trajectory if it fails),
    /// tracks the kinetic energy over the load's work, and records every `record_every`-th.
    fn check_and_record(&mut self, sample: Sample, p: &Prosthesis) -> Result<(), SquatError> {
        let lm = &p.landmarks;
        let load = -sample.applied_load.y;
        let work = load * (self.hip_height0 - (sample.femur.pose * lm.femur.hip).y).max(0.0);
        let masses = self.trajectory.masses;
        if let Err(problem) = self.health.check(&sample, self.flexion, work, &masses, lm) {
            let mut trajectory = self.trajectory.clone();
            trajectory.samples.push(sample);
            trajectory.aborted = Some(problem.clone());
            return Err(SquatError::Unhealthy {
                time: self.t,
                flexion_deg: self.flexion.to_degrees(),
                problem,
                trajectory: Box::new(trajectory),
            });
        }
        if self.t > self.loaded_after_s && work > 1.0 {
            self.kinetic_to_work = self
                .kinetic_to_work
                .max(sample.kinetic_energy(masses.mass, masses.inertia) / work);
        }
        if self.steps.is_multiple_of(self.record_every) {
            self.trajectory.samples.push(sample);
        }
        Ok(())
    }

    fn report_progress(&mut self, wall: &Instant, progress: &mut dyn FnMut(&Progress)) {
        if self.t >= self.next_progress_s {
            self.next_progress_s += 0.05;
            let secs = wall.elapsed().as_secs_f64().max(1e-9);
            progress(&Progress {
                time: self.t,
                flexion_deg: self.flexion.to_degrees(),
                target_flexion_deg: self.target.to_degrees(),
                steps: self.steps,
                steps_per_second: self.steps as f64 / secs,
            });
        }
    }

    fn reached_final_flexion(&self) -> bool {
        self.controller.is_controlled() && self.flexion >= self.controller.final_flexion()
    }
}

/// The run's summary from the finished descent.
fn summarise(d: &Descent, costs: RunCosts) -> RunSummary {
    let tr = &d.trajectory;
    let t_start = d.loaded_after_s;
    let flex = |s: &Sample| ForceRow::flexion(s).to_degrees();
    let w = tr.body_weight;
    let descent: Vec<&Sample> = tr.samples.iter().filter(|s| s.time > t_start).collect();
    let increasing = descent
        .windows(2)
        .filter(|p| flex(p[1]) > flex(p[0]))
        .count();
    let monotonic_fraction = if descent.len() > 1 {
        increasing as f64 / (descent.len() - 1) as f64
    } else {
        0.0
    };
    let peak = |f: &dyn Fn(&Sample) -> f64| {
        tr.samples.iter().fold([0.0, 0.0], |acc, s| {
            let v = f(s) / w;
            if v > acc[0] { [v, flex(s)] } else { acc }
        })
    };
    RunSummary {
        steps: d.steps,
        samples: tr.samples.len(),
        wall_time_s: costs.wall_time_s,
        seating_time_s: costs.seating_time_s,
        simulated_time_s: d.t,
        flexion_range_deg: [
            tr.initial_flexion.to_degrees(),
            tr.samples.last().map_or(0.0, flex),
        ],
        monotonic_fraction,
        kinetic_to_work: d.kinetic_to_work,
        max_penetration_m: tr
            .samples
            .iter()
            .map(Sample::max_penetration)
            .fold(0.0, f64::max),
        peak_tibiofemoral_bw: peak(&|s| s.tibiofemoral_force().norm()),
        peak_quadriceps_bw: peak(&|s| s.quadriceps.force),
        peak_patellofemoral_bw: peak(&|s| s.patellofemoral.total_force().norm()),
        initial_quadriceps_tension_n: d.preload_n,
        triangles: costs.triangles,
        reached_final_flexion: d.reached,
    }
}
