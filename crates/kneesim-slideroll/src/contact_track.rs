//! [`ContactTrack`]: one compartment's contact point along the whole run, with the thesis arc
//! lengths (Eqs. 3.52–3.53) and the contact-path arc lengths.

use kneesim_anatomy::Compartment;
use kneesim_trajectory::{ContactSet, Trajectory};
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::tolerances::{MIN_DIRECTION_NORM, MIN_TANGENT_NORM};
use crate::{JointCoordinateSystem, SlideRollSettings, TrackPoint};

/// One compartment's contact over the run, one entry per sample.
///
/// **Contact point.** The normal-force-weighted centroid of the compartment's femur–tibia
/// contact points ([`ContactSet::centroid`] and its femoral/tibial counterparts); with a single
/// loaded point, that point. A sample whose set is empty, carries no normal force, or yields a
/// non-finite centroid or no mean normal has no contact (`None`). Gaps of up to
/// [`SlideRollSettings::max_contact_gap`] such samples are bridged (the increment runs from the last
/// sample before the gap to the first after it: the solver drops a loaded contact for single
/// steps now and then); a longer gap breaks the arc-length integration (no increment spans it).
///
/// **Thesis arc lengths** (Eqs. 3.52–3.53): `s_femur = ∫v_CF·e_C dt`, `s_tibia = ∫v_CT·e_C dt`,
/// trapezoid rule between consecutive samples that both have a contact and a tangent.
///
/// **Tangent e_C.** The chord of the world contact path from the last earlier to the first later
/// sample at least `tangent_chord/2` from the current point (same contact run, at most
/// `tangent_max_half_window` samples away), projected on the tangent plane (⟂ the mean normal,
/// as the split into tangential 3.49–3.50 and normal 3.51 components presumes) and oriented
/// towards the tibia's posterior (so a reversal of the path changes the sign of the increments
/// instead of being counted as forward travel). If the contact point does not move in the world,
/// the tangential part of the relative velocity `v_CF − v_CT` is used, else the previous
/// sample's tangent, else none.
///
/// **Contact-path arc lengths.** Increments of the contact point in each body's own frame,
/// taken along the tangent of the path on that surface: the unit vector ⟂ the body's
/// medio-lateral axis and the contact normal (mean of the two samples' tangents), oriented in
/// the flexion-wise direction `e1 × (p − o)` on the femur and towards the tibia's posterior on
/// the tibia. So a path that goes back and forth nets out, and neither a medio-lateral jump of
/// the centroid (between the ends of a line contact) nor a change of its depth (the centroid of
/// points spread over a curved patch lies inside the surface, more or less as the points
/// change) counts as travel. Where the normal is parallel to the medio-lateral axis the
/// sagittal chord, signed by those directions, is used instead. On a circle the tangent
/// component of a chord at its mid-point tangent is the chord, short of the arc by (Δθ)²/24
/// per step (4e-8 for 1 mrad steps).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactTrack {
    /// The compartment.
    pub compartment: Compartment,
    /// Contact per sample (`None` = no contact).
    pub points: Vec<Option<TrackPoint>>,
    /// Thesis s_femur (m, Eq. 3.52), cumulative within each integration segment.
    pub s_femur: Vec<Option<f64>>,
    /// Thesis s_tibia (m, Eq. 3.53), cumulative within each integration segment.
    pub s_tibia: Vec<Option<f64>>,
    /// Signed contact-path arc length on the femur (m, femur frame), cumulative within a run.
    pub path_femur: Vec<Option<f64>>,
    /// Signed contact-path arc length on the tibia (m, tibia frame), cumulative within a run.
    pub path_tibia: Vec<Option<f64>>,
    thesis_segment: Vec<usize>,
    path_segment: Vec<usize>,
}

struct Raw {
    world: Point3<f64>,
    on_femur: Point3<f64>,
    on_tibia: Point3<f64>,
    normal: Vector3<f64>,
}

fn finite(p: &Point3<f64>) -> bool {
    p.coords.iter().all(|c| c.is_finite())
}

fn raw(set: &ContactSet) -> Option<Raw> {
    let r = Raw {
        world: set.centroid()?,
        on_femur: set.centroid_on_femur()?,
        on_tibia: set.centroid_on_other()?,
        normal: set.mean_normal()?,
    };
    (finite(&r.world)
        && finite(&r.on_femur)
        && finite(&r.on_tibia)
        && r.normal.iter().all(|c| c.is_finite()))
    .then_some(r)
}

