//! How χ depends on the bin width and the smoothing window, on a recorded trajectory.
//!
//! `cargo run --release -p kneesim-slideroll --example bin_width_study -- TRAJECTORY.json
//! [--widths 1,2,5,10] [--smoothing-s 0,0.00625,0.025,0.05]`
//!
//! For every (bin width, smoothing half-window in s) it prints, per compartment and definition: the
//! bins with a value, the median |difference| between neighbouring bins (roughness), the bins
//! outside [−1, 2], the value at 30°, 50°, 70°, 90° and 110°, and χ of the whole descent (one
//! bin: the ratio of the total arc lengths).

use std::path::PathBuf;

use anyhow::{Context, bail};
use kneesim_anatomy::Compartment;
use kneesim_slideroll::{ChiTable, SlideRollAnalysis, SlideRollSettings};
use kneesim_trajectory::Trajectory;

fn list(s: &str) -> anyhow::Result<Vec<f64>> {
    s.split(',')
        .map(|x| {
            x.trim()
                .parse::<f64>()
                .with_context(|| format!("not a number: {x:?}"))
        })
        .collect()
}

fn stats(t: &ChiTable, c: Compartment, path: bool) -> String {
    let vals: Vec<(f64, Option<f64>)> = t
        .bins
        .iter()
        .map(|b| {
            let cb = b.compartment(c);
            (b.flexion_deg, if path { cb.chi_path } else { cb.chi })
        })
        .collect();
    let defined: Vec<f64> = vals.iter().filter_map(|v| v.1).collect();
    let mut diffs: Vec<f64> = defined.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    diffs.sort_by(f64::total_cmp);
    let rough = diffs.get(diffs.len() / 2).copied().unwrap_or(f64::NAN);
    let out = defined
        .iter()
        .filter(|v| !(-1.0..=2.0).contains(*v))
        .count();
    let at: Vec<String> = [30.0, 50.0, 70.0, 90.0, 110.0]
        .iter()
        .map(|&a| {
            match t.at(a).and_then(|b| {
                let cb = b.compartment(c);
                if path { cb.chi_path } else { cb.chi }
            }) {
                Some(v) => format!("{v:6.2}"),
                None => "     –".into(),
            }
        })
        .collect();
    format!(
        "{:>3}/{:<3} rough {rough:5.3} out {out:2} [{}]",
        defined.len(),
        vals.len(),
        at.join(" ")
    )
}

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let mut path: Option<PathBuf> = None;
    let (mut widths, mut smoothing) = (vec![1.0, 2.0, 5.0, 10.0], vec![0.0, 0.00625, 0.025, 0.05]);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--widths" => widths = list(&args.next().context("--widths needs a list")?)?,
            "--smoothing-s" => {
                smoothing = list(&args.next().context("--smoothing-s needs a list")?)?
            }
            _ if path.is_none() => path = Some(a.into()),
            _ => bail!("unexpected argument {a:?}"),
        }
    }
    let Some(path) = path else {
        bail!(
            "usage: bin_width_study TRAJECTORY.json [--widths 1,2,5,10] [--smoothing-s 0,0.00625,0.025,0.05]"
        )
    };
    let tr = Trajectory::read_json(&path).with_context(|| format!("reading {}", path.display()))?;
    println!(
        "{}: {} samples; per compartment: bins with a value/bins, median |Δχ| of neighbouring bins, bins outside [−1, 2], χ at 30/50/70/90/110°",
        tr.prosthesis,
        tr.samples.len()
    );
    for &n in &smoothing {
        if !(n >= 0.0 && n.is_finite()) {
            bail!("a smoothing half-width must be finite and ≥ 0 s (got {n})");
        }
        let settings = SlideRollSettings {
            smoothing_half_window_s: n,
            ..SlideRollSettings::default()
        };
        let a = SlideRollAnalysis::run(&tr, &settings)?;
        let whole = a.table_for_width(1000.0)?;
        let w = |c: Compartment, path: bool| {
            whole.bins.first().and_then(|b| {
                let cb = b.compartment(c);
                if path { cb.chi_path } else { cb.chi }
            })
        };
        println!(
            "smoothing ±{n} s: whole descent χ_path medial {:?} lateral {:?}, thesis χ medial {:?} lateral {:?}",
            w(Compartment::Medial, true),
            w(Compartment::Lateral, true),
            w(Compartment::Medial, false),
            w(Compartment::Lateral, false)
        );
        for t in a.bin_width_study(&widths)? {
            println!(
                "  {:>4}° | χ_path medial {} | lateral {} | thesis medial {} | lateral {}",
                t.bin_width_deg,
                stats(&t, Compartment::Medial, true),
                stats(&t, Compartment::Lateral, true),
                stats(&t, Compartment::Medial, false),
                stats(&t, Compartment::Lateral, false)
            );
        }
    }
    Ok(())
}
