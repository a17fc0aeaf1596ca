//! [`SquatSimulation`]: seats a prosthesis, drives it through the squat and records the
//! trajectory, checking its health every step.

use std::time::Instant;

use kneesim_prosthesis::{ContactSurfaces, CropSettings, Prosthesis, SeatedPose, SeatingSettings};
use kneesim_trajectory::{BodyMasses, ForceRow, Sample, TRAJECTORY_FORMAT, Trajectory};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::{AdamsStep, Drive, HealthMonitor, SquatError, SquatSettings, SquatWorld};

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

/// Runs the squat of MODEL.md §1 on a prosthesis.
pub struct SquatSimulation;

impl SquatSimulation {
    /// Estimates the quadriceps tension that holds the seated knee under the load `w` by
    /// virtual work: `F = w · Δh_hip / Δl_quadriceps` between the seated poses at the initial
    /// flexion and 2° more (friction neglected).
    fn virtual_work_tension(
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
        let quad = |s: &SeatedPose| {
            ((s.femur * lm.femur.quadriceps_origin)
                - (s.patella * lm.patella.quadriceps_attachment))
                .norm()
        };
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
        let w = p.anthropometry.body_weight;
        let t_seat = Instant::now();
        let surfaces = ContactSurfaces::new(&p, &CropSettings::default());
        let seating = SeatingSettings {
            flexion_deg: settings.initial_flexion_deg,
            ..SeatingSettings::default()
        };
        let seated = SeatedPose::seat(&p, &surfaces, &seating)?;
        let lm = p.landmarks;
        let l_quad = ((seated.femur * lm.femur.quadriceps_origin)
            - (seated.patella * lm.patella.quadriceps_attachment))
            .norm();
        let k = settings.quadriceps_stiffness_n_per_mm * 1e3;
        let preload = match settings.drive {
            Drive::LoadDriven { preload_n, .. } => preload_n,
            Drive::Controlled { .. } => {
                Self::virtual_work_tension(&p, &surfaces, &seating, &seated, w)?
            }
        };
        let seating_time_s = t_seat.elapsed().as_secs_f64();
        // The preload builds up with the load: rest length l − F0·ramp(t)/W/k.
        let mut world = SquatWorld::new(&p, &surfaces, &seated, settings, l_quad)?;
        let dt = world.dt();
        let ramp = AdamsStep::new(0.0, 0.0, settings.load_ramp_s, w);
        let a = &p.anthropometry;
        let masses = BodyMasses {
            mass: [a.femur.mass, a.tibia.mass, a.patella.mass],
            inertia: [a.femur.inertia, a.tibia.inertia, a.patella.inertia],
        };
        let mut trajectory = Trajectory {
            format: TRAJECTORY_FORMAT,
            tool_version: env!("CARGO_PKG_VERSION").to_string(),
            prosthesis: p.name.clone(),
            side: p.side,
            landmarks: lm,
            body_weight: w,
            initial_flexion: seated.flexion,
            dt,
            masses,
            settings: serde_json::to_value(settings).unwrap_or_default(),
            samples: Vec::new(),
            aborted: None,
        };
        let mut health = HealthMonitor::new(settings);
        let alpha0 = seated.flexion;
        let (final_flexion, rate, settle, kp, ti, td) = match settings.drive {
            Drive::Controlled {
                flexion_rate_deg_s,
                final_flexion_deg,
                settle_s,
                gain_mm_per_deg,
                integral_time_s,
                derivative_time_s,
            } => (
                final_flexion_deg.to_radians(),
                flexion_rate_deg_s.to_radians(),
                settle_s,
                gain_mm_per_deg * 1e-3 * 180.0 / std::f64::consts::PI,
                integral_time_s,
                derivative_time_s,
            ),
            Drive::LoadDriven { .. } => (f64::INFINITY, 0.0, 0.0, 0.0, 1.0, 0.0),
        };
        let duration = match settings.drive {
            Drive::LoadDriven { duration_s, .. } => duration_s.min(settings.max_time_s),
            Drive::Controlled { .. } => settings.max_time_s,
        };
        let controlled = matches!(settings.drive, Drive::Controlled { .. });
        let t_start = settings.load_ramp_s + settle;
        let hip_height0 = (seated.femur * lm.femur.hip).y;
        let (mut e_prev, mut de_prev) = (0.0, 0.0);
        let mut correction = 0.0;
        let mut prev_vel = [Vector3::zeros(); 3];
        let wall = Instant::now();
        let mut steps = 0usize;
        let mut t = 0.0;
        let mut next_progress = 0.0;
        let mut summary_kw = 0.0f64;
        let mut reached = false;
        let mut flexion = world.flexion();
        let mut target = alpha0;
        while t < duration {
            t += dt;
            steps += 1;
            let load = ramp.value(t);
            if controlled {
                target = if t < t_start {
                    alpha0
                } else {
                    (alpha0 + rate * (t - t_start)).min(final_flexion)
                };
                let target_rate = if t < t_start || target >= final_flexion {
                    0.0
                } else {
                    rate
                };
                // Incremental PID, gain scheduled with the quadriceps tension: the load's
                // destabilising moment grows with the forces in the knee.
                let e = target - flexion;
                let de = target_rate - world.flexion_rate();
                let schedule = (world.quadriceps().force / preload.max(1.0)).max(1.0);
                correction += kp * schedule * ((e - e_prev) + e * dt / ti + td * (de - de_prev));
                (e_prev, de_prev) = (e, de);
            }
            world.set_quadriceps_rest_length(l_quad - preload * (load / w) / k + correction);
            world.step(load);
            flexion = world.flexion();
            let femur = world.body_state(world.femur);
            let tibia = world.body_state(world.tibia);
            let patella = world.body_state(world.patella);
            let c = world.contacts();
            let quadriceps = world.quadriceps();
            let patellar_tendon = world.patellar_tendon();
            let ligs = world.ligaments();
            let applied_load = Vector3::new(0.0, -load, 0.0);
            let g = if settings.gravity {
                Vector3::new(0.0, -kneesim_prosthesis::STANDARD_GRAVITY, 0.0)
            } else {
                Vector3::zeros()
            };
            // Reactions by Newton's second law on the femur and the tibia.
            let acc = |v: Vector3<f64>, v0: Vector3<f64>| (v - v0) / dt;
            let quad_on_femur = (quadriceps.to - quadriceps.from).normalize() * quadriceps.force;
            let tendon_on_tibia =
                (patellar_tendon.to - patellar_tendon.from).normalize() * patellar_tendon.force;
            let lig_on_femur: Vector3<f64> = ligs
                .iter()
                .map(|l| (l.to - l.from).normalize() * l.force)
                .sum();
            let tf = c.medial.total_force() + c.lateral.total_force() + c.cam_post.total_force();
            let pf = c.patellofemoral.total_force();
            let hip_reaction = a.femur.mass * (acc(femur.linvel, prev_vel[0]) - g)
                - applied_load
                - tf
                - pf
                - quad_on_femur
                - lig_on_femur;
            let ankle_reaction = a.tibia.mass * (acc(tibia.linvel, prev_vel[1]) - g) + tf
                - tendon_on_tibia
                + lig_on_femur;
            prev_vel = [femur.linvel, tibia.linvel, patella.linvel];
            let sample = Sample {
                time: t,
                femur,
                tibia,
                patella,
                medial: c.medial,
                lateral: c.lateral,
                cam_post: c.cam_post,
                patellofemoral: c.patellofemoral,
                quadriceps,
                patellar_tendon,
                mcl: ligs.first().copied(),
                lcl: ligs.get(1).copied(),
                applied_load,
                hip_reaction,
                ankle_reaction,
            };
            let work = load * (hip_height0 - (femur.pose * lm.femur.hip).y).max(0.0);
            if let Err(problem) = health.check(&sample, flexion, work, &masses, &lm) {
                trajectory.samples.push(sample);
                trajectory.aborted = Some(problem.clone());
                return Err(SquatError::Unhealthy {
                    time: t,
                    flexion_deg: flexion.to_degrees(),
                    problem,
                    trajectory: Box::new(trajectory),
                });
            }
            if t > t_start && work > 1.0 {
                summary_kw =
                    summary_kw.max(sample.kinetic_energy(masses.mass, masses.inertia) / work);
            }
            if steps.is_multiple_of(settings.record_every) {
                trajectory.samples.push(sample);
            }
            if t >= next_progress {
                next_progress += 0.05;
                let secs = wall.elapsed().as_secs_f64().max(1e-9);
                progress(&Progress {
                    time: t,
                    flexion_deg: flexion.to_degrees(),
                    target_flexion_deg: target.to_degrees(),
                    steps,
                    steps_per_second: steps as f64 / secs,
                });
            }
            if controlled && flexion >= final_flexion {
                reached = true;
                break;
            }
        }
        let wall_time_s = wall.elapsed().as_secs_f64();
        let summary = summarise(
            &trajectory,
            steps,
            wall_time_s,
            seating_time_s,
            t,
            t_start,
            summary_kw,
            preload,
            surfaces.triangle_count(),
            reached,
        );
        Ok(SquatRun {
            trajectory,
            summary,
        })
    }
}

#[allow(clippy::too_many_arguments)]
fn summarise(
    tr: &Trajectory,
    steps: usize,
    wall_time_s: f64,
    seating_time_s: f64,
    t: f64,
    t_start: f64,
    kinetic_to_work: f64,
    preload: f64,
    triangles: usize,
    reached: bool,
) -> RunSummary {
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
        steps,
        samples: tr.samples.len(),
        wall_time_s,
        seating_time_s,
        simulated_time_s: t,
        flexion_range_deg: [
            tr.initial_flexion.to_degrees(),
            tr.samples.last().map_or(0.0, flex),
        ],
        monotonic_fraction,
        kinetic_to_work,
        max_penetration_m: tr
            .samples
            .iter()
            .map(Sample::max_penetration)
            .fold(0.0, f64::max),
        peak_tibiofemoral_bw: peak(&|s| s.tibiofemoral_force().norm()),
        peak_quadriceps_bw: peak(&|s| s.quadriceps.force),
        peak_patellofemoral_bw: peak(&|s| s.patellofemoral.total_force().norm()),
        initial_quadriceps_tension_n: preload,
        triangles,
        reached_final_flexion: reached,
    }
}
