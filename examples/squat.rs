//! Runs the squat on a prosthesis and writes the results.
//!
//! `cargo run --release --example squat -- [prosthesis.stl | prosthesis.toml] [--out DIR]`

use std::path::PathBuf;

use anyhow::Context;
use clap::Parser;
use kneesim::prosthesis::Prosthesis;
use kneesim::squat::{SquatSettings, SquatSimulation};

#[derive(Parser)]
#[command(about = "Simulate a knee prosthesis through a squat (Fekete 2013 multibody model)")]
struct Args {
    /// Prosthesis STL (all three components) or TOML manifest; default: the shipped default.
    input: Option<PathBuf>,
    /// Output directory (default: results/<prosthesis>/).
    #[arg(long)]
    out: Option<PathBuf>,
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let input = args
        .input
        .unwrap_or_else(|| root.join("assets").join("multi-radius-primary.stl"));
    let p = Prosthesis::load(&input).with_context(|| format!("loading {}", input.display()))?;
    let settings = match &p.squat_settings {
        Some(t) => SquatSettings::from_toml_table(t)
            .with_context(|| format!("[squat] settings of {}", input.display()))?,
        None => SquatSettings::default(),
    };
    let out = args
        .out
        .unwrap_or_else(|| root.join("results").join(&p.name));
    let result = SquatSimulation::run(&p, &settings, &mut |pr| {
        eprintln!(
            "t {:.3} s  flexion {:6.1}° (target {:6.1}°)  {:.0} steps/s",
            pr.time, pr.flexion_deg, pr.target_flexion_deg, pr.steps_per_second
        )
    });
    let run = match result {
        Ok(run) => run,
        Err(kneesim::squat::SquatError::Unhealthy {
            time,
            flexion_deg,
            problem,
            trajectory,
        }) => {
            std::fs::create_dir_all(&out)?;
            let partial = out.join("trajectory-partial.json");
            trajectory.write_json(&partial)?;
            anyhow::bail!(
                "simulation stopped at t = {time:.4} s, flexion {flexion_deg:.1}°: {problem} (partial trajectory in {})",
                partial.display()
            );
        }
        Err(e) => return Err(e.into()),
    };
    std::fs::create_dir_all(&out)?;
    run.trajectory.write_json(&out.join("trajectory.json"))?;
    println!("{}", serde_json::to_string_pretty(&run.summary)?);
    Ok(())
}
