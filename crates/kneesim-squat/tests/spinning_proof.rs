//! χ through the real pipeline for pure sliding: a condyle (a faceted cylinder, R = 38 mm: the
//! default stand-in's distal radius) spinning about its fixed axis in a cylindrical cup, and on
//! a flat block, in rapier. The contact point runs around the condyle and stays in the cup's contact patch:
//! Δs_tibia → 0, so χ_path = 1. The tibia (the cup) is at rest, so the thesis χ, whose
//! denominator is the distance the tibial material at the contact travels in the world, is
//! undefined.
//!
//! What limits the accuracy is not the facets but conformity. Two nearly equal radii (R, Rc)
//! leave a gap of only (1/R − 1/Rc)·z²/2 at a distance z from the cup bottom, so every point
//! with a gap under the solver's contact tolerance δ (≈ 2 µm: penetration plus facet sagitta)
//! can carry the load: the patch |z| ≤ a = √(2δ/(1/R − 1/Rc)), and with rigid contact the
//! load's distribution in it is arbitrary — the force-weighted contact point wanders over
//! the patch (exactly what happens between the squat's conforming condyle and dish). So
//! |Δs_tibia| ≤ 2·(wander) over any interval, and |χ_path − 1| ≤ 2·wander/Δs_femur: the test
//! measures the wander, checks it against the patch (a ≈ 1.7 mm for the default's medial
//! conformity 0.95, Rc = 40 mm; a ≈ 0.9 mm for conformity 0.8, Rc = 47.5 mm; measured up to
//! 1.9 a) and checks χ_path against the bound. The facet sawtooth
//! (±R·π/360 = ±0.33 mm for the 360 facets used) lies inside the patch.

mod common;

use common::{DrivenScene, Tibia, analyse, path_bins, whole_run};
use nalgebra::Vector3;

const R: f64 = 0.038;

fn spin_in_cup(cup: f64) {
    let s = DrivenScene {
        r: R,
        facets: 360,
        tibia: Tibia::Cup(cup),
        spin: 2.0,
        axis_speed: 0.0,
        frame_velocity: Vector3::zeros(),
        friction: 0.5,
        steps: 600,
    };
    assert_eq!(s.expected_chi_path(), 1.0);
    let tr = s.run();
    let last = tr.samples.last().unwrap();
    assert!(
        (last.femur.angvel.x + s.spin).abs() < 1e-9,
        "{:?}",
        last.femur.angvel
    );
    // The contact stays in a patch of the size the conformity predicts (δ = 2 µm tolerance;
    // measured up to 1.9 a: the facets' sagitta, 1.4 µm, and the polygon's flat faces add to δ).
    let a = (2.0 * 2e-6 / (1.0 / R - 1.0 / cup)).sqrt();
    let wander = tr
        .samples
        .iter()
        .skip(5)
        .map(|smp| {
            smp.medial
                .centroid_on_other()
                .expect("contact lost")
                .z
                .abs()
        })
        .fold(0.0, f64::max);
    assert!(
        wander < 2.0 * a,
        "contact {wander} m from the cup bottom, patch ±{a} m"
    );

    let a10 = analyse(&tr, 10.0);
    let bins = path_bins(&a10, 20.0, 80.0);
    assert!(bins.len() >= 5, "only {} bins", bins.len());
    let worst = bins.iter().map(|b| (b.1 - 1.0).abs()).fold(0.0, f64::max);
    let all = whole_run(&tr);
    let bin_bound = 2.0 * wander / (R * 10f64.to_radians());
    let run_bound = 2.0 * wander / all.ds_path_femur;
    println!(
        "spinning in a cup of {:.1} mm (conformity {:.2}): contact within ±{:.2} mm of the bottom (predicted patch ±{:.2} mm); χ_path per 10° bin {:?}, worst |χ_path − 1| {worst:.4} (bound {bin_bound:.3}); whole run {:.5} (bound {run_bound:.4}; ΔsF {:.2} mm, ΔsT {:.3} mm); thesis χ {:?}",
        cup * 1e3,
        R / cup,
        wander * 1e3,
        a * 1e3,
        bins.iter()
            .map(|b| (b.0, (b.1 * 1e4).round() / 1e4))
            .collect::<Vec<_>>(),
        all.chi_path.unwrap(),
        all.ds_path_femur * 1e3,
        all.ds_path_tibia * 1e3,
        all.chi,
    );
    assert!(worst <= bin_bound, "χ_path off 1 by {worst} in a 10° bin");
    assert!((all.chi_path.unwrap() - 1.0).abs() <= run_bound);
    // The femoral path is the arc R·Δθ swept (2 rad/s for 0.6 s) but for the wander, which
    // moves the contact point on both surfaces alike.
    let swept = R * s.spin * 0.6;
    assert!(
        (all.ds_path_femur - swept).abs() < 2.0 * wander,
        "{} vs {swept}",
        all.ds_path_femur
    );
    // Tibia at rest (it only follows the facets up and down): the thesis χ is undefined, its
    // ΔsT under `min_arc_length` (1 µm), not ±inf.
    assert!(all.chi.is_none() && bins.iter().all(|b| b.2.is_none()));
    assert!(all.ds_tibia.abs() < 1e-6);
}

/// Pure spin on a flat block: the contact follows the lowest vertex (a sawtooth of one chord
/// c = 2R·sin(π/N) = 0.33 mm for 720 facets), no patch to wander in, so
/// |χ_path − 1| ≤ c/ΔsF: 0.05 on a 10° bin, 0.007 over the run.
#[test]
fn a_condyle_spinning_on_a_block_slides_purely() {
    let s = DrivenScene {
        r: R,
        facets: 720,
        tibia: Tibia::Block,
        spin: 2.0,
        axis_speed: 0.0,
        frame_velocity: Vector3::zeros(),
        friction: 0.5,
        steps: 600,
    };
    let tr = s.run();
    let chord = 2.0 * R * (std::f64::consts::PI / 720.0).sin();
    let bins = path_bins(&analyse(&tr, 10.0), 20.0, 80.0);
    assert!(bins.len() >= 5);
    let worst = bins.iter().map(|b| (b.1 - 1.0).abs()).fold(0.0, f64::max);
    let all = whole_run(&tr);
    println!(
        "spinning on a block: worst |χ_path − 1| per 10° bin {worst:.4} (bound {:.3}), whole run {:.5} (bound {:.4}; ΔsF {:.2} mm, ΔsT {:.3} mm); thesis χ {:?}",
        chord / (R * 10f64.to_radians()),
        all.chi_path.unwrap(),
        chord / all.ds_path_femur,
        all.ds_path_femur * 1e3,
        all.ds_path_tibia * 1e3,
        all.chi
    );
    assert!(worst <= chord / (R * 10f64.to_radians()));
    assert!((all.chi_path.unwrap() - 1.0).abs() <= chord / all.ds_path_femur);
    assert!(all.chi.is_none() && bins.iter().all(|b| b.2.is_none()));
}

#[test]
fn a_condyle_spinning_in_a_conforming_cup_slides_purely() {
    spin_in_cup(0.040);
}

#[test]
fn a_condyle_spinning_in_a_less_conforming_cup_slides_purely() {
    spin_in_cup(0.0475);
}
