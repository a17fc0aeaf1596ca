//! χ through the real pipeline with a prescribed slip: a faceted cylinder (R = 30 mm, 720
//! facets, kinematic) on a block (dynamic, pressed against it with 9.81 N) in rapier, its spin
//! ω and its axis velocity v relative to the block prescribed independently, so that the contact path on the cylinder grows at ωR and on the block at v:
//! χ_path = 1 − v/(ωR) exactly.
//!
//! Faceting: the contact point follows the lowest vertex of the cylinder, a sawtooth of
//! ±R·π/720 = ±0.13 mm (one chord c = 2R·sin(π/720) = 0.26 mm peak to peak) about the
//! continuous path, on the cylinder (−) and on the block (+) alike. The sawtooth offsets at a
//! bin's two edges change ΔsF and ΔsT by at most c each, so
//! |χ_path − (1 − v/ωR)| ≤ (1 + (1 − χ))·c/ΔsF: 0.075 on a 10° bin (ΔsF = 5.2 mm), 0.008 over
//! the whole 95° run (50 mm). A moving average over one facet's passage (5 samples: the
//! cylinder turns 0.5° in 5.2 ms) removes most of the sawtooth.

mod common;

use common::{DrivenScene, Tibia, analyse, path_bins, whole_run};
use nalgebra::Vector3;

fn scene(slip: f64) -> DrivenScene {
    let r = 0.03;
    let spin = 0.05 / r;
    DrivenScene {
        r,
        facets: 720,
        tibia: Tibia::Block,
        spin,
        axis_speed: (1.0 - slip) * spin * r,
        frame_velocity: Vector3::zeros(),
        friction: 0.5,
        steps: 1000,
    }
}

#[test]
fn rolling_with_a_prescribed_slip_gives_the_exact_ratio() {
    for slip in [0.5, 0.75] {
        let s = scene(slip);
        assert!((s.expected_chi_path() - slip).abs() < 1e-12);
        let tr = s.run();
        // The drive holds: the recorded spin and axis speed relative to the block are the
        // prescribed ones.
        let last = tr.samples.last().unwrap();
        assert!((last.femur.angvel.x + s.spin).abs() < 1e-9 * s.spin);
        let rel = last.femur.linvel - last.tibia.linvel;
        assert!(
            (rel.z + s.axis_speed).abs() < 1e-6 && rel.x.abs() < 1e-6,
            "{rel:?}"
        );
        assert!(!last.medial.points.is_empty(), "no contact at the end");
        let a = analyse(&tr, 10.0);
        // Bins fully inside the run (20° + 95°).
        let bins = path_bins(&a, 20.0, 110.0);
        assert!(bins.len() >= 8, "only {} bins", bins.len());
        let worst = bins.iter().map(|b| (b.1 - slip).abs()).fold(0.0, f64::max);
        let all = whole_run(&tr);
        let total = all.chi_path.unwrap();
        println!(
            "slip {slip}: χ_path per 10° bin {:?}; worst |error| {worst:.4}; whole run {total:.5} (ΔsF {:.2} mm, ΔsT {:.2} mm); thesis χ {:?}",
            bins.iter()
                .map(|b| (b.0, (b.1 * 1e4).round() / 1e4))
                .collect::<Vec<_>>(),
            all.ds_path_femur * 1e3,
            all.ds_path_tibia * 1e3,
            all.chi
        );
        let chord = 2.0 * s.r * (std::f64::consts::PI / s.facets as f64).sin();
        let bound = |ds_femur: f64| (2.0 - slip) * chord / ds_femur;
        let bin_bound = bound(s.r * 10f64.to_radians());
        assert!(
            worst < bin_bound,
            "χ_path off by {worst} in a 10° bin (bound {bin_bound})"
        );
        assert!(
            (total - slip).abs() < bound(all.ds_path_femur),
            "whole run χ_path {total}"
        );
        // Smoothed over ±3 samples (one facet's passage): the sawtooth averages out.
        let smoothed = kneesim_slideroll::SlideRollAnalysis::run(
            &tr,
            &kneesim_slideroll::SlideRollSettings {
                bin_width_deg: 10.0,
                smoothing_half_window_s: 3.0 * tr.record_interval_s().unwrap(),
                ..Default::default()
            },
        )
        .unwrap();
        let worst_smoothed = path_bins(&smoothed, 20.0, 110.0)
            .iter()
            .map(|b| (b.1 - slip).abs())
            .fold(0.0, f64::max);
        println!(
            "slip {slip}: faceting bound per 10° bin {bin_bound:.4}; smoothed ±3 samples: worst {worst_smoothed:.4}"
        );
        assert!(worst_smoothed < 0.5 * bin_bound);
        // The block does not move: the thesis χ is undefined (ΔsT = 0), never ±inf.
        assert!(bins.iter().all(|b| b.2.is_none()));
        assert!(all.chi.is_none());
    }
}
