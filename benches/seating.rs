//! Seating (`SeatedPose::seat`: shape casts and distance queries, with the patella's
//! equilibrium tilt) of the shipped default stand-in at 20° of flexion, after cropping its
//! contact surfaces (`ContactSurfaces::new`, benched on its own too).

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use kneesim::prosthesis::{ContactSurfaces, CropSettings, Prosthesis, SeatedPose, SeatingSettings};

fn seating(c: &mut Criterion) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/multi-radius-primary.stl");
    let p = Prosthesis::load(&path).expect("the shipped default stand-in");
    let mut group = c.benchmark_group("seating");
    group.bench_function("crop/multi-radius-primary", |b| {
        b.iter(|| ContactSurfaces::new(&p, &CropSettings::default()))
    });
    let surfaces = ContactSurfaces::new(&p, &CropSettings::default());
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(30));
    group.bench_function("seat/multi-radius-primary/20deg", |b| {
        b.iter(|| SeatedPose::seat(&p, &surfaces, &SeatingSettings::default()).expect("seated"))
    });
    group.finish();
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotters backend needs system fonts the machines do not have.
    config = Criterion::default().without_plots();
    targets = seating
}
criterion_main!(benches);
