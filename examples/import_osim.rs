//! Writes a kneesim manifest for the knee of an OpenSim model.
//!
//! `cargo run --release --example import_osim -- model.osim [--out prosthesis.toml]`
//!
//! Finds the femur, tibia and patella bodies and their `Smith2018ContactMesh`es, places the
//! meshes at the model's default pose, reads the `Blankevoort1991Ligament` bundles into
//! `[ligaments]`, and writes the manifest (default: `prosthesis.toml` beside the model) that
//! `squat` and `verify` load. A model without a patellar mesh gets a generated dome button.
//! The notes printed (and written in the manifest's header) name every bundle that could not
//! be imported, with the reason, and any contact mesh file that is missing. See
//! `kneesim::osim::KneeImport`.

use std::path::PathBuf;

use clap::Parser;
use kneesim::osim::KneeImport;

#[derive(Parser)]
#[command(about = "Write a kneesim prosthesis manifest for the knee of an OpenSim model")]
struct Args {
    /// The OpenSim model (.osim).
    model: PathBuf,
    /// The manifest to write (default: prosthesis.toml beside the model).
    #[arg(long)]
    out: Option<PathBuf>,
}

fn main() -> std::process::ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            // `{e}`, not `{e:#}`: every OsimError message quotes its cause already.
            eprintln!("import_osim: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run(args: &Args) -> anyhow::Result<()> {
    let knee = KneeImport::read(&args.model)?;
    let out = args.out.clone().unwrap_or_else(|| {
        args.model
            .parent()
            .unwrap_or(std::path::Path::new("."))
            .join("prosthesis.toml")
    });
    knee.write_manifest(&out)?;
    println!("{}: model `{}`", args.model.display(), knee.model);
    for (what, m) in [
        ("femur", Some(&knee.femur)),
        ("tibia", Some(&knee.tibia)),
        ("patella", knee.patella.as_ref()),
    ] {
        match m {
            Some(m) => println!(
                "  {what}: body {}, mesh {} ({}{})",
                m.body,
                m.mesh,
                m.file.display(),
                if m.file_found { "" } else { ", missing" }
            ),
            None => println!("  {what}: none in the model; a dome button will be generated"),
        }
    }
    for n in &knee.notes {
        println!("  {n}");
    }
    println!("wrote {}", out.display());
    Ok(())
}
