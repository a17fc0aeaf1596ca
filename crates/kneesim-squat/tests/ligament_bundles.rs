//! The squat with the stand-in's ligament bundles (`[squat] ligaments = "full"`) on the coarse
//! default: every recorded bundle sits where its attachments are, at its reference strain at
//! the start, with the tension its law gives at the recorded length and speed; without
//! ligaments nothing is recorded.

mod common;

use kneesim_ligament::{Blankevoort1991Ligament, KneeBody};
use kneesim_squat::{Drive, LigamentChoice, SquatSettings, SquatSimulation};

fn settings(ligaments: LigamentChoice) -> SquatSettings {
    SquatSettings {
        drive: Drive::Controlled {
            flexion_rate_deg_s: 50.0,
            final_flexion_deg: 45.0,
            settle_s: 0.05,
            gain_mm_per_deg: 10.0,
            integral_time_s: 0.2,
            derivative_time_s: 0.05,
            derivative_filter_hz: Drive::DEFAULT_DERIVATIVE_FILTER_HZ,
        },
        max_time_s: 0.8,
        ligaments,
        ..SquatSettings::default()
    }
}

#[test]
fn the_bundles_are_recorded_where_they_attach_with_the_tension_of_their_law() {
    let p = common::coarse_default();
    // The shipped manifest's two-bundle PCL and the collaterals.
    let names: Vec<_> = p
        .ligaments
        .bundles
        .iter()
        .map(|b| b.bundle.name.as_str())
        .collect();
    assert_eq!(names, ["PCLal", "PCLpm", "MCL", "LCL"]);
    let run = SquatSimulation::run(&p, &settings(LigamentChoice::Full), &mut |_| {})
        .unwrap_or_else(|e| panic!("{e}"));
    let tr = &run.trajectory;
    let groups: Vec<_> = tr
        .ligament_groups()
        .into_iter()
        .map(|(g, i)| (g, i.len()))
        .collect();
    assert_eq!(
        groups,
        [("PCL".to_string(), 2), ("MCL".into(), 1), ("LCL".into(), 1)]
    );
    let reference = [-0.02, -0.09, 0.04, 0.06];
    assert_eq!(settings(LigamentChoice::Full).record_every, 1);
    for (k, smp) in tr.samples.iter().enumerate() {
        assert_eq!(smp.ligaments.len(), 4);
        // The bundles act during a step from the state at its start: the previous sample's.
        let Some(before) = k.checked_sub(1).map(|j| &tr.samples[j]) else {
            continue;
        };
        assert!(smp.mcl.is_none() && smp.lcl.is_none());
        for ((state, info), model) in smp
            .ligaments
            .iter()
            .zip(&tr.ligament_bundles)
            .zip(&p.ligaments.bundles)
        {
            // Where the attachments are (straight two-point bundles: length = distance).
            let path = &model.bundle.path;
            let pose = |b: KneeBody| match b {
                KneeBody::Femur => before.femur.pose,
                KneeBody::Tibia => before.tibia.pose,
                KneeBody::Patella => before.patella.pose,
            };
            let from = pose(path[0].body) * path[0].location_m;
            let to = pose(path[1].body) * path[1].location_m;
            assert!((state.from - from).norm() < 1e-12 && (state.to - to).norm() < 1e-12);
            assert!((state.length_m - (to - from).norm()).abs() < 1e-12);
            assert_eq!(state.rest_length_m, info.slack_length_m);
            // The tension of OpenSim's law at the recorded length and speed.
            let law = Blankevoort1991Ligament::new(info.slack_length_m, info.linear_stiffness_n);
            let f = law.tension(state.length_m, state.rate_m_s);
            assert!(
                (state.force_n - f).abs() <= 1e-9 * f.max(1.0),
                "{}: {} vs {f}",
                info.name,
                state.force_n
            );
            assert!(state.force_n >= 0.0);
        }
    }
    // Lengthening speed: integrated over the run it gives the change of length. (Step by step
    // it agrees only to a few mm/s: the state reads the velocities at the end of the previous
    // step, while the step moves the bodies over 8 substeps whose velocities change, and
    // rapier's stabilisation moves them without a velocity.) A wrong sign, or the centre of
    // mass's velocity taken for the body origin's (ω × 0.2 m), would be far off.
    for i in 0..4 {
        let s = &tr.samples;
        let integral: f64 = s
            .windows(2)
            .map(|w| w[1].ligaments[i].rate_m_s * (w[1].time_s - w[0].time_s))
            .sum();
        let change = s[s.len() - 1].ligaments[i].length_m - s[0].ligaments[i].length_m;
        let name = &tr.ligament_bundles[i].name;
        assert!(
            (integral - change).abs() < 0.1 * change.abs() + 1e-4,
            "{name}: ∫rate {integral} vs Δl {change}"
        );
    }
    // At the start the strains are the reference strains (the seated pose), to the first
    // step's motion.
    let first = &tr.samples[0];
    for (state, e) in first.ligaments.iter().zip(reference) {
        assert!(
            (state.length_m / state.rest_length_m - 1.0 - e).abs() < 1e-3,
            "{state:?} vs {e}"
        );
    }
    // The collaterals carry load from the start (reference strains 4 and 6 %).
    assert!(first.ligaments[2].force_n > 10.0 && first.ligaments[3].force_n > 10.0);
}

#[test]
fn without_ligaments_nothing_is_recorded() {
    let p = common::coarse_default();
    let mut s = settings(LigamentChoice::None);
    s.max_time_s = 0.1;
    let run = SquatSimulation::run(&p, &s, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    assert!(run.trajectory.ligament_bundles.is_empty());
    assert!(
        run.trajectory
            .samples
            .iter()
            .all(|s| s.ligaments.is_empty() && s.mcl.is_none())
    );
    // The setting's earlier boolean form still reads.
    let parsed: SquatSettings = toml::from_str("ligaments = true").unwrap();
    assert_eq!(parsed.ligaments, LigamentChoice::Collaterals);
    let parsed: SquatSettings = toml::from_str("ligaments = \"full\"").unwrap();
    assert_eq!(parsed.ligaments, LigamentChoice::Full);
    let err = toml::from_str::<SquatSettings>("ligaments = \"all\"")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("\"none\", \"collaterals\" or \"full\""),
        "{err}"
    );
}
