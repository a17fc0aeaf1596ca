//! Seating (`SeatedPose::seat`: shape casts and distance queries, with the patella's
//! equilibrium tilt) at 20° of flexion of the shipped default stand-in and of the CAMS implant
//! (`tests/assets/cams/`, 37k triangles, imported from its `.osim` as `import_osim` does), after
//! cropping their contact surfaces (`ContactSurfaces::new`, benched on its own too).

use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use kneesim::osim::KneeImport;
use kneesim::prosthesis::{ContactSurfaces, CropSettings, Prosthesis, SeatedPose, SeatingSettings};

/// The CAMS model imported into a manifest in a temporary directory, loaded.
fn cams() -> (Prosthesis, tempfile::TempDir) {
    let osim = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/assets/cams/cams_Mplus_right_contact.osim");
    let knee = KneeImport::read(&osim).expect("the CAMS model imports");
    let dir = tempfile::tempdir().expect("a temporary directory");
    let manifest = dir.path().join("cams.toml");
    knee.write_manifest(&manifest).expect("the CAMS manifest");
    let p = Prosthesis::load(&manifest).expect("the CAMS manifest loads");
    (p, dir)
}

fn seating(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/multi-radius-primary.stl");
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
    let (cams, _dir) = cams();
    let surfaces = ContactSurfaces::new(&cams, &CropSettings::default());
    group.bench_function("seat/cams/20deg", |b| {
        b.iter(|| SeatedPose::seat(&cams, &surfaces, &SeatingSettings::default()).expect("seated"))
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
