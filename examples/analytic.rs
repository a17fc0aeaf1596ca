//! The analytical-kinetical squat model of Fekete 2013 against the standard squat of Mason et
//! al. 2008: a table (default), a CSV (`--csv`), and plots like thesis Figs. 4.1–4.5 (`--out`).
//!
//! ```text
//! cargo run --release --example analytic                  # table 0°–120° every 10° + summaries
//! cargo run --release --example analytic -- --csv         # CSV, one row per degree
//! cargo run --release --example analytic -- --out plots   # also SVG/PNG figures into plots/
//! ```

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Parser;
use kneesim::analytic::{
    FlexionAngle, Force, ForceValues, MonteCarlo, MonteCarloResult, MonteCarloSettings, Parameter,
    Peak, SensitivityAnalysis, SquatComparison, THESIS_TABLE_4_1,
};
use kneesim::plot::{Band, LegendPosition, LineChart, Rgb, Series, SeriesStyle};

/// Closed-form squat forces per body weight: Fekete 2013 (non-standard squat, moving centre of
/// gravity) vs Mason et al. 2008 (standard squat).
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    /// Print a CSV (header `flexion_deg,fq_bw,fpt_bw,fpf_bw,ftf_bw,...`) instead of the table.
    #[arg(long)]
    csv: bool,
    /// Angle step (°); default 10 for the table, 1 for the CSV and the plots.
    #[arg(long)]
    step: Option<f64>,
    /// Also write SVG and PNG plots (thesis Figs. 4.1–4.5) into this directory.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Monte Carlo samples for the 5–95 % bands.
    #[arg(long, default_value_t = 4000)]
    samples: usize,
    /// Monte Carlo seed (the bands are deterministic for a seed).
    #[arg(long, default_value_t = 2013)]
    seed: u64,
    /// Factor on the Table 3.6 SDs: 1 = spread of individual subjects; 0.25 = 1/√16 = standard
    /// error of the 16-subject mean curves.
    #[arg(long, default_value_t = 1.0)]
    sd_scale: f64,
    /// Body weight (N) for the net knee moment plot (Fig. 4.1).
    #[arg(long, default_value_t = 800.0)]
    body_weight_n: f64,
}

/// Everything computed at one angle.
struct Row {
    flexion_deg: f64,
    fekete: kneesim::analytic::Fekete2013Forces,
    mason: kneesim::analytic::Mason2008Forces,
    moment_non_per_bw_m: f64,
    ys_m: f64,
    band: MonteCarloResult,
    linearised_sd: ForceValues,
    delta: Option<kneesim::analytic::Table41Row>,
}

fn main() -> Result<()> {
    let args = Args::parse();
    // Checked before anything is computed or any directory made.
    anyhow::ensure!(
        args.body_weight_n.is_finite() && args.body_weight_n > 0.0,
        "--body-weight-n {}: give a body weight in newtons, finite and > 0 (e.g. 800)",
        args.body_weight_n
    );
    let comparison = SquatComparison::default();
    let mc = MonteCarlo::new(
        comparison.fekete.parameters(),
        MonteCarloSettings {
            samples: args.samples,
            seed: args.seed,
            sd_scale: args.sd_scale,
            ..MonteCarloSettings::default()
        },
    )
    .context("Monte Carlo settings")?;

    let table_step = args.step.unwrap_or(if args.csv { 1.0 } else { 10.0 });
    let rows = evaluate(&comparison, &mc, table_step)?;
    let mut out = String::new();
    if args.csv {
        write_csv(&mut out, &rows)?;
    } else {
        write_table(&mut out, &rows)?;
        write_summaries(&mut out, &comparison, &mc)?;
    }
    std::io::stdout()
        .lock()
        .write_all(out.as_bytes())
        .context("writing to stdout")?;

    if let Some(dir) = &args.out {
        let plot_rows = if table_step == args.step.unwrap_or(1.0) {
            rows
        } else {
            evaluate(&comparison, &mc, args.step.unwrap_or(1.0))?
        };
        let written = write_plots(dir, &plot_rows, args.body_weight_n)?;
        for path in written {
            eprintln!("wrote {}", path.display());
        }
    }
    Ok(())
}