/// Contact runs: (first, end exclusive) of stretches that start and end with `Some` and in
/// which no more than `max_gap` consecutive entries are `None`.
fn runs<T>(v: &[Option<T>], max_gap: usize) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    let mut start = None;
    for (i, x) in v.iter().enumerate() {
        match (x.is_some(), start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push((s, i));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, v.len()));
    }
    // Bridge short gaps.
    let mut merged: Vec<(usize, usize)> = Vec::with_capacity(out.len());
    for (a, b) in out {
        match merged.last_mut() {
            Some(last) if a - last.1 <= max_gap => last.1 = b,
            _ => merged.push((a, b)),
        }
    }
    merged
}

fn smooth(raws: &mut [Option<Raw>], half: usize, max_gap: usize) {
    if half == 0 {
        return;
    }
    for (a, b) in runs(raws, max_gap) {
        let pts: Vec<[Vector3<f64>; 3]> = raws[a..b]
            .iter()
            .flatten()
            .map(|r| [r.world.coords, r.on_femur.coords, r.on_tibia.coords])
            .collect();
        for (k, r) in raws[a..b].iter_mut().flatten().enumerate() {
            // Symmetric about k: near the ends of a run the window shrinks on both sides, so a
            // steadily moving contact is not pulled towards the inside of the run.
            let h = half.min(k).min(pts.len() - 1 - k);
            let (lo, hi) = (k - h, k + h + 1);
            let n = (hi - lo) as f64;
            let mut m = [Vector3::zeros(); 3];
            for p in &pts[lo..hi] {
                for c in 0..3 {
                    m[c] += p[c];
                }
            }
            r.world = Point3::from(m[0] / n);
            r.on_femur = Point3::from(m[1] / n);
            r.on_tibia = Point3::from(m[2] / n);
        }
    }
}

fn signed_len(d: Vector3<f64>, reference: Vector3<f64>) -> f64 {
    let l = d.norm();
    if d.dot(&reference) < 0.0 { -l } else { l }
}

/// Arc lengths along a track, one entry per sample (m), and the integration segment each
/// sample belongs to (`usize::MAX` outside).
struct ArcLengths {
    femur: Vec<Option<f64>>,
    tibia: Vec<Option<f64>>,
    segment: Vec<usize>,
}

impl ArcLengths {
    fn new(n: usize) -> Self {
        Self {
            femur: vec![None; n],
            tibia: vec![None; n],
            segment: vec![usize::MAX; n],
        }
    }
}

/// The smoothed contact points with the material velocities of femur and tibia there
/// (Eqs. 3.47, 3.48) and the validity residual (Eq. 3.51); tangents not yet set.
fn material_points(raws: &[Option<Raw>], traj: &Trajectory) -> Vec<Option<TrackPoint>> {
    raws.iter()
        .zip(&traj.samples)
        .map(|(r, s)| {
            r.as_ref().map(|r| {
                let v_femur = s.femur.velocity_at(&r.world);
                let v_tibia = s.tibia.velocity_at(&r.world);
                TrackPoint {
                    world: r.world,
                    on_femur: r.on_femur,
                    on_tibia: r.on_tibia,
                    normal: r.normal,
                    v_femur,
                    v_tibia,
                    tangent: None,
                    v_femur_t: 0.0,
                    v_tibia_t: 0.0,
                    normal_residual: (v_femur - v_tibia).dot(&r.normal),
                }
            })
        })
        .collect()
}

/// The ends `(j, k)` of the chord through sample `i` of the run `[a, b)`: the last earlier and
/// the first later sample at least `half_chord` from it, at most `max_half_window` away.
fn chord_ends(
    points: &[Option<TrackPoint>],
    i: usize,
    (a, b): (usize, usize),
    half_chord: f64,
    max_half_window: usize,
    ri: Point3<f64>,
) -> (usize, usize) {
    let far = |m: usize| points[m].is_some_and(|q| (q.world - ri).norm() >= half_chord);
    let mut j = i;
    while j > a && i - j < max_half_window {
        j -= 1;
        if far(j) {
            break;
        }
    }
    let mut k = i;
    while k + 1 < b && k - i < max_half_window {
        k += 1;
        if far(k) {
            break;
        }
    }
    (j, k)
}

