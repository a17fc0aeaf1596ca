//! Binning on the monotonic descent, bin-width dependence, undefined values, CSV output and
//! robustness (empty contact sets, empty and one-sample trajectories, NaN input).

mod common;

use common::*;
use kneesim_anatomy::Compartment;
use kneesim_slideroll::{CHI_CSV_HEADER, SlideRollAnalysis, SlideRollError, SlideRollSettings};
use nalgebra::{Isometry3, Point3, Vector3};

/// Circle on a fixed plane whose χ_path grows with flexion, χ_path(α) = 0.2 + 0.6·(α − α0),
/// following a prescribed flexion history α(t). The state is a function of α alone, so
/// retracing α retraces the motion.
fn varying_slip(alpha: impl Fn(f64) -> f64 + Clone + 'static) -> Scene {
    let r = 0.025;
    // Tibial contact path d(α) = ∫(1 − χ_path) r dα.
    let d = move |a: f64| {
        let u = a - ALPHA0;
        r * (0.8 * u - 0.3 * u * u)
    };
    let (a1, a2) = (alpha.clone(), alpha);
    Scene {
        femur: Box::new(move |t| {
            Isometry3::from_parts(Vector3::new(0.0, r, -d(a1(t))).into(), rot_x(-a1(t)))
        }),
        tibia: Box::new(|_| Isometry3::identity()),
        contacts: Box::new(move |t| {
            let z = -d(a2(t));
            [
                Some(Point3::new(HALF_WIDTH, 0.0, z)),
                Some(Point3::new(-HALF_WIDTH, 0.0, z)),
            ]
        }),
        plateau_y: 0.0,
        lever: 0.4,
        side: kneesim_anatomy::Side::Right,
        initial_flexion: ALPHA0,
    }
}

/// Flexion history in steps of 1 mrad per ms: up for `k1` steps, back `back` steps, forward
/// again, up to `total` forward steps, then an ascent of 200 steps.
fn history(k1: usize, back: usize, total: usize) -> impl Fn(f64) -> f64 + Clone {
    move |t: f64| {
        let k = t * 1e3;
        let (k1, b, n) = (k1 as f64, back as f64, total as f64);
        let fwd = if k <= k1 {
            k
        } else if k <= k1 + b {
            k1 - (k - k1)
        } else if k <= n + 2.0 * b {
            k - 2.0 * b
        } else {
            n - (k - n - 2.0 * b)
        };
        ALPHA0 + 1e-3 * fwd
    }
}

#[test]
fn non_monotonic_excursion_and_ascent_are_ignored() {
    let s = SlideRollSettings::unsmoothed();
    let mono = SlideRollAnalysis::run(
        &trajectory(&varying_slip(history(300, 0, 700)), 900, 1e-3),
        &s,
    )
    .unwrap();
    let exc = SlideRollAnalysis::run(
        &trajectory(&varying_slip(history(300, 60, 700)), 1020, 1e-3),
        &s,
    )
    .unwrap();
    assert_eq!(mono.table.bins.len(), exc.table.bins.len());
    // The sample that returns to the previous maximum may be a record by a rounding error.
    assert!(
        mono.descent
            .indices
            .len()
            .abs_diff(exc.descent.indices.len())
            <= 1
    );
    for (m, e) in mono.table.bins.iter().zip(&exc.table.bins) {
        assert!(m.samples.abs_diff(e.samples) <= 1);
        for c in Compartment::BOTH {
            let (m, e) = (m.compartment(c), e.compartment(c));
            assert!(
                (m.ds_path_femur - e.ds_path_femur).abs() < 1e-12,
                "{m:?} {e:?}"
            );
            assert!((m.ds_path_tibia - e.ds_path_tibia).abs() < 1e-12);
            // Counting |Δp| instead would add the excursion's 2·60 mrad of travel. (The last
            // bin, entered by 0.1°, reports no χ in either.)
            match (m.chi_path, e.chi_path) {
                (Some(a), Some(b)) => assert!((a - b).abs() < 1e-9, "{a} {b}"),
                (a, b) => assert_eq!(a, b),
            }
        }
    }
    // χ_path follows 0.2 + 0.6·(α − α0) at the bin centres: the bin's χ is that of the span of
    // its increments, whose ends lie within one 1 mrad step of the bin edges (≤ 0.6·1 mrad).
    for b in &mono.table.bins[1..mono.table.bins.len() - 1] {
        let u = b.flexion_deg.to_radians() - ALPHA0;
        let chi = b.medial.chi_path.unwrap();
        assert!(
            (chi - (0.2 + 0.6 * u)).abs() < 6e-4,
            "{} {chi}",
            b.flexion_deg
        );
    }
}

