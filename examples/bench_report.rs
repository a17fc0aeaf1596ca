//! Tables and the cost-against-triangles figure of BENCHMARKS.md, from criterion's results of the
//! `contact_step` and `contact_query` benches.
//!
//! `cargo run --release --example bench_report -- [--clock wall|cpu] [--criterion DIR] [--figure PNG]`
//!
//! Reads `DIR/<group>/<tessellation>/<flexion>deg/new/estimates.json` (default `target/criterion`),
//! prints a Markdown table of the mean cost per step and per contact query (ms) with the femoral
//! and collider triangle counts, fits the growth exponent `b` of `cost = a·triangles^b` by least
//! squares on log cost against log triangles, and draws the curves (log–log) as a PNG (default
//! `docs/figures/contact_step_cost.png`).

#[path = "../benches/support/mod.rs"]
mod support;

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::{Parser, ValueEnum};
use kneesim::plot::{LineChart, Series, SeriesStyle};
use support::{BenchProsthesis, FLEXIONS_DEG, TESSELLATIONS};

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ClockArg {
    Wall,
    Cpu,
}

#[derive(Parser)]
#[command(about = "Tables and figure of BENCHMARKS.md from criterion's results")]
struct Args {
    /// Which run to read: wall-clock time, or `KNEESIM_BENCH_CLOCK=cpu` (thread CPU time).
    #[arg(long, value_enum, default_value = "wall")]
    clock: ClockArg,
    /// criterion's output directory (default: target/criterion of the repository).
    #[arg(long)]
    criterion: Option<PathBuf>,
    /// The figure (PNG; default: docs/figures/contact_step_cost.png, or …_cpu.png).
    #[arg(long)]
    figure: Option<PathBuf>,
}

/// Mean and 95 % confidence interval of a criterion result (ms), if it was run.
fn estimate_ms(dir: &Path) -> anyhow::Result<Option<[f64; 3]>> {
    let path = dir.join("new/estimates.json");
    if !path.is_file() {
        return Ok(None);
    }
    let text =
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
    let ns = |p: &serde_json::Value| p.as_f64().context("estimates.json without a mean");
    let mean = &v["mean"];
    Ok(Some([
        ns(&mean["point_estimate"])? * 1e-6,
        ns(&mean["confidence_interval"]["lower_bound"])? * 1e-6,
        ns(&mean["confidence_interval"]["upper_bound"])? * 1e-6,
    ]))
}

