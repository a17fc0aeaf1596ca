//! Runs the squat on a prosthesis and writes the results.
//!
//! `cargo run --release --example squat -- [prosthesis.stl | prosthesis.toml] (--out DIR)
//! [--reanalyse DIR] [--bin-width-deg W] (--smoothing N)`
//!
//! Writes to `--out` (default `results/<prosthesis>/`) `trajectory.json` (or
//! `trajectory-partial.json` when a health check stops the run) and the report of
//! `kneesim-report`: `forces.csv/.svg/.png`, `chi.csv/.svg/.png`, `contact_path.svg/.png`,
//! `summary.json`, plus `timing.json`. With `--reanalyse DIR`, naming the prosthesis as well
//! draws its insert under the contact paths.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Parser;
use kneesim::mesh::SurfaceMesh;
use kneesim::prosthesis::Prosthesis;
use kneesim::report::{Provenance, ReportSummary, SquatReport, split_wall_clock};
use kneesim::slideroll::Settings as SlideRollSettings;
use kneesim::squat::{SquatError, SquatSettings, SquatSimulation};
use kneesim::trajectory::Trajectory;

#[derive(Parser)]
#[command(about = "Simulate a knee prosthesis through a squat (Fekete 2013 multibody model)")]
struct Args {
    /// Prosthesis STL (all three components) or TOML manifest; default: the shipped default.
    input: Option<PathBuf>,
    /// Output directory (default: results/<prosthesis>/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Re-analyse the trajectory in this directory (`trajectory.json` or
    /// `trajectory-partial.json`) instead of simulating; writes into the same directory.
    #[arg(long, value_name = "DIR")]
    reanalyse: Option<PathBuf>,
    /// Width of the flexion bins of χ (°; default: the post-processor's, 5°).
    #[arg(long)]
    bin_width_deg: Option<f64>,
    /// Half-width of the moving average smoothing the contact points (samples; 0 = none;
    /// default: the post-processor's, 200 samples = 50 ms at the default recording).
    #[arg(long)]
    smoothing: Option<usize>,
}

