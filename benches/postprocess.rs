//! The post-processor alone: `SlideRollAnalysis::run` (contact tracks, tangential velocities,
//! path arc lengths, flexion by Eq. 3.57 and Grood & Suntay, monotonic descent, χ bins) on a
//! whole squat recorded in the setup — the coarse default stand-in, default settings,
//! 20°→120° (about 20 s of setup; the analysis cost depends on the samples, not the mesh).

use criterion::{Criterion, criterion_group, criterion_main};
use kneesim::design::{ProsthesisDesign, Resolution};
use kneesim::prosthesis::Prosthesis;
use kneesim::slideroll::{Settings, SlideRollAnalysis};
use kneesim::squat::{SquatSettings, SquatSimulation};

fn postprocess(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temporary directory");
    let g = ProsthesisDesign::multi_radius_primary()
        .generate(Resolution::Coarse)
        .expect("coarse stand-in");
    g.write(dir.path()).expect("write the stand-in");
    let p = Prosthesis::load(&dir.path().join(format!("{}.stl", g.name))).expect("load it");
    let run = SquatSimulation::run(&p, &SquatSettings::default(), &mut |_| {})
        .unwrap_or_else(|e| panic!("the coarse squat: {e}"));
    let tr = run.trajectory;
    eprintln!(
        "postprocess: {} samples, flexion {:.1}° → {:.1}°",
        tr.samples.len(),
        run.summary.flexion_range_deg[0],
        run.summary.flexion_range_deg[1]
    );
    let settings = Settings::default();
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
