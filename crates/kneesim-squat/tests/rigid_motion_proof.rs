//! χ through the real pipeline under a uniform rigid motion of the whole scene. The slipping
//! cylinder of `slip_proof` (R = 30 mm, ωR = 50 mm/s, axis at v = 25 mm/s over the block:
//! χ_path = 0.5) and the spinning condyle of `spinning_proof` are simulated again with the
//! block or cup, the carriage and the cylinder all given a common velocity w (Galilean: the
//! contact mechanics are the same).
//!
//! χ_path, from the contact paths in each body's own frame, is unchanged. The thesis χ =
//! (ΔsT − ΔsF)/ΔsT integrates the material velocities at the contact along the tangent e_C of
//! the contact path in the world: ΔsT = ∫w·e_C dt and ΔsF − ΔsT = ∫u·e_C dt, u = (ωR − v)·ẑ
//! the sliding velocity (femoral material relative to tibial, anterior). So
//! χ = −(u·e_C)/(w·e_C): any value, depending on the frame; undefined when w·e_C = 0 (the tibia
//! at rest, or moving along the contact normal). e_C is the direction of the world path, w + (0, 0, −v)
//! in the tangent plane, oriented posteriorly.

mod common;

use common::{DrivenScene, Tibia, path_bins};
use kneesim_slideroll::{CompartmentBin, SlideRollAnalysis, SlideRollSettings};
use kneesim_trajectory::Trajectory;
use nalgebra::Vector3;

/// The tangent e_C from 5 mm chords of the world contact path: the default 0.5 mm chord spans
/// only a few facets' sawtooth (±0.13 mm), which biases the direction when the path is not
/// along the sawtooth (w with an x component: thesis χ 0.40 instead of 0.25).
fn analyse(tr: &Trajectory, bin_width_deg: f64) -> SlideRollAnalysis {
    SlideRollAnalysis::run(
        tr,
        &SlideRollSettings {
            bin_width_deg,
            tangent_chord: 5e-3,
            ..SlideRollSettings::unsmoothed()
        },
    )
    .unwrap()
}

/// The whole run as one bin (which it fills only partly, so no coverage is asked of it).
fn whole_run(tr: &Trajectory) -> CompartmentBin {
    let settings = SlideRollSettings {
        bin_width_deg: 360.0,
        tangent_chord: 5e-3,
        min_bin_coverage: 0.0,
        ..SlideRollSettings::unsmoothed()
    };
    SlideRollAnalysis::run(tr, &settings).unwrap().table.bins[0].medial
}

/// The thesis χ expected for sliding velocity `u` and frame velocity `w` (contact normal +y,
/// world path velocity `path`), `None` if w·e = 0.
fn thesis_chi(u: Vector3<f64>, w: Vector3<f64>, path: Vector3<f64>) -> Option<f64> {
    let t = Vector3::new(path.x, 0.0, path.z);
    let e = t.try_normalize(1e-12).unwrap_or(-Vector3::z());
    let e = if e.z > 0.0 { -e } else { e };
    let we = w.dot(&e);
    (we.abs() > 1e-9).then(|| -u.dot(&e) / we)
}

fn slipping(w: Vector3<f64>) -> DrivenScene {
    DrivenScene {
        r: 0.03,
        facets: 720,
        tibia: Tibia::Block,
        spin: 0.05 / 0.03,
        axis_speed: 0.025,
        frame_velocity: w,
        friction: 0.5,
        steps: 1000,
    }
}

#[test]
fn chi_path_is_frame_invariant_and_the_thesis_chi_is_not() {
    let base = slipping(Vector3::zeros());
    let base_bins = path_bins(&analyse(&base.run(), 10.0), 20.0, 110.0);
    assert!(base_bins.len() >= 8);
    let u = Vector3::new(0.0, 0.0, 0.05 - 0.025);
    let mut table = Vec::new();
    // Frame velocities, and the tolerance on the thesis χ (whole run, per 10° bin). With w
    // along x the tangent e_C tilts medio-laterally, and the force-weighted contact point
    // jumps along the 40 mm contact line (the solver's load distribution along a line contact
    // is arbitrary): the chords of the world path pick that up, so that case is approximate.
    for (w, tol_run, tol_bin) in [
        (Vector3::new(0.0, 0.0, -0.05), 0.01, 0.03),
        (Vector3::new(0.0, 0.0, -0.1), 0.01, 0.03),
        (Vector3::new(0.0, 0.0, 0.0125), 0.01, 0.03),
        (Vector3::new(0.0, 0.05, -0.05), 0.01, 0.03),
        (Vector3::new(0.0, 0.05, 0.0), 0.0, 0.0),
        (Vector3::new(0.05, 0.0, 0.0), 0.15, 0.3),
    ] {
        let s = slipping(w);
        let tr = s.run();
        let bins = path_bins(&analyse(&tr, 10.0), 20.0, 110.0);
        assert_eq!(bins.len(), base_bins.len(), "w = {w:?}");
        // χ_path bin by bin as at rest, and still the prescribed 0.5.
        let moved = bins
            .iter()
            .zip(&base_bins)
            .map(|(b, b0)| (b.1 - b0.1).abs())
            .fold(0.0, f64::max);
        assert!(moved < 0.01, "w = {w:?}: χ_path moved by {moved}");
        let all = whole_run(&tr);
        assert!((all.chi_path.unwrap() - 0.5).abs() < 0.004);
        let expected = thesis_chi(u, w, w + Vector3::new(0.0, 0.0, -s.axis_speed));
        match expected {
            None => assert!(
                all.chi.is_none() && bins.iter().all(|b| b.2.is_none()),
                "w = {w:?}: thesis χ {:?} should be undefined",
                all.chi
            ),
            Some(x) => {
                let got = all.chi.expect("thesis χ undefined");
                assert!(
                    (got - x).abs() < tol_run * x.abs(),
                    "w = {w:?}: thesis χ {got} vs {x}"
                );
                for b in &bins {
                    let c = b.2.expect("thesis χ undefined in a bin");
                    assert!(
                        (c - x).abs() < tol_bin * x.abs(),
                        "w = {w:?} at {}°: {c} vs {x}",
                        b.0
                    );
                }
            }
        }
        table.push((w, all.chi_path.unwrap(), moved, all.chi, expected));
    }
    for (w, cp, moved, chi, expected) in &table {
        println!(
            "w = ({:+.4}, {:+.4}, {:+.4}) m/s: χ_path {cp:.5} (max change per 10° bin {moved:.2e}); thesis χ {chi:?}, expected {expected:?}",
            w.x, w.y, w.z
        );
    }
}

#[test]
fn a_spinning_condyle_moved_with_its_block() {
    let w = Vector3::new(0.0, 0.0, -0.038);
    let s = DrivenScene {
        r: 0.038,
        facets: 720,
        tibia: Tibia::Block,
        spin: 2.0,
        axis_speed: 0.0,
        frame_velocity: w,
        friction: 0.5,
        steps: 600,
    };
    let all = whole_run(&s.run());
    let expected = thesis_chi(Vector3::new(0.0, 0.0, 0.076), w, w).unwrap();
    println!(
        "spinning, block moving at {:.3} m/s posteriorly: χ_path {:.5}, thesis χ {:?} (expected {expected})",
        -w.z,
        all.chi_path.unwrap(),
        all.chi
    );
    assert!((all.chi_path.unwrap() - 1.0).abs() < 0.002);
    assert!((expected - 2.0).abs() < 1e-12);
    assert!((all.chi.unwrap() - expected).abs() < 0.01 * expected);
}
