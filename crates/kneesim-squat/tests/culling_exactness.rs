//! The compliant contacts' culling (element clusters, the motion-keyed recheck schedule, the
//! active margin) is exact on a real squat: along the body states of a coarse default squat
//! through its descent, the three contacts give the loads of an evaluation of every candidate
//! at every step, bit for bit, while evaluating far fewer elements. Evaluated at the squat's
//! contact updates only (every fourth step, larger motions between evaluations), they also give
//! the loads of contacts built afresh at that state, which carry nothing over from earlier
//! evaluations.

mod common;

use kneesim_contact::ElasticFoundationSettings;
use kneesim_prosthesis::{ContactSurfaces, CropSettings};
use kneesim_squat::{CompliantContacts, SquatSettings, SquatSimulation};

#[test]
fn the_culled_contacts_give_the_loads_of_all_candidates_along_a_squat() {
    let p = common::coarse_default();
    // The load ramp and the first ~15° of the descent.
    let settings = SquatSettings {
        max_time_s: 0.55,
        ..SquatSettings::default()
    };
    let run = SquatSimulation::run(&p, &settings, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    let samples = &run.trajectory.samples;
    let last = samples.last().unwrap();
    let flexion = last.femur.flexion_relative_to(&last.tibia).to_degrees();
    assert!(flexion > 28.0, "the squat only reached {flexion}°");
    let surfaces = ContactSurfaces::new(&p, &CropSettings::default());
    let mut culled = CompliantContacts::new(&surfaces, &p.contact_material, &settings).unwrap();
    // Every candidate evaluated at every step: the active margin is the search margin.
    let ef = settings.elastic_foundation;
    let every = SquatSettings {
        elastic_foundation: ElasticFoundationSettings {
            active_margin_m: ef.search_margin_m,
            ..ef
        },
        ..settings
    };
    let pristine = CompliantContacts::new(&surfaces, &p.contact_material, &every).unwrap();
    let mut reference = pristine.clone();
    let mut at_updates = culled.clone();
    let update = settings.solver.contact_update_steps();
    let mut fresh_checks = 0;
    let mut loaded = [0usize; 3];
    for (k, s) in samples.iter().enumerate() {
        let a = reference.evaluate(&s.femur, &s.tibia, &s.patella, None);
        let b = culled.evaluate(&s.femur, &s.tibia, &s.patella, None);
        if k % update == 0 {
            let c = at_updates.evaluate(&s.femur, &s.tibia, &s.patella, None);
            if k % (5 * update) == 0 {
                let f = pristine
                    .clone()
                    .evaluate(&s.femur, &s.tibia, &s.patella, None);
                for (x, y) in [
                    (&f.medial, &c.medial),
                    (&f.lateral, &c.lateral),
                    (&f.patellofemoral, &c.patellofemoral),
                ] {
                    assert_eq!(
                        x, y,
                        "sample {k}: built afresh against every {update} steps"
                    );
                }
                fresh_checks += 1;
            }
        }
        for (i, (x, y)) in [
            (&a.medial, &b.medial),
            (&a.lateral, &b.lateral),
            (&a.patellofemoral, &b.patellofemoral),
        ]
        .into_iter()
        .enumerate()
        {
            assert_eq!(x, y, "sample {k}, contact {i}");
            if x.normal_stiffness_n_per_m > 0.0 {
                loaded[i] += 1;
            }
        }
    }
    let n = samples.len();
    assert!(
        fresh_checks > n / (10 * update),
        "{fresh_checks} checks from scratch"
    );
    assert!(
        loaded.iter().all(|&l| l > n * 9 / 10),
        "loaded in {loaded:?} of {n} samples"
    );
    let (r, c) = (reference.statistics(), culled.statistics());
    assert_eq!(r.loaded, c.loaded);
    assert!(
        c.evaluated * 2 < r.evaluated,
        "culled {} against {} element evaluations",
        c.evaluated,
        r.evaluated
    );
}
