//! The ligament bundles' cost per step: `LigamentSet::evaluate` (paths, lengths, lengthening
//! speeds, tensions and point loads) for the default stand-in's 4 bundles (two-bundle PCL and
//! the collaterals, straight) and for 152 bundles (an OpenSim-JAM-sized set: the 4 repeated
//! 38 times with jittered attachments), straight and with every bundle over a wrap cylinder
//! or a wrap ellipsoid, at the seated pose with the bodies moving.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use kneesim::ligament::{
    BodyMotion, KneeBody, KneeKinematics, LigamentSet, WrapHints, WrapQuadrant, WrapShape,
    WrapSurface,
};
use kneesim::prosthesis::{ContactSurfaces, CropSettings, Prosthesis, SeatedPose, SeatingSettings};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// The default stand-in's bundles at its seated pose, and that pose with the bodies moving
/// (femur turning at 1 rad/s, the others still).
fn default_set() -> (LigamentSet, KneeKinematics) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/multi-radius-primary.toml");
    let p = Prosthesis::load(&path).expect("the shipped default stand-in");
    let surfaces = ContactSurfaces::new(&p, &CropSettings::default());
    let seated = SeatedPose::seat(&p, &surfaces, &SeatingSettings::default()).expect("seated");
    let mut knee = KneeKinematics::at_rest(seated.femur, seated.tibia, seated.patella);
    knee.bodies[0] = BodyMotion {
        angular_velocity_rad_s: Vector3::new(1.0, 0.0, 0.0),
        ..knee.bodies[0]
    };
    (p.ligaments.at_reference(&knee), knee)
}

/// `copies` of each bundle, attachments moved by up to ±1 mm (deterministic).
fn repeated(set: &LigamentSet, copies: usize) -> LigamentSet {
    let mut out = LigamentSet::default();
    let mut state = 12345u64;
    let mut jitter = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2e-3
    };
    for b in &set.bundles {
        for _ in 0..copies {
            let mut c = b.clone();
            for p in &mut c.path {
                p.location_m += Vector3::new(jitter(), jitter(), jitter());
            }
            c.law.linear_stiffness_n /= copies as f64;
            out.bundles.push(c);
        }
    }
    out
}

/// Every bundle over `shape` on the tibia behind the joint, centred `medial_m` medial of the
/// origin (along −x), its frame's z axis medio-lateral (it wraps some of the collaterals'
/// copies and is missed by the rest).
fn wrapped(set: &LigamentSet, shape: WrapShape, medial_m: f64) -> LigamentSet {
    let mut out = set.clone();
    out.wrap_surfaces.push(WrapSurface {
        name: "posterior".into(),
        body: KneeBody::Tibia,
        frame: Isometry3::from_parts(
            Translation3::new(-medial_m, -0.005, -0.02),
            UnitQuaternion::rotation_between(&Vector3::z(), &Vector3::x()).expect("a turn"),
        ),
        shape,
        quadrant: WrapQuadrant::All,
    });
    for b in &mut out.bundles {
        b.wraps.push(0);
    }
    out
}

fn ligaments(c: &mut Criterion) {
    let (four, knee) = default_set();
    let many = repeated(&four, 38);
    let mut group = c.benchmark_group("ligaments");
    for (name, set) in [
        ("evaluate/4-straight", four.clone()),
        ("evaluate/152-straight", many.clone()),
        (
            "evaluate/152-cylinder",
            wrapped(&many, WrapShape::Cylinder { radius_m: 0.01 }, 0.0),
        ),
        // An ellipsoid about the cylinder's axis, short enough that the bundles' ends lie off
        // its principal planes: their paths are three-dimensional geodesics.
        (
            "evaluate/152-ellipsoid",
            wrapped(
                &many,
                WrapShape::Ellipsoid {
                    radii_m: [0.011, 0.013, 0.03],
                },
                0.03,
            ),
        ),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| set.evaluate(std::hint::black_box(&knee)))
        });
    }
    // The squat's case: consecutive steps, the femur turning 0.25 mrad (1 rad/s × 0.25 ms)
    // each, the ellipsoid geodesics started cold (from the planar path) or from the last
    // step's paths (`evaluate_from`, as the squat does).
    let ellipsoid = wrapped(
        &many,
        WrapShape::Ellipsoid {
            radii_m: [0.011, 0.013, 0.03],
        },
        0.03,
    );
    let steps: Vec<KneeKinematics> = (0..200)
        .map(|i| {
            let mut k = knee;
            let turn = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 2.5e-4 * i as f64);
            k.bodies[0].pose = Isometry3::from_parts(
                k.bodies[0].pose.translation,
                turn * k.bodies[0].pose.rotation,
            );
            k
        })
        .collect();
    group.bench_function("steps/152-ellipsoid-cold", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % steps.len();
            ellipsoid.evaluate(std::hint::black_box(&steps[i]))
        })
    });
    group.bench_function("steps/152-ellipsoid-warm", |b| {
        let mut i = 0;
        let mut hints = WrapHints::default();
        b.iter(|| {
            i = (i + 1) % steps.len();
            ellipsoid.evaluate_from(std::hint::black_box(&steps[i]), &mut hints)
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    // Plots need fonts this machine may not have; the numbers are what BENCHMARKS.md quotes.
    config = Criterion::default().without_plots();
    targets = ligaments
}
criterion_main!(benches);
