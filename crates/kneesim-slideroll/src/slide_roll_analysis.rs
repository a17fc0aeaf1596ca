//! [`SlideRollAnalysis`]: the whole post-processing of one trajectory.

use kneesim_anatomy::{Compartment, Side};
use kneesim_trajectory::{ForceRow, Trajectory};
use serde::{Deserialize, Serialize};

use crate::slide_roll_settings::check_bin_width;
use crate::{
    ChiBin, ChiTable, ContactTrack, FlexionTrack, JointCoordinateSystem, MonotonicDescent,
    SlideRollError, SlideRollSettings,
};

/// Largest number of bins a table may have.
const MAX_BINS: f64 = 1.0e6;

/// The post-processed trajectory: flexion tracks, contact tracks per compartment, the monotonic
/// descent, the force rows and the χ table at the settings' bin width.
///
/// **Binning.** Increments between consecutive records of the monotonic descent
/// ([`MonotonicDescent`]) of the chosen flexion measure (per compartment, between consecutive
/// records with contact, within a bridged contact run) go to the bin that contains the mean
/// flexion of their two ends; bins are `[k·w, (k+1)·w)`. Forces and flexions are means over the
/// record samples in the bin (for forces, [`ForceRow::of`] with the trajectory's body weight).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SlideRollAnalysis {
    /// The settings used.
    pub settings: SlideRollSettings,
    /// Leg side.
    pub side: Side,
    /// Joint coordinate system from the landmarks.
    pub jcs: JointCoordinateSystem,
    /// Flexion per sample by both measures.
    pub flexion: FlexionTrack,
    /// Medial contact track.
    pub medial: ContactTrack,
    /// Lateral contact track.
    pub lateral: ContactTrack,
    /// The record samples of the binning flexion.
    pub descent: MonotonicDescent,
    /// Forces per body weight for every sample.
    pub forces: Vec<ForceRow>,
    /// χ table at `settings.bin_width_deg`.
    pub table: ChiTable,
}

fn finite3(v: &nalgebra::Vector3<f64>) -> bool {
    v.iter().all(|c| c.is_finite())
}

fn check(traj: &Trajectory) -> Result<(), SlideRollError> {
    if !(traj.body_weight_n.is_finite() && traj.body_weight_n > 0.0) {
        return Err(SlideRollError::InvalidBodyWeight(traj.body_weight_n));
    }
    if !traj.initial_flexion_rad.is_finite() {
        return Err(SlideRollError::NonFinite {
            index: 0,
            what: "initial flexion",
        });
    }
    let mut last = f64::NEG_INFINITY;
    for (index, s) in traj.samples.iter().enumerate() {
        if !s.time_s.is_finite() {
            return Err(SlideRollError::NonFinite {
                index,
                what: "time",
            });
        }
        if s.time_s < last {
            return Err(SlideRollError::TimeNotIncreasing {
                index,
                time: s.time_s,
            });
        }
        last = s.time_s;
        for (b, what) in [(&s.femur, "femur state"), (&s.tibia, "tibia state")] {
            let ok = finite3(&b.pose.translation.vector)
                && b.pose.rotation.coords.iter().all(|c| c.is_finite())
                && finite3(&b.linvel)
                && finite3(&b.angvel)
                && finite3(&b.com.coords);
            if !ok {
                return Err(SlideRollError::NonFinite { index, what });
            }
        }
    }
    Ok(())
}

#[derive(Default, Clone, Copy)]
struct Mean {
    sum: f64,
    n: usize,
}

impl Mean {
    fn add(&mut self, v: f64) {
        if v.is_finite() {
            self.sum += v;
            self.n += 1;
        }
    }
    fn get(self) -> Option<f64> {
        (self.n > 0).then(|| self.sum / self.n as f64)
    }
}

impl SlideRollAnalysis {
    /// Post-processes a trajectory. Errors on invalid settings, degenerate landmarks, a
    /// non-positive body weight, non-finite femur/tibia states or decreasing times; any other
    /// trajectory (empty, one sample, no contact) gives a result, with `None` where a quantity
    /// is undefined and never a NaN or infinity.
    pub fn run(traj: &Trajectory, settings: &SlideRollSettings) -> Result<Self, SlideRollError> {
        settings.validate()?;
        check(traj)?;
        let jcs = JointCoordinateSystem::from_landmarks(&traj.landmarks, traj.side)?;
        let flexion = FlexionTrack::build(traj, &jcs);
        let medial = ContactTrack::build(traj, Compartment::Medial, &jcs, settings);
        let lateral = ContactTrack::build(traj, Compartment::Lateral, &jcs, settings);
        let descent = MonotonicDescent::of(&flexion.measure(settings.flexion_measure));
        let forces = ForceRow::table(traj);
        let mut out = Self {
            settings: settings.clone(),
            side: traj.side,
            jcs,
            flexion,
            medial,
            lateral,
            descent,
            forces,
            table: ChiTable::default(),
        };
        out.table = out.table_for_width(settings.bin_width_deg)?;
        Ok(out)
    }

