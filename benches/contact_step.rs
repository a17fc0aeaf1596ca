//! One whole physics step (`SquatWorld::step`: forces, contact detection, solver, integration)
//! of the loaded, seated default stand-in at 20°, 60° and 100° of flexion, for femoral
//! components of about 5k, 20k, 80k and 320k triangles, for every contact model.
//!
//! Bench ids: `contact_step/<model>/<tessellation>/<flexion>deg` (wall time), or
//! `contact_step/cpu/<model>/…` with `KNEESIM_BENCH_CLOCK=cpu` (the thread's CPU time). The knee is seated and
//! loaded once per flexion on the 5k tessellation (see `support::SEATING_EDGE_M`); every
//! tessellation starts from those poses. Each timed run of steps starts from a fresh world at the
//! loaded pose (settled for a few untimed steps) and is at most `CHUNK_STEPS` long, so the
//! knee, which no controller holds here, stays where it was loaded.

mod support;

use std::time::Duration;

use criterion::{BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main};
use support::{BenchProsthesis, Clock, FLEXIONS_DEG, LoadedKnee, SEATING_EDGE_M, TESSELLATIONS};

/// Untimed steps at full load on each fresh world before timing.
const SETTLE_STEPS: usize = 3;

/// Longest timed run of steps on one world.
const CHUNK_STEPS: u64 = 25;

fn contact_step(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temporary directory");
    let clock = Clock::from_env();
    for (model, settings) in support::contact_models() {
        let seating = BenchProsthesis::generate(SEATING_EDGE_M, &dir.path().join("seating"))
            .expect("seating tessellation");
        let loaded: Vec<LoadedKnee> = FLEXIONS_DEG
            .iter()
            .map(|&f| LoadedKnee::new(&seating, &settings, f).expect("loaded knee"))
            .collect();
        let mut group = c.benchmark_group(format!("contact_step/{}{model}", clock.id_prefix()));
        group.sampling_mode(SamplingMode::Flat);
        for (name, edge_m) in TESSELLATIONS {
            let p =
                BenchProsthesis::generate(edge_m, &dir.path().join(name)).expect("tessellation");
            if edge_m < 1e-3 {
                group.sample_size(10);
                group.warm_up_time(Duration::from_secs(1));
            } else {
                group.sample_size(20);
                group.warm_up_time(Duration::from_secs(2));
            }
            for knee in &loaded {
                eprintln!(
                    "contact_step/{model}/{name}: femur {} triangles, tibia+patella {}, colliders {}; flexion {:.1}° seated, {:.1}° loaded",
                    p.femur_triangles,
                    p.other_triangles,
                    p.surfaces.triangle_count(),
                    knee.flexion_deg[0],
                    knee.flexion_deg[1]
                );
                let id = BenchmarkId::new(name, format!("{:.0}deg", knee.flexion_deg[0]));
                group.bench_function(id, |b| {
                    b.iter_custom(|iters| {
                        let mut spent = Duration::ZERO;
                        let mut left = iters;
                        while left > 0 {
                            let n = left.min(CHUNK_STEPS);
                            let mut world = knee
                                .world(&p, &settings, SETTLE_STEPS)
                                .expect("world at the loaded pose");
                            let t = clock.now();
                            for _ in 0..n {
                                world.step(knee.load_n);
                            }
                            spent += clock.now() - t;
                            left -= n;
                        }
                        spent
                    })
                });
            }
        }
        group.finish();
    }
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotters backend needs system fonts the machines do not have.
    config = Criterion::default().without_plots();
    targets = contact_step
}
criterion_main!(benches);
