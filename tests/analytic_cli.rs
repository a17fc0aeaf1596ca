//! End-to-end checks of the analytical-kinetical model through the `kneesim` facade, and of the
//! `analytic` example binary when `cargo test` has built it.
//!
//! Cargo sets `CARGO_BIN_EXE_<name>` only for `[(bin)]` targets, not for examples, so the
//! example is located next to the test executable (`target/<profile>/examples/analytic`);
//! `cargo test` builds examples before running tests. If it is absent (e.g. `cargo test --test
//! analytic_cli` alone builds no examples) the CLI checks are skipped with a message and the
//! library checks still run.

mod example_binaries;

use example_binaries::example_binary;
use std::process::Command;

use kneesim::analytic::{
    AnalyticError, Fekete2013Squat, Force, MonteCarlo, MonteCarloSettings, SquatComparison,
};

/// Values pinned by hand (crates/kneesim-analytic/tools/hand_check.py) at 90°:
/// λ1 = 0.708, λ3 = 0.662, β = −8.189°, γ = 29.97°:
/// Fpt = 0.708·sin29.97°/(0.1475·sin(−8.189°) + 0.11·cos8.189°) = 4.025086,
/// Fq = 0.662·sin60.03°/0.164 = 3.496842, Fpf = 4.941613, Ftf = 4.967573;
/// Mason: Fq = 0.5·0.45·sin45°/0.02422 = 6.568911.
const AT_90: [f64; 5] = [3.496842, 4.025086, 4.941613, 4.967573, 6.568911];

#[test]
fn facade_end_to_end() {
    let c = SquatComparison::default();
    let f = c.fekete.forces(90.0).unwrap();
    let m = c.mason.forces(90.0).unwrap();
    for (got, want) in [f.fq_bw, f.fpt_bw, f.fpf_bw, f.ftf_bw, m.fq_bw]
        .into_iter()
        .zip(AT_90)
    {
        assert!((got - want).abs() < 1e-6, "{got} vs {want}");
    }
    assert!(matches!(
        Fekete2013Squat::default().forces(121.0),
        Err(AnalyticError::FlexionOutOfRange { .. })
    ));
    let mc = MonteCarlo::new(c.fekete.parameters(), MonteCarloSettings::default()).unwrap();
    let r = mc.at(90.0).unwrap();
    for force in Force::ALL {
        assert!(r.band(force).contains(r.nominal.values().get(force)));
    }
    let t = c.table_4_2(90.0).unwrap();
    assert!((t.printed_present_model.fpf - 3.51).abs() < 1e-12);
    assert!((t.fekete.fpf_bw - 4.941613).abs() < 1e-6);
}

#[test]
fn example_csv_table_and_plots() {
    let Some(bin) = example_binary("analytic") else {
        eprintln!("examples/analytic not built (run `cargo test` for the whole package); skipped");
        return;
    };

    // CSV: header prefix, one row per step, values as pinned.
    let out = Command::new(&bin)
        .args(["--csv", "--step", "30", "--samples", "200"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = String::from_utf8(out.stdout).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header[..5],
        ["flexion_deg", "fq_bw", "fpt_bw", "fpf_bw", "ftf_bw"]
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 5);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let row90 = rows.iter().find(|r| r[0] == "90").unwrap();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for (name, want) in [
        ("fq_bw", AT_90[0]),
        ("fpt_bw", AT_90[1]),
        ("fpf_bw", AT_90[2]),
        ("ftf_bw", AT_90[3]),
        ("fq_std_bw", AT_90[4]),
    ] {
        let got: f64 = row90[col(name)].parse().unwrap();
        assert!((got - want).abs() < 1e-5, "{name}: {got} vs {want}");
    }

    // Default: the table has a row every 10° from 0° to 120°.
    let out = Command::new(&bin)
        .args(["--samples", "200"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let table_rows = text
        .lines()
        .filter(|l| {
            l.split('|')
                .next()
                .and_then(|c| c.trim().parse::<f64>().ok())
                .is_some()
        })
        .count();
    assert!(table_rows >= 13, "{text}");

    // Errors exit non-zero.
    let out = Command::new(&bin).args(["--step", "0"]).output().unwrap();
    assert!(!out.status.success());

    // Plots.
    let dir = std::env::temp_dir().join(format!("kneesim-analytic-cli-{}", std::process::id()));
    let out = Command::new(&bin)
        .args(["--samples", "100", "--step", "5", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for name in [
        "fig4_1_net_knee_moment",
        "fig4_2_quadriceps",
        "fig4_3_patellar_tendon",
        "fig4_4_patellofemoral",
        "fig4_5_tibiofemoral",
    ] {
        let png = std::fs::read(dir.join(format!("{name}.png"))).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{name}");
        let svg = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
        assert!(svg.contains("Fig. 4."), "{name}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