fn report(
    args: &Args,
    tr: &Trajectory,
    dir: &Path,
    descent_from_s: f64,
    simulation: Option<serde_json::Value>,
    (squat_settings, inputs): (serde_json::Value, Vec<PathBuf>),
    tibia: Option<&SurfaceMesh>,
) -> anyhow::Result<ReportSummary> {
    let defaults = SlideRollSettings::default();
    let settings = SlideRollSettings {
        bin_width_deg: args.bin_width_deg.unwrap_or(defaults.bin_width_deg),
        smoothing_half_window: args.smoothing.unwrap_or(defaults.smoothing_half_window),
        ..defaults
    };
    let provenance = Provenance::new(
        serde_json::json!({ "squat": squat_settings, "post_processing": settings }),
        &inputs,
    )?;
    let summary = SquatReport {
        trajectory: tr,
        settings,
        descent_from_s,
    }
    .write_with_provenance(dir, simulation, tibia, Some(provenance))?;
    let show = |v: Option<f64>| v.map_or("     –".to_string(), |v| format!("{v:6.3}"));
    println!("flexion_deg  chi_path_medial  chi_path_lateral  chi_medial  chi_lateral");
    for c in &summary.chi {
        println!(
            "{:11.0}  {:>15}  {:>16}  {:>10}  {:>11}",
            c.flexion_deg,
            show(c.chi_path_medial),
            show(c.chi_path_lateral),
            show(c.chi_medial),
            show(c.chi_lateral)
        );
    }
    println!(
        "flexion {:.1}° → {:.1}°, peak Ftf {:.2} BW at {:.1}°, max penetration {:.3} mm, {} samples",
        summary.flexion_range_deg[0],
        summary.flexion_range_deg[1],
        summary.peak_ftf_bw,
        summary.peak_ftf_flexion_deg,
        summary.max_penetration_mm,
        summary.samples
    );
    Ok(summary)
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if let Some(dir) = &args.reanalyse {
        let full = dir.join("trajectory.json");
        let path = if full.is_file() {
            full
        } else {
            dir.join("trajectory-partial.json")
        };
        let tr = Trajectory::read_json(&path)
            .with_context(|| format!("re-analysing {}", dir.display()))?;
        let recorded: Option<SquatSettings> = serde_json::from_value(tr.settings.clone()).ok();
        // The insert under the contact paths, if the user names the prosthesis again.
        let prosthesis = match &args.input {
            Some(input) => Some(
                Prosthesis::load(input).with_context(|| format!("loading {}", input.display()))?,
            ),
            None => None,
        };
        report(
            &args,
            &tr,
            dir,
            recorded
                .as_ref()
                .map_or(0.0, SquatSettings::descent_start_s),
            None,
            (tr.settings.clone(), vec![path.clone()]),
            prosthesis.as_ref().map(|p| &p.tibia.mesh),
        )?;
        println!("re-analysed {} into {}", path.display(), dir.display());
        return Ok(());
    }
    let input = args
        .input
        .clone()
        .unwrap_or_else(|| root.join("assets").join("multi-radius-primary.stl"));
    let p = Prosthesis::load(&input).with_context(|| format!("loading {}", input.display()))?;
    let settings = match &p.squat_settings {
        Some(t) => SquatSettings::from_toml_table(t)
            .with_context(|| format!("[squat] settings of {}", input.display()))?,
        None => SquatSettings::default(),
    };
    // Refuse bad settings before anything is simulated or written.
    settings
        .validate()
        .with_context(|| format!("[squat] settings of {}", input.display()))?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| root.join("results").join(&p.name));
    let descent_from_s = settings.descent_start_s();
    eprintln!("{}: {} triangles, simulating…", p.name, p.triangle_count());
    let result = SquatSimulation::run(&p, &settings, &mut |pr| {
        eprint!(
            "\r  t {:.3} s  flexion {:6.1}° (target {:6.1}°)  {:.0} steps/s   ",
            pr.time, pr.flexion_deg, pr.target_flexion_deg, pr.steps_per_second
        )
    });
    eprintln!();
    // The output directory is made only when there is something to put in it.
    let make_out =
        || std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()));
    match result {
        Ok(run) => {
            make_out()?;
            run.trajectory.write_json(&out.join("trajectory.json"))?;
            // Wall-clock times go to timing.json so that summary.json is reproducible.
            let (simulation, timing) = split_wall_clock(serde_json::to_value(&run.summary)?);
            kneesim::plot::write_atomically(
                &out.join("timing.json"),
                serde_json::to_string_pretty(&timing)?.as_bytes(),
            )?;
            report(
                &args,
                &run.trajectory,
                &out,
                descent_from_s,
                Some(simulation),
                (serde_json::to_value(settings)?, p.input_files()),
                Some(&p.tibia.mesh),
            )?;
            println!("{}", serde_json::to_string_pretty(&run.summary)?);
            let cost = kneesim::report::step_cost(&timing).unwrap_or_default();
            println!("results in {} ({cost})", out.display());
            Ok(())
        }
        Err(SquatError::Unhealthy {
            time,
            flexion_deg,
            problem,
            trajectory,
        }) => {
            make_out()?;
            trajectory.write_json(&out.join("trajectory-partial.json"))?;
            report(
                &args,
                &trajectory,
                &out,
                descent_from_s,
                None,
                (serde_json::to_value(settings)?, p.input_files()),
                Some(&p.tibia.mesh),
            )?;
            anyhow::bail!(
                "simulation stopped at t = {time:.4} s, flexion {flexion_deg:.1}°: {problem}\n(partial trajectory and report up to there in {})",
                out.display()
            )
        }
        Err(e) => Err(e.into()),
    }
}
