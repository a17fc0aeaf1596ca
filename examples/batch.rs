//! Runs the squat over several prostheses (default: the five shipped stand-ins) or a parameter
//! study, in parallel, and writes the cross-prosthesis comparison.
//!
//! `cargo run --release --example batch -- [DIR | files…] [--out DIR] [--ligaments off|on|both]
//! [--study study.toml] [--shard i/n] [--threads N] [--merge] [--exclude NAME]…
//! [--exclude-constant-below X] [--min-flexion-deg A] [--bin-width-deg W] [--smoothing-s S]
//! [--no-trajectory]`
//!
//! Writes `OUT/<run>/` (the squat outputs), `OUT/records/`, `OUT/plan.json` and, for a whole
//! plan or `--merge`, `OUT/summary.csv`, `OUT/average.json`, `OUT/report.md` and
//! `OUT/figures/`. Exits non-zero when a run failed or was stopped by a health check.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::Parser;
use kneesim::batch::{
    BatchOutcome, BatchReport, BatchRunner, LigamentMode, ProgressBars, RunRecord, RunStatus,
    Shard, Study, collect_records,
};

#[derive(Parser)]
#[command(
    about = "Batch squats over prostheses or a parameter study (Fekete 2013 Figs. 4.16–4.23)"
)]
struct Args {
    /// Prosthesis files (.stl, .toml) or directories; default: the five shipped stand-ins
    /// (with --merge: more directories holding shard records).
    inputs: Vec<PathBuf>,
    /// Output directory (default: results/batch/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// A study file (TOML): prostheses, shared settings and swept parameters.
    #[arg(long)]
    study: Option<PathBuf>,
    /// Collateral ligaments: off, on, or both (every run twice).
    #[arg(long)]
    ligaments: Option<LigamentMode>,
    /// Run only shard i of n (1 ≤ i ≤ n) of the plan; merge afterwards with --merge.
    #[arg(long, default_value = "1/1")]
    shard: Shard,
    /// Worker threads (0 = one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Do not simulate: merge the records in --out (and the directories given) and write
    /// the summary, report and figures.
    #[arg(long)]
    merge: bool,
    /// Leave this prosthesis (name or file stem) or run id out of the average (repeatable).
    #[arg(long)]
    exclude: Vec<String>,
    /// Leave out of the average a cubic that varies by less than this (the thesis's
    /// "constant curve" rule).
    #[arg(long)]
    exclude_constant_below: Option<f64>,
    /// Leave out of the average a run that ended before this flexion (°; default 100).
    #[arg(long)]
    min_flexion_deg: Option<f64>,
    /// Width of the flexion bins of χ (°; default: kneesim-slideroll's).
    #[arg(long)]
    bin_width_deg: Option<f64>,
    /// Half-width of the moving average smoothing the contact points (s; 0 = none; default:
    /// kneesim-slideroll's, 0.05 s).
    #[arg(long)]
    smoothing_s: Option<f64>,
    /// Do not write the (large) trajectory.json of each run.
    #[arg(long)]
    no_trajectory: bool,
    /// Refuse a study of more runs than this (default: the study's `max_runs`, 10 000).
    #[arg(long)]
    max_runs: Option<usize>,
}

