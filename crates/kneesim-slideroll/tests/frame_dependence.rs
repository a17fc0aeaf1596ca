//! The same scene under a uniform rigid motion of both bodies: χ_path is unchanged, the thesis
//! χ is not (it is frame-dependent); and the R/L relation of the thesis χ on a tibia turning
//! about a distant ankle (derivation in the crate documentation).

mod common;

use common::*;
use kneesim_anatomy::Compartment;
use kneesim_slideroll::{FlexionMeasure, SlideRollAnalysis, SlideRollSettings};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

fn analyse(scene: &Scene, settings: &SlideRollSettings) -> SlideRollAnalysis {
    SlideRollAnalysis::run(&trajectory(scene, 700, 1e-3), settings).expect("analysis")
}

fn translating(w: f64) -> impl Fn(f64) -> Isometry3<f64> + Clone + 'static {
    move |t| Translation3::new(0.0, 0.0, w * t).into()
}

#[test]
fn rolling_without_slip_in_a_moving_frame_has_chi_zero() {
    let a = analyse(
        &circle_on_plane(0.025, 1.0, 0.0).moved(translating(0.05)),
        &SlideRollSettings::unsmoothed(),
    );
    let bins = &a.table.bins[1..a.table.bins.len() - 1];
    for b in bins {
        for c in Compartment::BOTH {
            let cb = b.compartment(c);
            assert!(cb.chi.expect("tibia moves: defined").abs() < 1e-8, "{cb:?}");
            assert!(cb.chi_path.unwrap().abs() < 1e-7);
        }
    }
}

#[test]
fn uniform_translation_changes_thesis_chi_not_chi_path() {
    // χ_path = 0.5 slip; sliding speed χ_path·r·α̇ = 12.5 mm/s anterior. With the tibia fixed
    // the thesis χ is undefined; moving both bodies at w along z gives χ = −v_slip/w.
    let settings = SlideRollSettings::unsmoothed();
    let fixed = analyse(&circle_on_plane(0.025, 1.0, 0.5), &settings);
    for (w, expected) in [(0.025, -0.5), (0.05, -0.25), (-0.05, 0.25)] {
        let moved = analyse(
            &circle_on_plane(0.025, 1.0, 0.5).moved(translating(w)),
            &settings,
        );
        assert_eq!(moved.table.bins.len(), fixed.table.bins.len());
        for (b, f) in moved
            .table
            .bins
            .iter()
            .zip(&fixed.table.bins)
            .skip(1)
            .take(35)
        {
            for c in Compartment::BOTH {
                let (cb, cf) = (b.compartment(c), f.compartment(c));
                assert!(cf.chi.is_none(), "tibia fixed: Δs_tibia = 0");
                let chi = cb.chi.expect("defined in the moving frame");
                assert!((chi - expected).abs() < 1e-8, "w {w}: {chi}");
                assert!((cb.chi_path.unwrap() - cf.chi_path.unwrap()).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn screw_motion_leaves_chi_path_unchanged() {
    // A uniform screw motion (rotation about an oblique axis through a point, plus a drift),
    // binned on the Grood & Suntay flexion, which such a motion does not change.
    let settings = SlideRollSettings {
        flexion_measure: FlexionMeasure::GroodSuntay,
        ..SlideRollSettings::unsmoothed()
    };
    let axis = Vector3::new(0.3, 1.0, -0.2).normalize();
    let g = move |t: f64| {
        Translation3::new(0.1 + 0.02 * t, -0.3, 0.05 * t)
            * UnitQuaternion::from_scaled_axis(axis * (0.8 * t))
    };
    let base = analyse(&circle_on_plane(0.025, 1.0, 0.3), &settings);
    let moved = analyse(&circle_on_plane(0.025, 1.0, 0.3).moved(g), &settings);
    assert_eq!(moved.table.bins.len(), base.table.bins.len());
    for (b, f) in moved.table.bins.iter().zip(&base.table.bins) {
        assert!((b.flexion_gs_deg.unwrap() - f.flexion_gs_deg.unwrap()).abs() < 1e-9);
        for c in Compartment::BOTH {
            let (x, y) = (b.compartment(c), f.compartment(c));
            match (x.chi_path, y.chi_path) {
                (Some(x), Some(y)) => assert!((x - y).abs() < 1e-9, "{x} {y}"),
                (None, None) => {}
                other => panic!("{other:?}"),
            }
            // The thesis χ is defined now (the tibia moves), undefined before.
            assert!(y.chi.is_none());
        }
    }
    // Eq. 3.57 integrates ω about the world x axis, which the oblique rotation tilts: the two
    // flexion measures part, and the run reports by how much.
    assert!(base.flexion.max_difference() < 1e-9);
    assert!(moved.flexion.max_difference() > 1e-3);
}

#[test]
fn thesis_chi_scales_with_condyle_radius_over_tibial_lever() {
    // Tibia turning about the ankle at φ·α̇ (φ = 0.5), lever L; condyle radius R.
    // Derivation (crate docs): χ = −χ_path · (R/L) · (α̇/ω_T) = −χ_path · R/(φ·L).
    let (r, phi) = (0.025, 0.5);
    for l in [0.2, 0.4, 0.8] {
        for chi_path in [1.0, 0.5] {
            let a = analyse(
                &condyle_on_rotating_tibia(r, l, 1.0, phi, chi_path),
                &SlideRollSettings::unsmoothed(),
            );
            let expected = -chi_path * r / (phi * l);
            for b in &a.table.bins[1..a.table.bins.len() - 1] {
                for c in Compartment::BOTH {
                    let cb = b.compartment(c);
                    let chi = cb.chi.expect("defined");
                    assert!((chi - expected).abs() < 1e-7, "L {l}: {chi} vs {expected}");
                    assert!((cb.chi_path.unwrap() - chi_path).abs() < 1e-7);
                }
            }
        }
    }
}
