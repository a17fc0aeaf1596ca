//! A whole squat of the shipped default stand-in with the default settings and each contact
//! model (seating, load ramp, settle, controlled descent 20°→120°, recording and health checks
//! every step): about a minute in a release build on an idle core, so ten samples of one squat
//! each (plus one warm-up squat) make this bench take about 11 minutes per contact model. The
//! µs per step of each run are printed from its `RunSummary`. Bench id
//! `squat/<model>/multi-radius-primary/20-120deg` (wall time), or `squat/cpu/<model>/…` with
//! `KNEESIM_BENCH_CLOCK=cpu` (the thread's CPU time). `KNEESIM_BENCH_SQUAT_S=60` measures for
//! 60 s instead of 600 (about 50 squats with the elastic foundation).

mod support;

use std::time::Duration;

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use kneesim::prosthesis::Prosthesis;
use kneesim::squat::SquatSimulation;

fn squat(c: &mut Criterion) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/multi-radius-primary.stl");
    let p = Prosthesis::load(&path).expect("the shipped default stand-in");
    let clock = support::Clock::from_env();
    let mut group = c.benchmark_group(match clock {
        support::Clock::Wall => "squat",
        support::Clock::ThreadCpu => "squat/cpu",
    });
    group.sample_size(10);
    group.sampling_mode(SamplingMode::Flat);
    group.warm_up_time(Duration::from_millis(1));
    // KNEESIM_BENCH_SQUAT_S: a shorter measurement (s) for a before/after comparison.
    let seconds = std::env::var("KNEESIM_BENCH_SQUAT_S")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(600);
    group.measurement_time(Duration::from_secs(seconds));
    for (model, settings) in support::contact_models() {
        group.bench_function(format!("{model}/multi-radius-primary/20-120deg"), |b| {
        b.iter_custom(|iters| {
            let t = clock.now();
            for _ in 0..iters {
                let run = SquatSimulation::run(&p, &settings, &mut |_| {}).expect("the default squat completes");
                let s = &run.summary;
                eprintln!(
                    "squat/{model}: {} steps, {:.1} s simulation + {:.1} s seating, {:.0} µs per step, flexion {:.1}° → {:.1}°",
                    s.steps,
                    s.wall_time_s,
                    s.seating_time_s,
                    s.wall_time_s * 1e6 / s.steps.max(1) as f64,
                    s.flexion_range_deg[0],
                    s.flexion_range_deg[1]
                );
            }
            clock.now() - t
        })
    });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotters backend needs system fonts the machines do not have.
    config = Criterion::default().without_plots();
    targets = squat
}
criterion_main!(benches);
