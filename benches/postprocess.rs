//! The post-processor alone: `SlideRollAnalysis::run` (contact tracks, tangential velocities,
//! path arc lengths, flexion by Eq. 3.57 and Grood & Suntay, monotonic descent, χ bins) on a
//! squat recorded in the setup — the coarse default stand-in, default settings, from 20° until
//! it reaches 120° or a health check stops it (at 117.9°, penetration, on the measured build):
//! the partial trajectory is what the squat example re-analyses then (about 40 s of setup; the
//! analysis cost depends on the samples, not the mesh).

use criterion::{Criterion, criterion_group, criterion_main};
use kneesim::design::{ProsthesisDesign, Resolution};
use kneesim::prosthesis::Prosthesis;
use kneesim::slideroll::{SlideRollAnalysis, SlideRollSettings};
use kneesim::squat::{SquatError, SquatSettings, SquatSimulation};

fn postprocess(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temporary directory");
    let g = ProsthesisDesign::multi_radius_primary()
        .generate(Resolution::Coarse)
        .expect("coarse stand-in");
    g.write(dir.path()).expect("write the stand-in");
    let p = Prosthesis::load(&dir.path().join(format!("{}.stl", g.name))).expect("load it");
    let tr = match SquatSimulation::run(&p, &SquatSettings::default(), &mut |_| {}) {
        Ok(run) => run.trajectory,
        Err(SquatError::Unhealthy {
            trajectory,
            problem,
            ..
        }) => {
            eprintln!(
                "postprocess: the coarse squat stopped early ({problem}); using its partial trajectory"
            );
            *trajectory
        }
        Err(e) => panic!("the coarse squat: {e}"),
    };
    let flexion_deg = |s: Option<&kneesim::trajectory::Sample>| {
        s.map_or(f64::NAN, |s| {
            kneesim::trajectory::ForceRow::flexion(s).to_degrees()
        })
    };
    eprintln!(
        "postprocess: {} samples, flexion {:.1}° → {:.1}°",
        tr.samples.len(),
        flexion_deg(tr.samples.first()),
        flexion_deg(tr.samples.last())
    );
    let settings = SlideRollSettings::default();
    let mut group = c.benchmark_group("postprocess");
    group.sample_size(20);
    group.bench_function("slideroll/coarse-default-squat", |b| {
        b.iter(|| SlideRollAnalysis::run(&tr, &settings).expect("χ"))
    });
    group.finish();
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotters backend needs system fonts the machines do not have.
    config = Criterion::default().without_plots();
    targets = postprocess
}
criterion_main!(benches);
