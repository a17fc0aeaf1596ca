//! Exact answers on synthetic scenes: rolling without slip, spinning in a cup, prescribed slip.

mod common;

use common::*;
use kneesim_anatomy::Compartment;
use kneesim_slideroll::{SlideRollAnalysis, SlideRollSettings};

fn analyse(scene: &Scene) -> SlideRollAnalysis {
    let t = trajectory(scene, 700, 1e-3); // 20° → 60°
    SlideRollAnalysis::run(&t, &SlideRollSettings::unsmoothed()).expect("analysis")
}

/// Bins fully inside the run (the first and last bins are partial).
fn inner(a: &SlideRollAnalysis) -> &[kneesim_slideroll::ChiBin] {
    let b = &a.table.bins;
    assert!(b.len() > 10, "{} bins", b.len());
    &b[1..b.len() - 1]
}

#[test]
fn rolling_without_slip_on_fixed_tibia() {
    let a = analyse(&circle_on_plane(0.025, 1.0, 0.0));
    for b in inner(&a) {
        for c in Compartment::BOTH {
            let cb = b.compartment(c);
            let chi_path = cb.chi_path.expect("defined");
            // Chords vs arcs: the polygon through the samples is short by (Δα)²/24 ≈ 4e-8.
            assert!(chi_path.abs() < 1e-7, "{} {chi_path}", b.flexion_deg);
            // Femoral path per 1° bin: r·Δα.
            assert!((cb.ds_path_femur - 0.025 * 1f64.to_radians()).abs() < 0.03e-3);
            // Tibia fixed: no tibial material travel, thesis χ undefined.
            assert!(cb.ds_tibia.abs() < 1e-9 && cb.chi.is_none());
        }
        assert!((b.ftf_bw.unwrap() - 2.0 * FORCE / BW).abs() < 1e-12);
        assert!((b.ftf_medial_bw.unwrap() - FORCE / BW).abs() < 1e-12);
    }
    assert!(a.max_normal_residual(Compartment::Medial) < 1e-8);
}

#[test]
fn spinning_in_conforming_cup_is_pure_sliding() {
    let a = analyse(&circle_on_plane(0.025, 1.0, 1.0));
    for b in inner(&a) {
        for c in Compartment::BOTH {
            let cb = b.compartment(c);
            assert!((cb.chi_path.unwrap() - 1.0).abs() < 1e-9, "{cb:?}");
            assert!(cb.ds_path_tibia.abs() < 1e-12);
            assert!(cb.chi.is_none(), "tibia fixed: thesis χ undefined");
        }
    }
}

#[test]
fn prescribed_slip_gives_exact_ratio() {
    // Femoral surface path 2× the tibial contact-point path: χ_path = 0.5.
    let a = analyse(&circle_on_plane(0.025, 1.0, 0.5));
    for b in inner(&a) {
        for c in Compartment::BOTH {
            let cb = b.compartment(c);
            assert!((cb.chi_path.unwrap() - 0.5).abs() < 1e-7, "{cb:?}");
            assert!((cb.ds_path_femur - 2.0 * cb.ds_path_tibia).abs() < 1e-10);
        }
    }
    // 3.51 holds (no separation) along the run.
    assert!(a.max_normal_residual(Compartment::Lateral) < 1e-8);
}

#[test]
fn multi_point_sets_use_the_force_weighted_centroid() {
    use kneesim_trajectory::ContactSet;
    // Split every contact into two points with forces 1:3 placed ±(3, −1)·δ: centroid unchanged.
    let scene = circle_on_plane(0.025, 1.0, 0.5);
    let mut t = trajectory(&scene, 300, 1e-3);
    for s in &mut t.samples {
        for set in [&mut s.medial, &mut s.lateral] {
            let p = set.points[0];
            let d = nalgebra::Vector3::new(0.0, 0.0, 1e-4);
            let mut a = p;
            let mut b = p;
            a.world += 3.0 * d;
            a.on_femur = s.femur.to_local(&a.world);
            a.on_other = s.tibia.to_local(&a.world);
            a.normal_force_n = 25.0;
            b.world -= d;
            b.on_femur = s.femur.to_local(&b.world);
            b.on_other = s.tibia.to_local(&b.world);
            b.normal_force_n = 75.0;
            *set = ContactSet {
                points: vec![a, b],
                ..ContactSet::default()
            };
        }
    }
    let a = SlideRollAnalysis::run(&t, &SlideRollSettings::unsmoothed()).unwrap();
    let b = &a.table.bins[3];
    assert!((b.medial.chi_path.unwrap() - 0.5).abs() < 1e-7, "{b:?}");
}

#[test]
fn lift_off_shows_in_the_validity_residual() {
    // The femur rises at 1 mm/s while rolling: (v_CF − v_CT)·n = 1e-3 m/s.
    let mut scene = circle_on_plane(0.025, 1.0, 0.0);
    let f = scene.femur;
    scene.femur = Box::new(move |t| nalgebra::Translation3::new(0.0, 1e-3 * t, 0.0) * f(t));
    let a = analyse(&scene);
    for c in Compartment::BOTH {
        assert!((a.max_normal_residual(c) - 1e-3).abs() < 1e-9);
        let r = inner(&a)[2].compartment(c).validity_residual.unwrap();
        assert!((r - 1e-3).abs() < 1e-9, "{r}");
    }
}
