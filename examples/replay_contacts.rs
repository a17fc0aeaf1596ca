//! Replays the compliant contacts along a recorded squat, without rapier: the three
//! `CompliantContacts` evaluated at the recorded femur, tibia and patella states of every
//! `solver.contact_update_steps()`-th sample, as the squat evaluates them, with the run's own
//! settings. Prints the culling work (`CullStatistics`) and the time per update.
//!
//! `cargo run --release --example replay_contacts -- RUN_DIR [--prosthesis P] [--updates N] [--sliding]`
//!
//! The work is deterministic, so on a machine whose timings are noisy it can be counted instead
//! of timed: `valgrind --tool=callgrind --cache-sim=yes --toggle-collect='*replay_updates*'
//! target/release/examples/replay_contacts RUN_DIR --updates 300` gives the instructions and
//! the simulated cache misses of the replay alone (`BENCHMARKS.md`).

mod recorded;

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use kneesim::squat::CompliantContacts;
use kneesim::trajectory::BodyState;

#[derive(Parser)]
#[command(about = "Replay a recorded squat's compliant contacts without rapier")]
struct Args {
    /// Directory of a finished run (its `trajectory.json`).
    run: PathBuf,
    /// The prosthesis the run simulated (STL or manifest; default: the shipped default).
    #[arg(long)]
    prosthesis: Option<PathBuf>,
    /// Replay at most this many contact updates (default: the whole squat).
    #[arg(long)]
    updates: Option<usize>,
    /// Also add every update to the sliding record (the wear record), as the squat does.
    #[arg(long)]
    sliding: bool,
}

/// Evaluates the contacts at each of `states`; the time spent (s).
#[inline(never)]
fn replay_updates(
    contacts: &mut CompliantContacts,
    states: &[[BodyState; 3]],
    interval_s: Option<f64>,
) -> f64 {
    let start = Instant::now();
    for [femur, tibia, patella] in states {
        std::hint::black_box(contacts.evaluate(femur, tibia, patella, None, interval_s));
    }
    start.elapsed().as_secs_f64()
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let run = recorded::load(&args.run, args.prosthesis)?;
    let mut contacts = run.contacts()?;
    let states: Vec<[BodyState; 3]> = run
        .states()
        .step_by(run.settings.solver.contact_update_steps())
        .take(args.updates.unwrap_or(usize::MAX))
        .map(|(_, s)| s)
        .collect();
    anyhow::ensure!(
        !states.is_empty(),
        "{} holds no samples",
        args.run.display()
    );
    let interval_s = args
        .sliding
        .then(|| run.settings.solver.contact_update_interval_s);
    let seconds = replay_updates(&mut contacts, &states, interval_s);
    let s = contacts.statistics();
    let per = |n: usize| n as f64 / states.len() as f64;
    println!(
        "{} contact updates of {}: {:.0} µs per update; per update {:.3} candidate rebuilds testing {:.0} elements, {:.0} rechecks, {:.0} active elements evaluated, {:.0} loaded",
        states.len(),
        run.trajectory.prosthesis,
        seconds * 1e6 / states.len() as f64,
        per(s.candidate_rebuilds),
        per(s.candidate_tests),
        per(s.rechecks),
        per(s.evaluated),
        per(s.loaded)
    );
    Ok(())
}