fn evaluate(comparison: &SquatComparison, mc: &MonteCarlo, step_deg: f64) -> Result<Vec<Row>> {
    FlexionAngle::sweep(FlexionAngle::MIN_DEG, FlexionAngle::MAX_DEG, step_deg)?
        .into_iter()
        .map(|angle| {
            let deg = angle.degrees();
            Ok(Row {
                flexion_deg: deg,
                fekete: comparison.fekete.forces(deg)?,
                mason: comparison.mason.forces(deg)?,
                moment_non_per_bw_m: comparison.fekete.net_knee_moment_per_bw_m(deg)?,
                ys_m: comparison.fekete.ys_m(deg)?,
                band: mc.at(deg)?,
                linearised_sd: scaled(
                    SensitivityAnalysis::at(&comparison.fekete, deg)?.linearised_sd,
                    mc.settings().sd_scale,
                ),
                delta: comparison.table_4_1_row(deg).ok(),
            })
        })
        .collect()
}

/// An angle for the CSV: at most 6 decimals, no trailing zeros (`30`, `0.3`).
fn angle_label(deg: f64) -> String {
    let s = format!("{deg:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Linearised SDs for SDs scaled by `scale` (first-order propagation is linear in the SDs).
fn scaled(v: ForceValues, scale: f64) -> ForceValues {
    ForceValues::from_fn(|f| v.get(f) * scale)
}

fn write_csv(out: &mut String, rows: &[Row]) -> Result<()> {
    let mut header = String::from(
        "flexion_deg,fq_bw,fpt_bw,fpf_bw,ftf_bw,fq_std_bw,fpt_std_bw,fpf_std_bw,\
         mn_std_per_bw_m,mk_non_per_bw_m,ys_m",
    );
    for f in Force::ALL {
        let n = f.name();
        write!(header, ",{n}_p05_bw,{n}_p95_bw,{n}_lin_sd_bw")?;
    }
    header.push_str(
        ",mc_accepted_fraction,delta_mn_pct,delta_fq_moving_cog_pct,delta_fq_pct,delta_fpt_pct,\
         delta_fpf_pct",
    );
    writeln!(out, "{header}")?;
    for r in rows {
        let f = &r.fekete;
        let m = &r.mason;
        write!(
            out,
            "{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
            angle_label(r.flexion_deg),
            f.fq_bw,
            f.fpt_bw,
            f.fpf_bw,
            f.ftf_bw,
            m.fq_bw,
            m.fpt_bw,
            m.fpf_bw,
            m.net_moment_per_bw_m,
            r.moment_non_per_bw_m,
            r.ys_m
        )?;
        for force in Force::ALL {
            let b = r.band.band(force);
            write!(
                out,
                ",{:.6},{:.6},{:.6}",
                b.lower,
                b.upper,
                r.linearised_sd.get(force)
            )?;
        }
        write!(out, ",{:.4}", 1.0 - r.band.rejected_fraction())?;
        match &r.delta {
            Some(d) => writeln!(
                out,
                ",{:.3},{:.3},{:.3},{:.3},{:.3}",
                d.net_moment_pct,
                d.mason_with_moving_cog.fq_pct,
                d.fekete_vs_mason.fq_pct,
                d.fekete_vs_mason.fpt_pct,
                d.fekete_vs_mason.fpf_pct
            )?,
            None => writeln!(out, ",,,,,")?,
        }
    }
    Ok(())
}

fn write_table(out: &mut String, rows: &[Row]) -> Result<()> {
    writeln!(
        out,
        "Forces per body weight [BW]. Non-standard squat: Fekete 2013 Eqs. 3.3/3.7/3.9/3.12 with \
         Table 3.6;\nstandard squat: Mason et al. 2008 (Table 2.2). Band: Monte Carlo 5–95 % of \
         the Table 3.6 SDs.\n"
    )?;
    writeln!(
        out,
        "{:>5} | {:>6} {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6} | {:>13} {:>13} {:>13} {:>13}",
        "α[°]",
        "Fq",
        "Fpt",
        "Fpf",
        "Ftf",
        "Fq_std",
        "Fpt_std",
        "Fpf_std",
        "Fq 5–95%",
        "Fpt 5–95%",
        "Fpf 5–95%",
        "Ftf 5–95%"
    )?;
    for r in rows {
        let f = &r.fekete;
        let m = &r.mason;
        let band = |force| {
            let b = r.band.band(force);
            format!("{:.2}–{:.2}", b.lower, b.upper)
        };
        writeln!(
            out,
            "{:>5.0} | {:>6.3} {:>6.3} {:>6.3} {:>6.3} | {:>6.3} {:>7.3} {:>7.3} | {:>13} {:>13} \
             {:>13} {:>13}",
            r.flexion_deg,
            f.fq_bw,
            f.fpt_bw,
            f.fpf_bw,
            f.ftf_bw,
            m.fq_bw,
            m.fpt_bw,
            m.fpf_bw,
            band(Force::Quadriceps),
            band(Force::PatellarTendon),
            band(Force::Patellofemoral),
            band(Force::Tibiofemoral)
        )?;
    }
    Ok(())
}

fn write_summaries(out: &mut String, c: &SquatComparison, mc: &MonteCarlo) -> Result<()> {
    write_table_4_1(out, c)?;
    write_table_4_2(out, c)?;
    write_peaks(out, c)?;
    write_sensitivity(out, c, mc)?;
    writeln!(
        out,
        "\nWhere the thesis's printed tables and figures differ from its equations: \
         crates/kneesim-analytic/DISCREPANCIES.md"
    )?;
    Ok(())
}

/// Table 4.1: the percentage differences between the squats, computed beside the printed ones.
fn write_table_4_1(out: &mut String, c: &SquatComparison) -> Result<()> {
    writeln!(
        out,
        "\nTable 4.1 form, ΔK = (1 − K_non/K_std)·100 [%] — computed (printed in the thesis):"
    )?;
    writeln!(
        out,
        "{:>5} | {:>12} | {:>24} | {:>12} {:>12} {:>12}",
        "α[°]", "ΔM_N", "ΔFq=ΔFpt=ΔFpf Mason+4.1", "ΔFq Fekete", "ΔFpt Fekete", "ΔFpf Fekete"
    )?;
    for printed in THESIS_TABLE_4_1 {
        let r = c.table_4_1_row(printed.flexion_deg)?;
        writeln!(
            out,
            "{:>5.0} | {:>5.1} ({:>4.0}) | {:>12.1} ({:>3.0}/{:>2.0}/{:>2.0}) | {:>5.1} ({:>4.0}) \
             {:>5.1} ({:>4.0}) {:>5.1} ({:>4.0})",
            printed.flexion_deg,
            r.net_moment_pct,
            printed.net_moment_pct,
            r.mason_with_moving_cog.fq_pct,
            printed.fq_pct,
            printed.fpt_pct,
            printed.fpf_pct,
            r.fekete_vs_mason.fq_pct,
            printed.fq_pct,
            r.fekete_vs_mason.fpt_pct,
            printed.fpt_pct,
            r.fekete_vs_mason.fpf_pct,
            printed.fpf_pct
        )?;
    }
    Ok(())
}

/// Table 4.2 at 90°: the present model, Mason et al. and the literature, printed and computed.
fn write_table_4_2(out: &mut String, c: &SquatComparison) -> Result<()> {
    let t = c.table_4_2(90.0)?;
    writeln!(
        out,
        "\nTable 4.2 form at 90° [BW]: Fpf, Fpt, Ftf, Fq (z = (value − literature mean)/SD)"
    )?;
    let row = |label: &str, v: [Option<f64>; 4]| {
        let cells: Vec<String> = v
            .iter()
            .map(|x| x.map_or_else(|| "-".to_string(), |x| format!("{x:.2}")))
            .collect();
        format!(
            "  {label:<34} {:>6} {:>6} {:>6} {:>6}",
            cells[0], cells[1], cells[2], cells[3]
        )
    };
    let all = |v: ForceValues| [Some(v.fpf), Some(v.fpt), Some(v.ftf), Some(v.fq)];
    writeln!(
        out,
        "{}",
        row("present model, printed", all(t.printed_present_model))
    )?;
    writeln!(
        out,
        "{}",
        row("present model, from the equations", all(t.fekete.values()))
    )?;
    writeln!(
        out,
        "{}",
        row("z of the equations' values", all(t.fekete_z))
    )?;
    writeln!(
        out,
        "{}",
        row("z of the printed values", all(t.printed_present_model_z))
    )?;
    writeln!(
        out,
        "{}",
        row(
            "Mason et al. 2008, printed",
            [Some(5.4), Some(4.5), None, Some(7.1)]
        )
    )?;
    writeln!(
        out,
        "{}",
        row(
            "Mason et al. 2008, from Table 2.2",
            [
                Some(t.mason.fpf_bw),
                Some(t.mason.fpt_bw),
                None,
                Some(t.mason.fq_bw)
            ]
        )
    )?;
    writeln!(
        out,
        "{}",
        row("literature mean, printed", all(t.printed_mean))
    )?;
    writeln!(
        out,
        "{}",
        row("literature mean, recomputed", all(t.literature_mean))
    )?;
    writeln!(
        out,
        "{}",
        row("literature SD, recomputed", all(t.literature_sd))
    )?;
    Ok(())
}

/// Peaks of each force over 0°–120° in both squats.
fn write_peaks(out: &mut String, c: &SquatComparison) -> Result<()> {
    writeln!(out, "\nPeaks over 0°–120° (0.1° grid):")?;
    for force in Force::ALL {
        let p = Peak::of_fekete(&c.fekete, force, 0.1)?;
        write!(
            out,
            "  {:<4} non-standard {:.3} BW at {:.1}°",
            force.symbol(),
            p.value_bw,
            p.flexion_deg
        )?;
        match Peak::of_mason(&c.mason, force, 0.1) {
            Ok(p) => writeln!(
                out,
                "; standard {:.3} BW at {:.1}°",
                p.value_bw, p.flexion_deg
            )?,
            Err(_) => writeln!(out, "; standard: none (Mason et al. have no Ftf)")?,
        }
    }
    Ok(())
}

/// Sensitivities and uncertainty bands at 30°, 60°, 90° and 120°.
fn write_sensitivity(out: &mut String, c: &SquatComparison, mc: &MonteCarlo) -> Result<()> {
    writeln!(
        out,
        "\nSensitivity ∂F/∂p·SD_p [BW per 1 SD of p] and uncertainty (linearised ±1 SD; Monte Carlo \
         5–95 %, {} samples, seed {}, SD scale {}):",
        mc.settings().samples,
        mc.settings().seed,
        mc.settings().sd_scale
    )?;
    for deg in [30.0, 60.0, 90.0, 120.0] {
        let s = SensitivityAnalysis::at(&c.fekete, deg)?;
        let b = mc.at(deg)?;
        writeln!(
            out,
            "  α = {deg:.0}° (accepted samples {:.1} %)",
            100.0 * (1.0 - b.rejected_fraction())
        )?;
        write!(out, "    {:<4}", "")?;
        for p in Parameter::ALL {
            write!(out, " {:>8}", p.symbol())?;
        }
        writeln!(
            out,
            " | {:>6} {:>6} | {:>6} {:>13}",
            "F", "lin SD", "median", "5–95 %"
        )?;
        for force in Force::ALL {
            write!(out, "    {:<4}", force.symbol())?;
            for p in Parameter::ALL {
                let e = s.of(p).context("missing parameter")?;
                write!(out, " {:>8.3}", e.per_sd.get(force))?;
            }
            let band = b.band(force);
            writeln!(
                out,
                " | {:>6.3} {:>6.3} | {:>6.3} {:>13}",
                band.nominal,
                s.linearised_sd.get(force) * mc.settings().sd_scale,
                band.median,
                format!("{:.3}–{:.3}", band.lower, band.upper)
            )?;
        }
    }
    Ok(())
}

const FLEXION_AXIS: &str = "Flexion angle [°]";

/// A curve of the rows: (flexion, f(row)).
fn curve(rows: &[Row], f: &dyn Fn(&Row) -> f64) -> Vec<(f64, f64)> {
    rows.iter().map(|r| (r.flexion_deg, f(r))).collect()
}

/// Fig. 4.1: the net knee moment of both models.
fn moment_chart(rows: &[Row], body_weight_n: f64) -> LineChart {
    LineChart::new(
        format!("Fig. 4.1 – Net knee moment (BW = {body_weight_n:.0} N)"),
        FLEXION_AXIS,
        "M [N·m]",
    )
    .with_series(
        Series::new(
            "Standard squat model – without moving COG (Eq. 2.5)",
            curve(rows, &|r: &Row| r.mason.net_moment_per_bw_m * body_weight_n),
        )
        .with_style(SeriesStyle::dashed().with_color(Rgb::palette(1))),
    )
    .with_series(
        Series::new(
            "With the effect of moving COG (Eq. 4.1)",
            curve(rows, &|r: &Row| r.moment_non_per_bw_m * body_weight_n),
        )
        .with_style(SeriesStyle::solid().with_color(Rgb::palette(0))),
    )
}

/// Figs. 4.2–4.5: one force of the non-standard squat with its Monte Carlo band, and the
/// standard squat's where it has one.
fn force_chart(
    rows: &[Row],
    title: &str,
    y: &str,
    force: Force,
    standard: Option<&dyn Fn(&Row) -> f64>,
) -> LineChart {
    let band = Band::new(
        rows.iter()
            .map(|r| {
                let b = r.band.band(force);
                (r.flexion_deg, b.lower, b.upper)
            })
            .collect(),
    )
    .with_label("Fekete 2013, 5–95 % band (Table 3.6 SDs, Monte Carlo; clipped)");
    let mut chart = LineChart::new(title, FLEXION_AXIS, y).with_series(
        Series::new(
            "Fekete 2013 – non-standard squat (Eqs. 3.3–3.12)",
            curve(rows, &|r: &Row| r.fekete.values().get(force)),
        )
        .with_style(
            SeriesStyle::solid()
                .with_color(Rgb::palette(0))
                .with_band(band),
        ),
    );
    if let Some(s) = standard {
        chart = chart.with_series(
            Series::new("Mason et al. 2008 – standard squat", curve(rows, s))
                .with_style(SeriesStyle::dashed().with_color(Rgb::palette(1))),
        );
    }
    // y axis from the nominal curves (the 95 % quantile reaches ~45 BW at 120°, which would
    // flatten them); the band is clipped at the top.
    let peak = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold(0.0_f64, f64::max);
    chart.y_range = Some((0.0, (1.35 * peak / 2.0).ceil().max(4.0) * 2.0));
    chart
}

fn write_plots(dir: &Path, rows: &[Row], body_weight_n: f64) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut charts = vec![
        ("fig4_1_net_knee_moment", moment_chart(rows, body_weight_n)),
        (
            "fig4_2_quadriceps",
            force_chart(
                rows,
                "Fig. 4.2 – Quadriceps tendon force",
                "Fq/BW [-]",
                Force::Quadriceps,
                Some(&|r: &Row| r.mason.fq_bw),
            ),
        ),
        (
            "fig4_3_patellar_tendon",
            force_chart(
                rows,
                "Fig. 4.3 – Patellar tendon force",
                "Fpt/BW [-]",
                Force::PatellarTendon,
                Some(&|r: &Row| r.mason.fpt_bw),
            ),
        ),
        (
            "fig4_4_patellofemoral",
            force_chart(
                rows,
                "Fig. 4.4 – Patellofemoral compression force",
                "Fpf/BW [-]",
                Force::Patellofemoral,
                Some(&|r: &Row| r.mason.fpf_bw),
            ),
        ),
        (
            "fig4_5_tibiofemoral",
            force_chart(
                rows,
                "Fig. 4.5 – Tibiofemoral compression force",
                "Ftf/BW [-]",
                Force::Tibiofemoral,
                None,
            ),
        ),
    ];
    let mut written = Vec::new();
    for (name, chart) in &mut charts {
        chart.legend = LegendPosition::UpperLeft;
        chart.x_range = Some((0.0, 120.0));
        let svg = dir.join(format!("{name}.svg"));
        chart
            .write_svg(&svg)
            .with_context(|| format!("writing {}", svg.display()))?;
        let png = dir.join(format!("{name}.png"));
        chart
            .write_png(&png)
            .with_context(|| format!("writing {}", png.display()))?;
        written.extend([svg, png]);
    }
    Ok(written)
}