/// Least-squares slope of ln y against ln x.
fn growth_exponent(points: &[(f64, f64)]) -> Option<f64> {
    if points.len() < 2 {
        return None;
    }
    let logs: Vec<(f64, f64)> = points.iter().map(|&(x, y)| (x.ln(), y.ln())).collect();
    let n = logs.len() as f64;
    let (mx, my) = (
        logs.iter().map(|p| p.0).sum::<f64>() / n,
        logs.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = logs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = logs.iter().map(|p| (p.0 - mx).powi(2)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// One bench's costs: `[tessellation][flexion]` → mean and CI (ms).
type Costs = Vec<Vec<Option<[f64; 3]>>>;

fn read_group(root: &Path, group: &str) -> anyhow::Result<Costs> {
    TESSELLATIONS
        .iter()
        .map(|(name, _)| {
            FLEXIONS_DEG
                .iter()
                .map(|f| estimate_ms(&root.join(group).join(name).join(format!("{f:.0}deg"))))
                .collect()
        })
        .collect()
}

fn cell(c: Option<[f64; 3]>) -> String {
    c.map_or("–".into(), |[m, lo, hi]| {
        format!("{m:.2} ({lo:.2}–{hi:.2})")
    })
}

/// Prints one model's Markdown table of mean costs (ms, 95 % CI) per tessellation and flexion.
fn print_table(counts: &[(usize, usize)], step: &Costs, query: &Costs) {
    print!("| femur triangles | collider triangles |");
    for f in FLEXIONS_DEG {
        print!(" step {f:.0}° | query {f:.0}° |");
    }
    println!("\n|---|---|{}", "---|---|".repeat(FLEXIONS_DEG.len()));
    for (t, &(femur, colliders)) in counts.iter().enumerate() {
        print!("| {femur} | {colliders} |");
        for k in 0..FLEXIONS_DEG.len() {
            print!(" {} | {} |", cell(step[t][k]), cell(query[t][k]));
        }
        println!();
    }
}

/// Prints the growth exponents of one model's step and query costs and adds their curves
/// (log10–log10) to the chart.
fn fit_and_plot(
    mut chart: LineChart,
    model: &str,
    m: usize,
    counts: &[(usize, usize)],
    [step, query]: [&Costs; 2],
) -> LineChart {
    for (what, costs, style) in [
        ("step", step, SeriesStyle::solid()),
        ("query", query, SeriesStyle::dashed()),
    ] {
        let mut all = Vec::new();
        for (k, f) in FLEXIONS_DEG.iter().enumerate() {
            let points: Vec<(f64, f64)> = counts
                .iter()
                .zip(costs.iter())
                .filter_map(|(&(femur, _), c)| c[k].map(|c| (femur as f64, c[0])))
                .collect();
            let per_collider: Vec<(f64, f64)> = counts
                .iter()
                .zip(costs.iter())
                .filter_map(|(&(_, colliders), c)| c[k].map(|c| (colliders as f64, c[0])))
                .collect();
            if let (Some(b), Some(bc)) = (growth_exponent(&points), growth_exponent(&per_collider))
            {
                println!(
                    "{model} {what} {f:.0}°: cost ∝ femoral triangles^{b:.3} (collider triangles^{bc:.3})"
                );
                chart = chart.with_series(
                    Series::new(
                        format!("{model} {what} {f:.0}° (exponent {b:.2})"),
                        points
                            .iter()
                            .map(|&(x, y)| (x.log10(), y.log10()))
                            .collect(),
                    )
                    .with_style(
                        style
                            .clone()
                            .with_color(kneesim::plot::Rgb::palette(m * 3 + k)),
                    ),
                );
            }
            all.extend(points);
        }
        if let Some(b) = growth_exponent(&all) {
            println!("{model} {what}, all flexions: cost ∝ femoral triangles^{b:.3}");
        }
    }
    chart
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let root = args
        .criterion
        .clone()
        .unwrap_or_else(|| repo.join("target/criterion"));
    let prefix = if args.clock == ClockArg::Cpu {
        "cpu_"
    } else {
        ""
    };
    let work = tempfile::tempdir()?;
    let mut counts = Vec::new();
    for (name, edge_m) in TESSELLATIONS {
        let p = BenchProsthesis::generate(edge_m, &work.path().join(name))?;
        counts.push((p.femur_triangles, p.surfaces.triangle_count()));
    }
    let mut chart = LineChart::new(
        format!(
            "Loaded knee: cost per step (solid) and per contact query (dashed), {}",
            if args.clock == ClockArg::Cpu {
                "thread CPU time"
            } else {
                "wall clock"
            }
        ),
        "log10 femoral component triangles",
        "log10 cost (ms)",
    );
    for (m, (model, _)) in support::contact_models().iter().enumerate() {
        let step = read_group(&root, &format!("contact_step_{prefix}{model}"))?;
        let query = read_group(&root, &format!("contact_query_{prefix}{model}"))?;
        println!(
            "\n{model} ({}): mean ms (95 % CI)\n",
            if prefix.is_empty() {
                "wall clock"
            } else {
                "thread CPU time"
            }
        );
        print_table(&counts, &step, &query);
        chart = fit_and_plot(chart, model, m, &counts, [&step, &query]);
    }
    let figure = args.figure.unwrap_or_else(|| {
        repo.join(format!(
            "docs/figures/contact_step_cost{}.png",
            if prefix.is_empty() { "" } else { "_cpu" }
        ))
    });
    chart
        .write_png(&figure)
        .with_context(|| format!("writing {}", figure.display()))?;
    println!("\nfigure: {}", figure.display());
    Ok(())
}
