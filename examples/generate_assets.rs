//! Regenerates the shipped parametric prostheses in `assets/` (binary STL + sidecar TOML).
//!
//! `cargo run --release --example generate_assets [-- --resolution coarse|shipped|scan] (--out DIR)`

use std::path::PathBuf;

use anyhow::Context;
use clap::{Parser, ValueEnum};
use kneesim::design::{ProsthesisDesign, Resolution};

#[derive(Clone, Copy, ValueEnum)]
enum Res {
    Coarse,
    Shipped,
    Scan,
}

#[derive(Parser)]
#[command(about = "Generate the five parametric stand-in prostheses")]
struct Args {
    /// Triangulation density.
    #[arg(long, value_enum, default_value = "shipped")]
    resolution: Res,
    /// Output directory (default: the repository's assets/).
    #[arg(long)]
    out: Option<PathBuf>,
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let out = args
        .out
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets"));
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let resolution = match args.resolution {
        Res::Coarse => Resolution::Coarse,
        Res::Shipped => Resolution::Shipped,
        Res::Scan => Resolution::Scan,
    };
    for design in ProsthesisDesign::shipped() {
        let g = design
            .generate(resolution)
            .with_context(|| format!("generating {}", design.name))?;
        g.write(&out)
            .with_context(|| format!("writing {}", design.name))?;
        let count =
            |v: &[kneesim::mesh::SurfaceMesh]| v.iter().map(|m| m.triangle_count()).sum::<usize>();
        println!(
            "{:<26} femur {:>6} tibia {:>6} patella {:>5} triangles -> {}",
            g.name,
            count(&g.femur),
            count(&g.tibia),
            count(&g.patella),
            out.join(format!("{}.stl", g.name)).display()
        );
    }
    Ok(())
}