/// A circle rolling with slip 0.5 from 20° at 1 rad/s, sampled every millisecond for `n`
/// samples; its χ_path bins (5°, unsmoothed).
fn partial_last_bin(n: usize) -> Vec<Option<f64>> {
    let settings = SlideRollSettings {
        bin_width_deg: 5.0,
        ..SlideRollSettings::unsmoothed()
    };
    let a = SlideRollAnalysis::run(
        &trajectory(&circle_on_plane(0.025, 1.0, 0.5), n, 1e-3),
        &settings,
    )
    .unwrap();
    a.table.bins.iter().map(|b| b.medial.chi_path).collect()
}

#[test]
fn a_bin_the_motion_only_enters_reports_no_chi() {
    // 178 samples end at 20° + 177 mrad = 30.14°: the third bin [30°, 35°) is entered by
    // 0.14°, less than half its width, and reports nothing; 220 samples reach 32.5°.
    let short = partial_last_bin(178);
    assert_eq!(short.len(), 3);
    assert!(
        short[..2].iter().all(|c| (c.unwrap() - 0.5).abs() < 1e-6),
        "{short:?}"
    );
    assert_eq!(short[2], None);
    let half = partial_last_bin(220);
    assert_eq!(half.len(), 3);
    assert!((half[2].unwrap() - 0.5).abs() < 1e-6, "{half:?}");
    // With no coverage asked, the touched bin reports its (here exact) ratio.
    let settings = SlideRollSettings {
        bin_width_deg: 5.0,
        min_bin_coverage: 0.0,
        ..SlideRollSettings::unsmoothed()
    };
    let a = SlideRollAnalysis::run(
        &trajectory(&circle_on_plane(0.025, 1.0, 0.5), 178, 1e-3),
        &settings,
    )
    .unwrap();
    assert!(a.table.bins[2].medial.chi_path.is_some());
}

#[test]
fn wide_bins_are_weighted_means_of_narrow_ones() {
    let a = SlideRollAnalysis::run(
        &trajectory(&varying_slip(history(700, 0, 700)), 700, 1e-3),
        &SlideRollSettings::unsmoothed(),
    )
    .unwrap();
    let study = a.bin_width_study(&[0.5, 1.0, 2.0, 5.0]).unwrap();
    assert_eq!(study.len(), 4);
    let (one, two) = (&study[1], &study[2]);
    assert_eq!(one, &a.table);
    for w in two.bins.iter() {
        let parts: Vec<_> = one
            .bins
            .iter()
            .filter(|b| {
                b.flexion_lo_deg >= w.flexion_lo_deg - 1e-9
                    && b.flexion_hi_deg <= w.flexion_hi_deg + 1e-9
            })
            .collect();
        let f: f64 = parts.iter().map(|b| b.medial.ds_path_femur).sum();
        let t: f64 = parts.iter().map(|b| b.medial.ds_path_tibia).sum();
        assert!((w.medial.ds_path_femur - f).abs() < 1e-14);
        assert!((w.medial.ds_path_tibia - t).abs() < 1e-14);
        // (A part at the run's ends may report none: too little of it was covered.)
        if let (Some(chi), true) = (
            w.medial.chi_path,
            parts.iter().all(|b| b.medial.chi_path.is_some()),
        ) {
            let mean: f64 = parts
                .iter()
                .map(|b| b.medial.chi_path.unwrap() * b.medial.ds_path_femur)
                .sum::<f64>()
                / f;
            assert!((chi - mean).abs() < 1e-12);
        }
    }
}