/// Sets the tangent e_C of the world contact path at every point (the chord, else the slip
/// direction, else the previous tangent; oriented posteriorly on the tibia) and the tangential
/// material velocities (Eqs. 3.49, 3.50).
fn assign_tangents(
    points: &mut [Option<TrackPoint>],
    traj: &Trajectory,
    jcs: &JointCoordinateSystem,
    settings: &SlideRollSettings,
    contact_runs: &[(usize, usize)],
) {
    let half_chord = 0.5 * settings.tangent_chord;
    let maxw = settings.tangent_max_half_window.max(1);
    for &(a, b) in contact_runs {
        let mut previous: Option<Vector3<f64>> = None;
        for i in a..b {
            let Some(p) = points[i] else { continue };
            let (j, k) = chord_ends(points, i, (a, b), half_chord, maxw, p.world);
            let nrm = p.normal;
            let tangential = |v: Vector3<f64>| v - nrm * nrm.dot(&v);
            let chord = match (points[k], points[j]) {
                (Some(pk), Some(pj)) => tangential(pk.world - pj.world),
                _ => Vector3::zeros(),
            };
            let posterior = traj.samples[i].tibia.pose.rotation * jcs.tibia_posterior();
            let e = chord
                .try_normalize(MIN_TANGENT_NORM)
                .or_else(|| tangential(p.v_femur - p.v_tibia).try_normalize(MIN_TANGENT_NORM))
                .or_else(|| previous.and_then(|e| tangential(e).try_normalize(MIN_DIRECTION_NORM)))
                .map(|e| if e.dot(&posterior) < 0.0 { -e } else { e });
            previous = e.or(previous);
            if let Some(q) = points[i].as_mut() {
                q.tangent = e;
                if let Some(e) = e {
                    q.v_femur_t = q.v_femur.dot(&e);
                    q.v_tibia_t = q.v_tibia.dot(&e);
                }
            }
        }
    }
}

/// Thesis arc lengths (Eqs. 3.52, 3.53): trapezoid integration of the tangential material
/// velocities within segments where contact and tangent exist, bridging gaps of up to `gap`
/// samples.
fn thesis_arc_lengths(points: &[Option<TrackPoint>], traj: &Trajectory, gap: usize) -> ArcLengths {
    let n = points.len();
    let mut arcs = ArcLengths::new(n);
    let mut seg = 0usize;
    // The last earlier sample with contact and tangent, if within `gap` samples.
    let mut last: Option<(usize, TrackPoint)> = None;
    for (i, p) in points.iter().enumerate() {
        let Some(p) = p.filter(|p| p.tangent.is_some()) else {
            continue;
        };
        match last.filter(|&(j, _)| i - j <= gap + 1) {
            Some((j, q)) => {
                let dt = traj.samples[i].time_s - traj.samples[j].time_s;
                arcs.femur[i] = arcs.femur[j].map(|sf| sf + 0.5 * (q.v_femur_t + p.v_femur_t) * dt);
                arcs.tibia[i] = arcs.tibia[j].map(|st| st + 0.5 * (q.v_tibia_t + p.v_tibia_t) * dt);
                arcs.segment[i] = seg;
            }
            None => {
                seg += 1;
                arcs.femur[i] = Some(0.0);
                arcs.tibia[i] = Some(0.0);
                arcs.segment[i] = seg;
            }
        }
        last = Some((i, p));
    }
    arcs
}

/// Unit tangent of the sagittal path on a surface of (body-frame) normal `nrm`: ⟂ the
/// medio-lateral axis `e1` and the normal, oriented along `forward`.
fn sagittal_tangent(
    e1: &Vector3<f64>,
    nrm: Vector3<f64>,
    forward: Vector3<f64>,
) -> Option<Vector3<f64>> {
    e1.cross(&nrm)
        .try_normalize(MIN_DIRECTION_NORM)
        .map(|t| if t.dot(&forward) < 0.0 { -t } else { t })
}