fn main() -> anyhow::Result<ExitCode> {
    let args = Args::parse();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| root.join("results").join("batch"));
    // Interrupted (Ctrl-C, SIGTERM, SIGHUP): remove this process's staging directories and
    // temporary files, then exit 130. (A SIGKILL's are swept by the next batch here.)
    let leftovers = kneesim::job::Leftovers::in_dirs(kneesim::batch::leftover_dirs(&out));
    ctrlc::set_handler(move || {
        leftovers.remove_own();
        std::process::exit(130);
    })
    .context("installing the interrupt handler")?;
    if !args.merge
        && let Some(shard_exit) = run_shard(&args, &root, &out)?
    {
        return Ok(shard_exit);
    }
    let (mut plan, records) = collect_records(&out, if args.merge { &args.inputs } else { &[] })
        .with_context(|| format!("collecting the run records in {}", out.display()))?;
    if args.merge {
        apply_average_flags(&args, &mut plan.average);
    }
    let outcome = BatchReport {
        plan: &plan,
        records: &records,
    }
    .write(&out)?;
    print_records(&records);
    print_averages(&outcome);
    println!(
        "{} complete, {} partial, {} failed; summary.csv, average.json, report.md and {} figures in {}",
        outcome.complete,
        outcome.partial,
        outcome.failed,
        outcome.figures.len(),
        out.display()
    );
    Ok(if outcome.all_complete() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// The study file (or the default study) with the command line's overrides, and where it came
/// from.
fn study(args: &Args) -> anyhow::Result<(Study, PathBuf)> {
    let (mut study, origin) = match &args.study {
        Some(path) => (Study::read(path)?, path.clone()),
        None => (Study::default(), PathBuf::from("<command line>")),
    };
    if !args.inputs.is_empty() {
        study.prostheses = args.inputs.clone();
    }
    if let Some(l) = args.ligaments {
        study.ligaments = Some(l);
    }
    if let Some(w) = args.bin_width_deg {
        study.analysis.bin_width_deg = w;
    }
    if let Some(s) = args.smoothing_s {
        study.analysis.smoothing_half_window_s = s;
    }
    if args.no_trajectory {
        study.write_trajectory = false;
    }
    if let Some(n) = args.max_runs {
        study.max_runs = n;
    }
    apply_average_flags(args, &mut study.average);
    Ok((study, origin))
}

/// Runs this shard of the plan into `out`; for a partial shard, the exit code (the report
/// waits for `--merge`), else `None`.
fn run_shard(args: &Args, root: &Path, out: &Path) -> anyhow::Result<Option<ExitCode>> {
    let (study, origin) = study(args)?;
    let plan = study.plan(&origin, &[root.join("assets")])?;
    let mine = plan
        .runs
        .iter()
        .filter(|r| args.shard.contains(r.index))
        .count();
    eprintln!(
        "{}: {} runs in the plan, {} in shard {}, writing to {}",
        plan.study,
        plan.runs.len(),
        mine,
        args.shard,
        out.display()
    );
    if mine == 0 {
        return Err(kneesim::batch::BatchError::EmptyShard {
            shard: args.shard.to_string(),
            runs: plan.runs.len(),
        }
        .into());
    }
    let bars = ProgressBars::new(mine);
    let records = BatchRunner {
        threads: args.threads,
        shard: args.shard,
    }
    .run(&plan, out, &bars)?;
    bars.finish();
    if args.shard.is_whole() {
        return Ok(None);
    }
    let bad = records
        .iter()
        .filter(|r| !matches!(r.status, RunStatus::Complete))
        .count();
    println!(
        "shard {}: {} runs, {} did not complete; when every shard is done: --merge --out {}",
        args.shard,
        records.len(),
        bad,
        out.display()
    );
    Ok(Some(if bad == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }))
}

/// One line per run: status, flexion reached, χ_path medial at 20°/60°/100°, peak force.
fn print_records(records: &[RunRecord]) {
    println!(
        "run                                       status    flexion   χ_path medial 20°/60°/100°   peak Ftf/BW"
    );
    for r in records {
        let at = |a: f64| {
            r.chi_at
                .iter()
                .find(|c| c.flexion_deg == a)
                .and_then(|c| c.chi_path_medial)
                .map_or("  –  ".to_string(), |v| format!("{v:5.2}"))
        };
        println!(
            "{:<40}  {:<8}  {:>6}   {} / {} / {}            {}",
            r.id,
            r.status.label(),
            r.max_flexion_deg()
                .map_or("–".into(), |f| format!("{f:.1}°")),
            at(20.0),
            at(60.0),
            at(100.0),
            r.peak_ftf_bw.map_or("–".into(), |f| format!(
                "{f:.2} at {:.0}°",
                r.peak_ftf_flexion_deg.unwrap_or(0.0)
            ))
        );
        if !matches!(r.status, RunStatus::Complete) {
            println!("    {}", r.status.message());
        }
    }
}

/// The medial averages beside Eq. 4.3, with the runs left out.
fn print_averages(outcome: &BatchOutcome) {
    for g in &outcome.averages {
        for d in &g.definitions {
            let label = if g.label.is_empty() {
                String::new()
            } else {
                format!(" [{}]", g.label)
            };
            match &d.cubic {
                Some(c) => println!(
                    "average medial {}{label} of {}: {:.4e}·α³ {:+.4e}·α² {:+.4e}·α {:+.4} (Eq. 4.3: −5.16e−7·α³ + 1.235e−4·α² − 4.113e−3·α + 0.226)",
                    d.definition.tag(),
                    d.included.join(", "),
                    c.c4,
                    c.c3,
                    c.c2,
                    c.c1
                ),
                None => println!(
                    "average medial {}{label}: no run to average",
                    d.definition.tag()
                ),
            }
            for e in &d.excluded {
                println!("    not averaged: {}: {}", e.run, e.reason);
            }
        }
    }
}

fn apply_average_flags(args: &Args, o: &mut kneesim::batch::AverageOptions) {
    o.exclude.extend(args.exclude.iter().cloned());
    if let Some(v) = args.exclude_constant_below {
        o.exclude_constant_below = Some(v);
    }
    if let Some(v) = args.min_flexion_deg {
        o.min_flexion_deg = v;
    }
}
