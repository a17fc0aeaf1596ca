//! Timing of the whole ingest path on a 1-million-triangle mesh. Ignored by default; run with
//! `cargo test --release -p kneesim-mesh --test perf_million -- --ignored --nocapture`.

mod common;

use std::time::Instant;

use common::{XorShift, consistently_oriented, torus};
use kneesim_mesh::{
    RepairSettings, parse_stl, repair, split_shells, write_stl_ascii, write_stl_binary,
};

#[test]
#[ignore = "timing; run in release"]
fn million_triangles_parse_and_repair() {
    let mut mesh = torus(1000, 500, 40.0, 12.0);
    assert_eq!(mesh.triangle_count(), 1_000_000);
    let volume = mesh.signed_volume();
    let mut rng = XorShift(42);
    let mut flipped = 0;
    for t in &mut mesh.triangles {
        if rng.below(20) == 0 {
            t.swap(1, 2);
            flipped += 1;
        }
    }

    let t = Instant::now();
    let mut bytes = Vec::new();
    write_stl_binary(&mut bytes, &mesh, "perf").unwrap();
    let write_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let doc = parse_stl(&bytes, "perf.stl").unwrap();
    let parse_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let (fixed, report) = repair(&doc.solids[0].mesh, &RepairSettings::default());
    let repair_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let shells = split_shells(&fixed);
    let split_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let closed = fixed.is_closed();
    let closed_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let mut text = Vec::new();
    write_stl_ascii(&mut text, &[("perf", &fixed)]).unwrap();
    let ascii_write_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let adoc = parse_stl(&text, "perf_ascii.stl").unwrap();
    let ascii_parse_s = t.elapsed().as_secs_f64();

    // Unindexed soup (3 M vertices) through the tolerance grid.
    let soup = common::soup(&doc.solids[0].mesh);
    let t = Instant::now();
    let (_, soup_report) = repair(
        &soup,
        &RepairSettings {
            weld_tolerance: 1e-4,
            orient: true,
        },
    );
    let soup_s = t.elapsed().as_secs_f64();
    assert_eq!(soup_report.output_vertices, 500_000);
    eprintln!("repair of 3 M-vertex soup with 1e-4 tolerance: {soup_s:.3} s");

    eprintln!(
        "binary: {} MB, ASCII: {} MB",
        bytes.len() >> 20,
        text.len() >> 20
    );
    eprintln!(
        "write {write_s:.3} s, parse {parse_s:.3} s, repair {repair_s:.3} s, split {split_s:.3} s, \
         is_closed {closed_s:.3} s, ASCII write {ascii_write_s:.3} s, ASCII parse {ascii_parse_s:.3} s"
    );
    eprintln!("{report}");

    assert_eq!(report.flipped_triangles, flipped);
    assert_eq!((report.shells, report.closed_shells), (1, 1));
    assert!(closed && shells.len() == 1);
    assert!(consistently_oriented(&fixed));
    assert!((fixed.signed_volume() - volume).abs() < 1e-4 * volume);
    assert_eq!(adoc.triangle_count(), 1_000_000);
}