#[test]
fn too_small_increments_give_none_never_nan() {
    let s = SlideRollSettings {
        min_arc_length: 1.0, // 1 m: nothing qualifies
        ..SlideRollSettings::unsmoothed()
    };
    let a = SlideRollAnalysis::run(
        &trajectory(&circle_on_plane(0.025, 1.0, 0.5), 300, 1e-3),
        &s,
    )
    .unwrap();
    assert!(
        a.table
            .bins
            .iter()
            .all(|b| b.medial.chi_path.is_none() && b.lateral.chi.is_none())
    );
    let csv = a.table.csv_string();
    assert!(!csv.contains("NaN") && !csv.contains("inf"));
}

#[test]
fn empty_contact_sets_give_no_nan() {
    // No contact at all, and contact lost on every seventh sample.
    for every in [1usize, 7] {
        let scene = circle_on_plane(0.025, 1.0, 0.5);
        let mut t = trajectory(&scene, 400, 1e-3);
        for (i, s) in t.samples.iter_mut().enumerate() {
            if i % every == 0 {
                s.medial.points.clear();
                s.lateral
                    .points
                    .iter_mut()
                    .for_each(|p| p.normal_force_n = 0.0);
            }
        }
        let a = SlideRollAnalysis::run(&t, &SlideRollSettings::unsmoothed()).unwrap();
        let csv = a.table.csv_string();
        assert!(!csv.contains("NaN") && !csv.contains("inf"), "{csv}");
        assert!(!a.table.bins.is_empty());
        if every == 1 {
            assert_eq!(a.medial.contact_samples(), 0);
            assert!(a.table.bins.iter().all(|b| b.medial.chi_path.is_none()
                && b.lateral.chi.is_none()
                && b.medial.validity_residual.is_none()));
        } else {
            // Gaps break the integration but the remaining increments still give χ_path = 0.5.
            let b = &a.table.bins[5];
            assert!((b.medial.chi_path.unwrap() - 0.5).abs() < 1e-7);
            assert!(b.medial.path_increments < b.samples);
        }
    }
}

#[test]
fn empty_and_one_sample_trajectories() {
    let scene = circle_on_plane(0.025, 1.0, 0.5);
    let mut t = trajectory(&scene, 1, 1e-3);
    let a = SlideRollAnalysis::run(&t, &SlideRollSettings::unsmoothed()).unwrap();
    assert_eq!(a.table.bins.len(), 1);
    assert!(a.table.bins[0].medial.chi.is_none() && a.table.bins[0].medial.chi_path.is_none());
    t.samples.clear();
    let a = SlideRollAnalysis::run(&t, &SlideRollSettings::unsmoothed()).unwrap();
    assert!(a.table.bins.is_empty());
    assert_eq!(a.table.csv_string(), format!("{CHI_CSV_HEADER}\n"));
}

#[test]
fn invalid_input_is_a_typed_error() {
    let scene = circle_on_plane(0.025, 1.0, 0.5);
    let mut t = trajectory(&scene, 10, 1e-3);
    t.samples[4].femur.angvel.x = f64::NAN;
    assert!(matches!(
        SlideRollAnalysis::run(&t, &SlideRollSettings::unsmoothed()),
        Err(SlideRollError::NonFinite { index: 4, .. })
    ));
    let mut t = trajectory(&scene, 10, 1e-3);
    t.samples[3].time_s = -1.0;
    assert!(matches!(
        SlideRollAnalysis::run(&t, &SlideRollSettings::unsmoothed()),
        Err(SlideRollError::TimeNotIncreasing { index: 3, .. })
    ));
    // NaN in a contact point: that sample has no contact, no NaN comes out.
    let mut t = trajectory(&scene, 100, 1e-3);
    t.samples[50].medial.points[0].world.x = f64::NAN;
    let a = SlideRollAnalysis::run(&t, &SlideRollSettings::unsmoothed()).unwrap();
    assert!(a.medial.points[50].is_none());
    let t = trajectory(&scene, 10, 1e-3);
    let bad = SlideRollSettings {
        bin_width_deg: 0.0,
        ..SlideRollSettings::unsmoothed()
    };
    assert!(matches!(
        SlideRollAnalysis::run(&t, &bad),
        Err(SlideRollError::SettingOutOfRange {
            name: "bin_width_deg",
            value: 0.0,
            ..
        })
    ));
    let a = SlideRollAnalysis::run(&t, &SlideRollSettings::unsmoothed()).unwrap();
    assert!(matches!(
        a.table_for_width(1e-9),
        Err(SlideRollError::SettingOutOfRange {
            name: "bin_width_deg",
            ..
        })
    ));
    // Issue 25: 1e-6° (no sample in a bin), 1e9° (one 5·10⁸° bin) and a smoothing window
    // longer than the squat are refused by the settings' own check, before any run.
    for (bad, name) in [
        (
            SlideRollSettings {
                bin_width_deg: 1e-6,
                ..SlideRollSettings::default()
            },
            "bin_width_deg",
        ),
        (
            SlideRollSettings {
                bin_width_deg: 1e9,
                ..SlideRollSettings::default()
            },
            "bin_width_deg",
        ),
        (
            SlideRollSettings {
                smoothing_half_window_s: 1e6,
                ..SlideRollSettings::default()
            },
            "smoothing_half_window_s",
        ),
    ] {
        assert!(
            matches!(bad.validate(), Err(SlideRollError::SettingOutOfRange { name: n, .. }) if n == name),
            "{name}"
        );
    }
    assert!(
        SlideRollSettings {
            bin_width_deg: 360.0,
            smoothing_half_window_s: 1.0,
            ..SlideRollSettings::default()
        }
        .validate()
        .is_ok()
    );
}