    /// The contact track of a compartment.
    pub fn track(&self, c: Compartment) -> &ContactTrack {
        match c {
            Compartment::Medial => &self.medial,
            Compartment::Lateral => &self.lateral,
        }
    }

    /// Largest |Eq. 3.51 residual| of a compartment over the whole run (m/s).
    pub fn max_normal_residual(&self, c: Compartment) -> f64 {
        self.track(c).max_normal_residual()
    }

    /// The χ table re-binned at `bin_width_deg` (°), same settings otherwise.
    pub fn table_for_width(&self, bin_width_deg: f64) -> Result<ChiTable, SlideRollError> {
        check_bin_width(bin_width_deg)?;
        let measure = self.settings.flexion_measure;
        let alpha_deg: Vec<f64> = self
            .flexion
            .measure(measure)
            .iter()
            .map(|a| a.to_degrees())
            .collect();
        let mut table = ChiTable {
            bin_width_deg,
            measure,
            bins: Vec::new(),
        };
        let (Some(&first), Some(&last)) =
            (self.descent.indices.first(), self.descent.indices.last())
        else {
            return Ok(table);
        };
        let grid = BinGrid::new(bin_width_deg, alpha_deg[first], alpha_deg[last])?;
        table.bins = grid.empty_bins();
        for c in Compartment::BOTH {
            self.add_increments(&mut table, &grid, &alpha_deg, c);
        }
        let means = self.add_samples(&mut table, &grid, &alpha_deg);
        let spans = self.flexion_spans(&grid, &alpha_deg);
        let min = self.settings.min_arc_length;
        let min_span = self.settings.min_bin_coverage * bin_width_deg;
        for ((bin, m), span) in table.bins.iter_mut().zip(means).zip(spans) {
            bin.ftf_medial_bw = m[0].get();
            bin.ftf_lateral_bw = m[1].get();
            bin.ftf_bw = m[2].get();
            bin.fq_bw = m[3].get();
            bin.fpt_bw = m[4].get();
            bin.fpf_bw = m[5].get();
            bin.flexion_eq357_deg = m[6].get();
            bin.flexion_gs_deg = m[7].get();
            bin.flexion_difference_deg = m[8].get();
            bin.contact_area_mm2 = [m[9].get(), m[10].get(), m[11].get()];
            bin.medial.finish(min);
            bin.lateral.finish(min);
            // A bin the motion only touches carries a ratio of two tiny arcs.
            if span < min_span {
                for c in [&mut bin.medial, &mut bin.lateral] {
                    c.chi = None;
                    c.chi_path = None;
                }
            }
        }
        Ok(table)
    }

    /// The flexion (°) travelled in each bin: the sum of the steps between consecutive record
    /// samples whose mid-flexion lies in it (the steps whose increments the bin sums).
    fn flexion_spans(&self, grid: &BinGrid, alpha_deg: &[f64]) -> Vec<f64> {
        let mut spans = vec![0.0; grid.count];
        for pair in self.descent.indices.windows(2) {
            let (a, b) = (alpha_deg[pair[0]], alpha_deg[pair[1]]);
            if let Some(k) = grid.bin_of(0.5 * (a + b)) {
                spans[k] += (b - a).abs();
            }
        }
        spans
    }

    /// Adds compartment `c`'s arc-length increments between consecutive records that have the
    /// quantity to the bin of their mid-flexion (so a bridged contact gap adds its increment
    /// there), for both χ definitions.
    fn add_increments(
        &self,
        table: &mut ChiTable,
        grid: &BinGrid,
        alpha_deg: &[f64],
        c: Compartment,
    ) {
        let track = self.track(c);
        let (mut last_thesis, mut last_path): (Option<usize>, Option<usize>) = (None, None);
        for &i in &self.descent.indices {
            if track.s_femur[i].is_some() {
                if let Some(j) = last_thesis
                    && let Some((df, dt)) = track.thesis_increment(j, i)
                    && let Some(b) = grid.bin_of(0.5 * (alpha_deg[j] + alpha_deg[i]))
                {
                    let cb = table.bins[b].compartment_mut(c);
                    cb.ds_femur += df;
                    cb.ds_tibia += dt;
                    cb.increments += 1;
                }
                last_thesis = Some(i);
            }
            if track.path_femur[i].is_some() {
                if let Some(j) = last_path
                    && let Some((df, dt)) = track.path_increment(j, i)
                    && let Some(b) = grid.bin_of(0.5 * (alpha_deg[j] + alpha_deg[i]))
                {
                    let cb = table.bins[b].compartment_mut(c);
                    cb.ds_path_femur += df;
                    cb.ds_path_tibia += dt;
                    cb.path_increments += 1;
                }
                last_path = Some(i);
            }
        }
    }

