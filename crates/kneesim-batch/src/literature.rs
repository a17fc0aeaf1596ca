//! Published sliding-rolling numbers drawn beside the batch's average (thesis Fig. 4.19).

use kneesim_analytic::CubicFit;

/// Thesis Eq. 4.3 (Fekete 2013): the average of the medial χ cubics of four prostheses
/// (SZIU, Biotech TP, Biotech TP P/S, BioMet Oxford; DePuy excluded as constant), valid
/// 20°–120°, α in degrees: `χ(α) = −5.16e−7·α³ + 1.235e−4·α² − 4.113e−3·α + 0.226`.
pub const FEKETE2013_EQ_4_3: CubicFit = CubicFit::new(0.226, -4.113e-3, 1.235e-4, -5.16e-7, None);

/// A published value over a flexion range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiteratureRange {
    /// Legend text with the source.
    pub label: &'static str,
    /// Flexion range (°).
    pub flexion_deg: [f64; 2],
    /// Lower and upper value (equal for a single number), as a sliding-rolling ratio
    /// (0 rolling, 1 sliding).
    pub chi: [f64; 2],
}

/// The literature numbers of `docs/model.md` §1 / thesis 2.3 that come with flexion ranges:
/// Nägerl et al. 2008 Table 2.4 (loaded knee, medial compartment; their rolling ratio ρ drawn
/// as 1 − ρ, as the thesis's Fig. 2.59 does) and the 0.3–0.46 that wear-test rigs apply over
/// 0°–30° (Hollman et al. 2002, Van Citters et al. 2007). Wilson et al. 1998 give only a
/// maximum (0.40–0.45) and Hollman et al. 2002 only a figure, so they are quoted in the
/// report, not drawn.
pub const LITERATURE_RANGES: [LiteratureRange; 3] = [
    LiteratureRange {
        label: "Nägerl 2008 loaded medial, 1 − ρ (0–20°)",
        flexion_deg: [0.0, 20.0],
        chi: [0.04, 0.04],
    },
    LiteratureRange {
        label: "Nägerl 2008 loaded medial, 1 − ρ (45–90°)",
        flexion_deg: [45.0, 90.0],
        chi: [0.9, 0.9],
    },
    LiteratureRange {
        label: "wear-test rigs 0.3–0.46 (0–30°; Hollman 2002, Van Citters 2007)",
        flexion_deg: [0.0, 30.0],
        chi: [0.3, 0.46],
    },
];
