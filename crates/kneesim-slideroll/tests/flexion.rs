//! Flexion: Grood & Suntay equals the constructed relative rotation, Eq. 3.57 agrees with it
//! for pure flexion.

mod common;

use common::*;
use kneesim_anatomy::Side;
use kneesim_slideroll::{SlideRollAnalysis, SlideRollSettings};

#[test]
fn grood_suntay_and_eq_3_57_equal_the_constructed_flexion() {
    for side in [Side::Right, Side::Left] {
        for mut scene in [
            circle_on_plane(0.025, 1.0, 0.4),
            condyle_on_rotating_tibia(0.025, 0.4, 1.0, 0.5, 0.4),
        ] {
            scene.side = side;
            let t = trajectory(&scene, 700, 1e-3);
            let a = SlideRollAnalysis::run(&t, &SlideRollSettings::unsmoothed()).unwrap();
            for (i, s) in t.samples.iter().enumerate() {
                let alpha = ALPHA0 + s.time_s;
                let j = a.flexion.joint[i];
                assert!((j.flexion - alpha).abs() < 1e-12, "{side:?}");
                assert!(j.adduction.abs() < 1e-12 && j.internal_rotation.abs() < 1e-12);
                assert!((a.flexion.integrated[i] - alpha).abs() < 1e-9);
            }
            assert!(a.flexion.max_difference() < 1e-9);
            let b = &a.table.bins[5];
            assert!((b.flexion_eq357_deg.unwrap() - b.flexion_gs_deg.unwrap()).abs() < 1e-7);
            assert!(b.flexion_difference_deg.unwrap().abs() < 1e-7);
            assert!(b.flexion_lo_deg <= b.flexion_gs_deg.unwrap());
            assert!(b.flexion_gs_deg.unwrap() < b.flexion_hi_deg);
        }
    }
}

#[test]
fn grood_suntay_translations_of_the_rolling_scene() {
    // Circle of radius r on the plane: the knee centre is r above the plateau centre and moves
    // back by (1 − χ_path)·r·(α − α0) (tibia frame); no medio-lateral shift.
    let t = trajectory(&circle_on_plane(0.025, 1.0, 0.4), 500, 1e-3);
    let a = SlideRollAnalysis::run(&t, &SlideRollSettings::unsmoothed()).unwrap();
    for (i, s) in t.samples.iter().enumerate() {
        let j = a.flexion.joint[i];
        let alpha = ALPHA0 + s.time_s;
        let z = -(0.6 * 0.025 * (alpha - ALPHA0));
        // H = plateau centre − knee centre = (0, −r, −z) in the world; e3 = y (fixed tibia),
        // e2 = e1 × e3 = z: the tibia sits −z anterior of the knee centre (femoral rollback).
        let drawer = -z;
        assert!(j.medial_shift.abs() < 1e-15);
        assert!((j.distraction - 0.025).abs() < 1e-12);
        assert!(
            (j.anterior_drawer - drawer).abs() < 1e-12,
            "{} {drawer}",
            j.anterior_drawer
        );
    }
}
