//! Runs the squat on a prosthesis and writes the results.
//!
//! `cargo run --release --example squat -- [prosthesis.stl | prosthesis.toml] [--out DIR]`
//!
//! Writes to `--out` (default `results/<prosthesis>/`): `trajectory.json` (or
//! `trajectory-partial.json` when a health check stops the run), `forces.csv` (forces per body
//! weight against flexion) and `forces.svg`/`forces.png` (the multibody forces over the
//! analytical model of Fekete 2013), then prints a summary.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Parser;
use kneesim::analytic::Fekete2013Squat;
use kneesim::plot::{LineChart, Rgb, Series, SeriesStyle};
use kneesim::prosthesis::Prosthesis;
use kneesim::squat::{SquatError, SquatSettings, SquatSimulation};
use kneesim::trajectory::{ForceRow, Trajectory};

#[derive(Parser)]
#[command(about = "Simulate a knee prosthesis through a squat (Fekete 2013 multibody model)")]
struct Args {
    /// Prosthesis STL (all three components) or TOML manifest; default: the shipped default.
    input: Option<PathBuf>,
    /// Output directory (default: results/<prosthesis>/).
    #[arg(long)]
    out: Option<PathBuf>,
}

fn write_forces(tr: &Trajectory, out: &Path) -> anyhow::Result<()> {
    let rows = ForceRow::table(tr);
    let mut csv = String::from(ForceRow::CSV_HEADER);
    csv.push('\n');
    for r in &rows {
        csv.push_str(&r.csv_line());
        csv.push('\n');
    }
    kneesim::plot::write_atomically(&out.join("forces.csv"), csv.as_bytes())?;
    // Plot every tenth sample of the multibody forces over the analytical model.
    let pick = |f: fn(&ForceRow) -> f64| {
        rows.iter()
            .step_by(10)
            .map(|r| (r.flexion_deg, f(r)))
            .collect::<Vec<_>>()
    };
    let analytic = Fekete2013Squat::default();
    let model = |f: fn(&kneesim::analytic::Fekete2013Forces) -> f64| {
        (20..=120)
            .filter_map(|a| analytic.forces(a as f64).ok().map(|x| (a as f64, f(&x))))
            .collect::<Vec<_>>()
    };
    let chart = LineChart::new(
        format!("{}: forces in the squat", tr.prosthesis),
        "flexion (°)",
        "force / body weight",
    )
    .with_series(
        Series::new("Ftf multibody", pick(|r| r.ftf_bw))
            .with_style(SeriesStyle::solid().with_color(Rgb::palette(0))),
    )
    .with_series(
        Series::new("Fq multibody", pick(|r| r.fq_bw))
            .with_style(SeriesStyle::solid().with_color(Rgb::palette(1))),
    )
    .with_series(
        Series::new("Fpt multibody", pick(|r| r.fpt_bw))
            .with_style(SeriesStyle::solid().with_color(Rgb::palette(2))),
    )
    .with_series(
        Series::new("Ftf analytical", model(|x| x.ftf_bw))
            .with_style(SeriesStyle::dashed().with_color(Rgb::palette(0))),
    )
    .with_series(
        Series::new("Fq analytical", model(|x| x.fq_bw))
            .with_style(SeriesStyle::dashed().with_color(Rgb::palette(1))),
    )
    .with_series(
        Series::new("Fpt analytical", model(|x| x.fpt_bw))
            .with_style(SeriesStyle::dashed().with_color(Rgb::palette(2))),
    )
    .with_ranges(Some((20.0, 120.0)), None);
    chart.write_svg(out.join("forces.svg"))?;
    chart.write_png(out.join("forces.png"))?;
    Ok(())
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
    eprintln!("{}: {} triangles, simulating…", p.name, p.triangle_count());
    let result = SquatSimulation::run(&p, &settings, &mut |pr| {
        eprint!(
            "\r  t {:.3} s  flexion {:6.1}° (target {:6.1}°)  {:.0} steps/s   ",
            pr.time, pr.flexion_deg, pr.target_flexion_deg, pr.steps_per_second
        )
    });
    eprintln!();
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let run = match result {
        Ok(run) => run,
        Err(SquatError::Unhealthy {
            time,
            flexion_deg,
            problem,
            trajectory,
        }) => {
            let partial = out.join("trajectory-partial.json");
            trajectory.write_json(&partial)?;
            write_forces(&trajectory, &out)?;
            anyhow::bail!(
                "simulation stopped at t = {time:.4} s, flexion {flexion_deg:.1}°: {problem}\n(partial trajectory and forces up to there in {})",
                out.display()
            );
        }
        Err(e) => return Err(e.into()),
    };
    run.trajectory.write_json(&out.join("trajectory.json"))?;
    write_forces(&run.trajectory, &out)?;
    println!("{}", serde_json::to_string_pretty(&run.summary)?);
    println!("results in {}", out.display());
    Ok(())
}
