//! One literature prediction of thesis Table 4.2.

use serde::Serialize;

/// One row of Table 4.2 of the Fekete 2013 thesis ("Peak muscle force predictions from
/// literature and present model at 90° of flexion angle"), forces per BW; `None` where the
/// table has "-".
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LiteratureEntry {
    /// Author and year as printed.
    pub author: &'static str,
    /// Model type as printed.
    pub model_type: &'static str,
    /// `Fpf/BW` (BW).
    pub fpf_bw: Option<f64>,
    /// `Fpt/BW` (BW).
    pub fpt_bw: Option<f64>,
    /// `Ftf/BW` (BW).
    pub ftf_bw: Option<f64>,
    /// `Fq/BW` (BW).
    pub fq_bw: Option<f64>,
}

impl LiteratureEntry {
    const fn new(
        author: &'static str,
        model_type: &'static str,
        fpf_bw: Option<f64>,
        fpt_bw: Option<f64>,
        ftf_bw: Option<f64>,
        fq_bw: Option<f64>,
    ) -> Self {
        Self {
            author,
            model_type,
            fpf_bw,
            fpt_bw,
            ftf_bw,
            fq_bw,
        }
    }
}

/// The twelve literature rows of thesis Table 4.2 (p. 126), as printed.
pub const TABLE_4_2_LITERATURE: [LiteratureEntry; 12] = [
    LiteratureEntry::new(
        "Mason et al., 2008",
        "Hinge",
        Some(5.4),
        Some(4.5),
        None,
        Some(7.1),
    ),
    LiteratureEntry::new(
        "Dahlkvist et al., 1982",
        "Hinge",
        Some(7.4),
        None,
        Some(5.1),
        Some(5.3),
    ),
    LiteratureEntry::new(
        "Steele et al., 2012",
        "Hinge (OpenSim)",
        None,
        None,
        Some(7.6),
        Some(9.6),
    ),
    LiteratureEntry::new(
        "Essinger et al., 1989",
        "Three-dimensional",
        None,
        None,
        None,
        Some(4.7),
    ),
    LiteratureEntry::new(
        "Kulas et al., 2012",
        "Inverse dynamics",
        None,
        None,
        None,
        Some(4.1),
    ),
    LiteratureEntry::new(
        "Sharma et al., 2008",
        "Inverse dynamics",
        Some(2.7),
        Some(1.5),
        None,
        Some(3.0),
    ),
    LiteratureEntry::new(
        "Frohm et al., 2007",
        "Inverse dynamics",
        None,
        Some(5.7),
        None,
        None,
    ),
    LiteratureEntry::new(
        "Escamilla et al., 2008",
        "Inverse dynamics",
        Some(3.5),
        None,
        None,
        None,
    ),
    LiteratureEntry::new(
        "Komistek et al., 2005",
        "Inverse dynamics",
        Some(2.5),
        None,
        None,
        None,
    ),
    LiteratureEntry::new(
        "Nagura et al., 2006",
        "EMG",
        None,
        None,
        Some(4.7),
        Some(4.5),
    ),
    LiteratureEntry::new(
        "Zheng et al., 1998",
        "EMG",
        None,
        None,
        Some(4.4),
        Some(4.7),
    ),
    LiteratureEntry::new(
        "Churchill et al., 2001",
        "Oxford",
        Some(3.9),
        None,
        None,
        None,
    ),
];