#[test]
fn csv_columns_and_atomic_write() {
    let t = trajectory(&circle_on_plane(0.025, 1.0, 0.5), 300, 1e-3);
    let a = SlideRollAnalysis::run(&t, &SlideRollSettings::unsmoothed()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("chi.csv");
    a.table.write_csv(&path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with(
        "flexion_deg,chi_medial,chi_lateral,chi_path_medial,chi_path_lateral,ftf_medial_bw,ftf_lateral_bw,ftf_bw,fq_bw,fpt_bw,fpf_bw"
    ));
    let cols = header.split(',').count();
    let row: Vec<&str> = lines.nth(3).unwrap().split(',').collect();
    assert_eq!(row.len(), cols);
    assert_eq!(
        row[1], "",
        "thesis χ undefined with the tibia fixed: empty field"
    );
    assert!((row[3].parse::<f64>().unwrap() - 0.5).abs() < 1e-6);
    assert!((row[7].parse::<f64>().unwrap() - 0.25).abs() < 1e-9);
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "no temporary file left: {names:?}");
    // SlideRollSettings round-trip with defaults for missing fields.
    let s: SlideRollSettings = serde_json::from_str(r#"{"bin_width_deg": 2.0}"#).unwrap();
    assert_eq!(s.bin_width_deg, 2.0);
    assert_eq!(
        s.min_arc_length,
        SlideRollSettings::default().min_arc_length
    );
    assert_eq!(
        s.smoothing_half_window_s,
        SlideRollSettings::default().smoothing_half_window_s
    );
    // The window in samples of the old files is refused, naming the key in seconds.
    let old = serde_json::from_str::<SlideRollSettings>(r#"{"smoothing_half_window": 200}"#);
    assert!(
        old.unwrap_err()
            .to_string()
            .contains("smoothing_half_window_s")
    );
}

#[test]
fn short_contact_gaps_are_bridged() {
    let scene = circle_on_plane(0.025, 1.0, 0.5);
    let full = trajectory(&scene, 400, 1e-3);
    let mut gappy = full.clone();
    for (i, s) in gappy.samples.iter_mut().enumerate() {
        if i % 7 == 3 {
            s.medial.points.clear();
        }
    }
    let total = |a: &SlideRollAnalysis| {
        a.table.bins.iter().fold((0.0, 0.0), |(f, t), b| {
            (f + b.medial.ds_path_femur, t + b.medial.ds_femur)
        })
    };
    let run = |t, gap| {
        SlideRollAnalysis::run(
            t,
            &SlideRollSettings {
                max_contact_gap: gap,
                ..SlideRollSettings::unsmoothed()
            },
        )
        .unwrap()
    };
    let (path, thesis) = total(&run(&full, 10));
    let (path_bridged, thesis_bridged) = total(&run(&gappy, 10));
    let (path_broken, _) = total(&run(&gappy, 0));
    // Bridged: the increment over the one-sample gap is its chord, short of the two chords by
    // (Δθ)²/24 of one step; the thesis trapezoid over 2 dt is exact for constant velocities.
    assert!(
        (path_bridged - path).abs() < 1e-6 * path,
        "{path_bridged} vs {path}"
    );
    assert!((thesis_bridged - thesis).abs() < 1e-6 * thesis.abs());
    // Not bridged: two of every seven increments are lost.
    assert!(path_broken < 0.8 * path, "{path_broken} vs {path}");
    let b = &run(&gappy, 10).table.bins[5];
    assert!((b.medial.chi_path.unwrap() - 0.5).abs() < 1e-7);
}

#[test]
fn smoothing_keeps_a_steady_slip() {
    // χ_path = 0.5 at a steady rate: a ±50-sample moving average (narrowed symmetrically at the
    // ends of the run) moves the points on the femoral circle inwards by the same factor on
    // every sample, 1 − (50 mrad)²/6, and leaves every bin's ratio at 0.5.
    let t = trajectory(&circle_on_plane(0.025, 1.0, 0.5), 600, 1e-3);
    let a = SlideRollAnalysis::run(
        &t,
        &SlideRollSettings {
            smoothing_half_window_s: 50.0 * t.record_interval_s().unwrap(),
            ..SlideRollSettings::unsmoothed()
        },
    )
    .unwrap();
    let bins: Vec<f64> = a
        .table
        .bins
        .iter()
        .filter_map(|b| b.medial.chi_path)
        .collect();
    assert!(bins.len() >= 30);
    for c in &bins {
        assert!((c - 0.5).abs() < 1e-3, "{bins:?}");
    }
}

#[test]
fn pressure_columns_are_the_bin_mean_area_and_highest_peak() {
    // Compliant patches on the medial compartment only: area 50 mm² on even samples and
    // 70 mm² on odd ones, peak pressure growing 1 MPa per sample. Each bin reads the mean area
    // (60 mm² for a bin of whole pairs) and its last sample's peak; lateral and patellofemoral
    // stay empty, as for rigid contact.
    let scene = circle_on_plane(0.025, 1.0, 0.5);
    let mut t = trajectory(&scene, 400, 1e-3);
    for (i, s) in t.samples.iter_mut().enumerate() {
        s.medial.patch = Some(kneesim_trajectory::ContactPatch {
            area_m2: if i % 2 == 0 { 50e-6 } else { 70e-6 },
            peak_pressure_pa: i as f64 * 1e6,
            mean_pressure_pa: 1e6,
            loaded_elements: 10,
        });
    }
    let a = SlideRollAnalysis::run(&t, &SlideRollSettings::unsmoothed()).unwrap();
    let forces = &a.forces;
    for b in a.table.bins.iter().filter(|b| b.samples > 0) {
        let inside: Vec<usize> = a
            .descent
            .indices
            .iter()
            .copied()
            .filter(|&i| {
                let deg = a.flexion.measure(a.settings.flexion_measure)[i].to_degrees();
                deg >= b.flexion_lo_deg && deg < b.flexion_hi_deg
            })
            .collect();
        let mean = inside
            .iter()
            .map(|&i| forces[i].contact_area_mm2[0].unwrap())
            .sum::<f64>()
            / inside.len() as f64;
        let peak = inside
            .iter()
            .map(|&i| forces[i].peak_pressure_mpa[0].unwrap())
            .fold(f64::MIN, f64::max);
        assert!((b.contact_area_mm2[0].unwrap() - mean).abs() < 1e-9);
        assert_eq!(b.peak_pressure_mpa[0], Some(peak));
        assert!(b.contact_area_mm2[1].is_none() && b.peak_pressure_mpa[2].is_none());
    }
    let csv = a.table.csv_string();
    let header: Vec<&str> = CHI_CSV_HEADER.split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "contact_area_medial_mm2")
        .unwrap();
    let first = csv.lines().nth(1).unwrap().split(',').nth(col).unwrap();
    assert!(first.parse::<f64>().unwrap() >= 50.0);
}