/// Contact-path arc lengths in each body's frame: increments of the contact point along the
/// path's tangent on each surface (the mean of the tangents at both ends), else along the
/// sagittal projection of the increment; one segment per contact run.
fn path_arc_lengths(
    points: &[Option<TrackPoint>],
    traj: &Trajectory,
    jcs: &JointCoordinateSystem,
    contact_runs: &[(usize, usize)],
) -> ArcLengths {
    let mut arcs = ArcLengths::new(points.len());
    let posterior = jcs.tibia_posterior();
    let e1_femur = jcs.femur_flexion_axis();
    let e1_tibia = jcs.tibia_axes.column(0).into_owned();
    let sagittal = |d: Vector3<f64>, e: &Vector3<f64>| d - e * e.dot(&d);
    let mid = |u: Option<Vector3<f64>>, v: Option<Vector3<f64>>| {
        u.zip(v)
            .and_then(|(u, v)| (u + v).try_normalize(MIN_DIRECTION_NORM))
    };
    for (run, &(a, b)) in contact_runs.iter().enumerate() {
        let (mut pf, mut pt) = (0.0, 0.0);
        type Tangents = (Option<Vector3<f64>>, Option<Vector3<f64>>);
        let mut previous: Option<(TrackPoint, Tangents)> = None;
        for (i, p) in points.iter().enumerate().take(b).skip(a) {
            let Some(p) = *p else { continue };
            let smp = &traj.samples[i];
            let tf = sagittal_tangent(
                &e1_femur,
                smp.femur.pose.rotation.inverse() * p.normal,
                jcs.femur_flexion_direction(&p.on_femur),
            );
            let tt = sagittal_tangent(
                &e1_tibia,
                smp.tibia.pose.rotation.inverse() * p.normal,
                posterior,
            );
            if let Some((q, (tfq, ttq))) = previous.replace((p, (tf, tt))) {
                let df = p.on_femur - q.on_femur;
                let dt = p.on_tibia - q.on_tibia;
                pf += match mid(tf, tfq) {
                    Some(t) => df.dot(&t),
                    None => signed_len(
                        sagittal(df, &e1_femur),
                        jcs.femur_flexion_direction(&nalgebra::center(&p.on_femur, &q.on_femur)),
                    ),
                };
                pt += match mid(tt, ttq) {
                    Some(t) => dt.dot(&t),
                    None => signed_len(sagittal(dt, &e1_tibia), posterior),
                };
            }
            arcs.femur[i] = Some(pf);
            arcs.tibia[i] = Some(pt);
            arcs.segment[i] = run;
        }
    }
    arcs
}

impl ContactTrack {
    /// Builds the track of compartment `c` over the trajectory: smoothed contact points, their
    /// material velocities and tangents, and both kinds of arc length. The trajectory's femur
    /// and tibia states must be finite (checked by
    /// [`SlideRollAnalysis::run`](crate::SlideRollAnalysis)).
    pub fn build(
        traj: &Trajectory,
        c: Compartment,
        jcs: &JointCoordinateSystem,
        settings: &SlideRollSettings,
    ) -> Self {
        let mut raws: Vec<Option<Raw>> =
            traj.samples.iter().map(|s| raw(s.compartment(c))).collect();
        let gap = settings.max_contact_gap;
        let half = traj
            .record_interval_s()
            .map_or(0, |dt| settings.smoothing_half_window_samples(dt));
        smooth(&mut raws, half, gap);
        let mut points = material_points(&raws, traj);
        let contact_runs = runs(&points, gap);
        assign_tangents(&mut points, traj, jcs, settings, &contact_runs);
        let thesis = thesis_arc_lengths(&points, traj, gap);
        let path = path_arc_lengths(&points, traj, jcs, &contact_runs);
        Self {
            compartment: c,
            points,
            s_femur: thesis.femur,
            s_tibia: thesis.tibia,
            path_femur: path.femur,
            path_tibia: path.tibia,
            thesis_segment: thesis.segment,
            path_segment: path.segment,
        }
    }

    /// Thesis increments (Δs_femur, Δs_tibia) from sample `j` to sample `i` (m, Eqs. 3.55–3.56);
    /// `None` unless both lie in the same integration segment.
    pub fn thesis_increment(&self, j: usize, i: usize) -> Option<(f64, f64)> {
        let same = self.thesis_segment.get(i)? == self.thesis_segment.get(j)?;
        (same).then_some(())?;
        Some((
            self.s_femur[i]? - self.s_femur[j]?,
            self.s_tibia[i]? - self.s_tibia[j]?,
        ))
    }

    /// Contact-path increments (Δs_femur, Δs_tibia) from sample `j` to sample `i` (m, each in
    /// its body's frame); `None` unless both lie in the same contact run.
    pub fn path_increment(&self, j: usize, i: usize) -> Option<(f64, f64)> {
        let same = self.path_segment.get(i)? == self.path_segment.get(j)?;
        (same).then_some(())?;
        Some((
            self.path_femur[i]? - self.path_femur[j]?,
            self.path_tibia[i]? - self.path_tibia[j]?,
        ))
    }

    /// Largest |validity residual| of Eq. 3.51 over the samples with contact (m/s); 0 without
    /// contact.
    pub fn max_normal_residual(&self) -> f64 {
        self.points
            .iter()
            .flatten()
            .map(|p| p.normal_residual.abs())
            .fold(0.0, f64::max)
    }

    /// Number of samples with contact.
    pub fn contact_samples(&self) -> usize {
        self.points.iter().flatten().count()
    }
}