    /// Counts the record samples of each bin, keeps each compartment's largest validity
    /// residual, and returns the running means of the forces and flexions per bin (in the order
    /// the table's fields are filled).
    fn add_samples(
        &self,
        table: &mut ChiTable,
        grid: &BinGrid,
        alpha_deg: &[f64],
    ) -> Vec<[Mean; 12]> {
        let mut means = vec![[Mean::default(); 12]; table.bins.len()];
        for &i in &self.descent.indices {
            let Some(b) = grid.bin_of(alpha_deg[i]) else {
                continue;
            };
            table.bins[b].samples += 1;
            let f = &self.forces[i];
            let m = &mut means[b];
            let gs = self.flexion.joint[i].flexion.to_degrees();
            let eq = self.flexion.integrated[i].to_degrees();
            for (k, v) in [
                f.ftf_medial_bw,
                f.ftf_lateral_bw,
                f.ftf_bw,
                f.fq_bw,
                f.fpt_bw,
                f.fpf_bw,
                eq,
                gs,
                eq - gs,
            ]
            .into_iter()
            .enumerate()
            {
                m[k].add(v);
            }
            let bin = &mut table.bins[b];
            for (j, (area, peak)) in f
                .contact_area_mm2
                .iter()
                .zip(&f.peak_pressure_mpa)
                .enumerate()
            {
                if let Some(a) = area {
                    m[9 + j].add(*a);
                }
                if let Some(p) = peak.filter(|p| p.is_finite()) {
                    let top = &mut bin.peak_pressure_mpa[j];
                    *top = Some(top.map_or(p, |t| t.max(p)));
                }
            }
            for c in Compartment::BOTH {
                if let Some(p) = &self.track(c).points[i] {
                    let r = p.normal_residual.abs();
                    if r.is_finite() {
                        let cb = table.bins[b].compartment_mut(c);
                        cb.validity_residual = Some(cb.validity_residual.map_or(r, |x| x.max(r)));
                    }
                }
            }
        }
        means
    }

    /// The χ table at each of several bin widths (°), to show how χ depends on the width (see
    /// [`ChiTable`]: wider bins are increment-weighted means of narrower aligned ones).
    pub fn bin_width_study(&self, widths_deg: &[f64]) -> Result<Vec<ChiTable>, SlideRollError> {
        widths_deg
            .iter()
            .map(|&w| self.table_for_width(w))
            .collect()
    }
}

/// The flexion bins `[k·w, (k+1)·w)` for k from ⌊first/w⌋ to ⌊last/w⌋ (°).
struct BinGrid {
    width_deg: f64,
    k0: f64,
    count: usize,
}

impl BinGrid {
    /// The bins from the flexion `first_deg` to `last_deg` at `width_deg`.
    ///
    /// # Errors
    /// [`SlideRollError::TooManyBins`] beyond [`MAX_BINS`].
    fn new(width_deg: f64, first_deg: f64, last_deg: f64) -> Result<Self, SlideRollError> {
        let k0 = (first_deg / width_deg).floor();
        let k1 = (last_deg / width_deg).floor();
        let count = k1 - k0 + 1.0;
        if !(count.is_finite() && count <= MAX_BINS) {
            return Err(SlideRollError::TooManyBins {
                bins: count,
                width_deg,
            });
        }
        Ok(Self {
            width_deg,
            k0,
            count: count as usize,
        })
    }

    /// Empty bins with their flexion ranges and centres.
    fn empty_bins(&self) -> Vec<ChiBin> {
        let w = self.width_deg;
        (0..self.count)
            .map(|k| {
                let lo = (self.k0 + k as f64) * w;
                ChiBin {
                    flexion_deg: lo + 0.5 * w,
                    flexion_lo_deg: lo,
                    flexion_hi_deg: lo + w,
                    ..ChiBin::default()
                }
            })
            .collect()
    }

    /// The bin of flexion `a` (°), if within the grid.
    fn bin_of(&self, a: f64) -> Option<usize> {
        let k = (a / self.width_deg).floor() - self.k0;
        (k >= 0.0 && k < self.count as f64).then_some(k as usize)
    }
}
