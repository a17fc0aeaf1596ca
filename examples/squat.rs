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
use kneesim::slideroll::{Settings as SlideRollSettings, SlideRollAnalysis};
use kneesim::squat::{Drive, SquatError, SquatSettings, SquatSimulation};
use kneesim::trajectory::{ForceRow, Trajectory};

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
    /// Width of the flexion bins of χ (°).
    #[arg(long, default_value_t = 1.0)]
    bin_width_deg: f64,
    /// Half-width of the moving average smoothing the contact points (samples; 0 = none).
    #[arg(long, default_value_t = 0)]
    smoothing: usize,
}

fn write_forces(tr: &Trajectory, out: &Path, descent_from_s: f64) -> anyhow::Result<()> {
    let rows = ForceRow::table(tr);
    let mut csv = String::from(ForceRow::CSV_HEADER);
    csv.push('\n');
    for r in &rows {
        csv.push_str(&r.csv_line());
        csv.push('\n');
    }
    kneesim::plot::write_atomically(&out.join("forces.csv"), csv.as_bytes())?;
    // Plot every tenth sample of the multibody forces over the analytical model.
    // Every tenth sample of the descent (after the load ramp and hold).
    let pick = |f: fn(&ForceRow) -> f64| {
        rows.iter()
            .filter(|r| r.time_s >= descent_from_s)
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

/// χ(α) per compartment (`chi.csv`, `chi.svg`, `chi.png`); prints χ at 20°, 40°, … 120°.
fn write_chi(tr: &Trajectory, out: &Path, args: &Args) -> anyhow::Result<()> {
    let settings = SlideRollSettings {
        bin_width_deg: args.bin_width_deg,
        smoothing_half_window: args.smoothing,
        ..SlideRollSettings::default()
    };
    let analysis = SlideRollAnalysis::run(tr, &settings)?;
    let table = &analysis.table;
    table.write_csv(&out.join("chi.csv"))?;
    let series = |name: &str,
                  f: fn(&kneesim::slideroll::ChiBin) -> Option<f64>,
                  color: usize,
                  dashed: bool| {
        let pts = table
            .bins
            .iter()
            .filter_map(|b| f(b).map(|v| (b.flexion_deg, v)))
            .collect();
        let style = if dashed {
            SeriesStyle::dashed()
        } else {
            SeriesStyle::solid()
        };
        Series::new(name, pts).with_style(style.with_color(Rgb::palette(color)))
    };
    let chart = LineChart::new(
        format!("{}: sliding-rolling ratio", tr.prosthesis),
        "flexion (°)",
        "χ (0 rolling, 1 sliding)",
    )
    .with_series(series("χ_path medial", |b| b.medial.chi_path, 0, false))
    .with_series(series("χ_path lateral", |b| b.lateral.chi_path, 1, false))
    .with_series(series(
        "χ thesis Eq. 3.56 medial",
        |b| b.medial.chi,
        0,
        true,
    ))
    .with_series(series(
        "χ thesis Eq. 3.56 lateral",
        |b| b.lateral.chi,
        1,
        true,
    ))
    .with_ranges(Some((20.0, 120.0)), None);
    chart.write_svg(out.join("chi.svg"))?;
    chart.write_png(out.join("chi.png"))?;
    let show = |v: Option<f64>| v.map_or("   –  ".to_string(), |v| format!("{v:6.3}"));
    println!("flexion_deg  chi_path_medial chi_path_lateral chi_medial chi_lateral ftf_bw");
    for a in [20.0, 40.0, 60.0, 80.0, 100.0, 120.0] {
        if let Some(b) = table.at(a) {
            println!(
                "{a:11.0}  {}          {}           {}     {}     {}",
                show(b.medial.chi_path),
                show(b.lateral.chi_path),
                show(b.medial.chi),
                show(b.lateral.chi),
                show(b.ftf_bw)
            );
        }
    }
    Ok(())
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
        write_forces(&tr, dir, 0.0)?;
        write_chi(&tr, dir, &args)?;
        println!(
            "re-analysed {} ({} samples) into {}",
            path.display(),
            tr.samples.len(),
            dir.display()
        );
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
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| root.join("results").join(&p.name));
    let descent_from_s = match settings.drive {
        Drive::Controlled { settle_s, .. } => settings.load_ramp_s + settle_s,
        Drive::LoadDriven { .. } => 0.0,
    };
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
            write_forces(&trajectory, &out, descent_from_s)?;
            write_chi(&trajectory, &out, &args)?;
            anyhow::bail!(
                "simulation stopped at t = {time:.4} s, flexion {flexion_deg:.1}°: {problem}\n(partial trajectory and forces up to there in {})",
                out.display()
            );
        }
        Err(e) => return Err(e.into()),
    };
    run.trajectory.write_json(&out.join("trajectory.json"))?;
    write_forces(&run.trajectory, &out, descent_from_s)?;
    write_chi(&run.trajectory, &out, &args)?;
    println!("{}", serde_json::to_string_pretty(&run.summary)?);
    println!("results in {}", out.display());
    Ok(())
}
