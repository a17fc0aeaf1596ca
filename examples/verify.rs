//! Loads a prosthesis, seats it and checks the multibody model, in the spirit of MSC.ADAMS's
//! MODEL VERIFY: degrees of freedom, unconstrained or massless bodies, initial penetration and
//! missing contacts. Prints what the loader repaired and the landmarks it used.
//!
//! `cargo run --release --example verify -- [prosthesis.stl | prosthesis.toml] [--flexion-deg 20]`

use std::path::PathBuf;

use anyhow::Context;
use clap::Parser;
use kneesim::prosthesis::{
    ContactSurfaces, CropSettings, ModelCheck, MultibodyLayout, Prosthesis, SeatedPose,
    SeatingSettings,
};

#[derive(Parser)]
#[command(about = "Load, seat and verify a knee prosthesis model")]
struct Args {
    /// Prosthesis STL or TOML manifest; default: the shipped default.
    input: Option<PathBuf>,
    /// Flexion of the seated pose (°).
    #[arg(long, default_value_t = 20.0)]
    flexion_deg: f64,
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let input = args.input.unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("assets")
            .join("multi-radius-primary.stl")
    });
    let t_load = std::time::Instant::now();
    let p = Prosthesis::load(&input).with_context(|| format!("loading {}", input.display()))?;
    println!(
        "{} ({:?} knee), {} triangles, loaded in {:.2} s",
        p.name,
        p.side,
        p.triangle_count(),
        t_load.elapsed().as_secs_f64()
    );
    if p.patella.generated.is_some() {
        println!("  patella  {}", p.patella.origin());
    }
    for (kind, r) in p.repairs() {
        if p.component(kind).generated.is_none() {
            println!("  {:<8} {r}", kind.name());
        }
    }
    // At once, on stderr: seating an upside-down part usually fails before the check below.
    for w in &p.warnings {
        eprintln!("warning: {w}");
    }
    print_landmarks(&p);
    let surfaces = ContactSurfaces::new(&p, &CropSettings::default());
    let t_seat = std::time::Instant::now();
    let seated = SeatedPose::seat(
        &p,
        &surfaces,
        &SeatingSettings {
            flexion_deg: args.flexion_deg,
            ..Default::default()
        },
    )?;
    println!(
        "seated at {:.1}° in {:.2} s: gaps medial {:.4} mm, lateral {:.4} mm, patella {:.4} mm; tendon {:.2} mm; tibia tilted {:.2}°",
        seated.flexion.to_degrees(),
        t_seat.elapsed().as_secs_f64(),
        seated.compartment_gaps[0] * 1e3,
        seated.compartment_gaps[1] * 1e3,
        seated.patella_gap * 1e3,
        seated.tendon_length * 1e3,
        seated.tibia_tilt.to_degrees()
    );
    let layout = MultibodyLayout::thesis(
        &p.anthropometry,
        false,
        !surfaces.tibia_intercondylar.is_empty(),
    );
    let check = ModelCheck::verify(&p, &layout, &surfaces, &seated, 1e-5)?;
    print!("{check}");
    anyhow::ensure!(check.is_ok(), "the model has problems (see above)");
    Ok(())
}

/// The landmarks the squat uses (mm, model frame).
fn print_landmarks(p: &Prosthesis) {
    let mm = |v: nalgebra::Point3<f64>| {
        format!(
            "({:7.2}, {:7.2}, {:7.2}) mm",
            v.x * 1e3,
            v.y * 1e3,
            v.z * 1e3
        )
    };
    let lm = &p.landmarks;
    println!("landmarks (model frame):");
    for (name, v) in [
        ("knee centre", lm.femur.knee_centre()),
        ("medial condyle", lm.femur.medial_condyle),
        ("lateral condyle", lm.femur.lateral_condyle),
        ("trochlear groove", lm.femur.trochlear_groove),
        ("medial dwell point", lm.tibia.medial_dwell),
        ("lateral dwell point", lm.tibia.lateral_dwell),
        ("tibial tuberosity", lm.tibia.tuberosity),
        ("patellar dome apex", lm.patella.dome_apex),
        ("hip", lm.femur.hip),
        ("ankle", lm.tibia.ankle),
    ] {
        println!("  {name:<20} {}", mm(v));
    }
}
