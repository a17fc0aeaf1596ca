//! The summary rows of Table 4.2 as printed in the thesis.

use crate::ForceValues;

/// "Mean" row of thesis Table 4.2, as printed (BW). Recomputing it from the literature rows
/// gives Fpf 4.233 (printed 4.3); Fpt 3.9, Ftf 5.45 and Fq 5.375 agree.
pub const TABLE_4_2_PRINTED_MEAN: ForceValues = ForceValues {
    fq: 5.37,
    fpt: 3.9,
    fpf: 4.3,
    ftf: 5.45,
};

/// "SD" row of thesis Table 4.2, as printed (BW) (sample standard deviations of the literature
/// rows; recomputed: Fpf 1.865, Fpt 2.163, Ftf 1.462, Fq 2.062 — they agree).
pub const TABLE_4_2_PRINTED_SD: ForceValues = ForceValues {
    fq: 2.06,
    fpt: 2.16,
    fpf: 1.86,
    ftf: 1.46,
};

/// "Present model" row of thesis Table 4.2 at 90° flexion, as printed (BW). The printed
/// equations give Fq 3.497, Fpt 4.025, Fpf 4.942, Ftf 4.968 instead
/// ([`crate::Fekete2013Squat::forces`]; see `DISCREPANCIES.md`).
pub const TABLE_4_2_PRINTED_PRESENT_MODEL: ForceValues = ForceValues {
    fq: 3.52,
    fpt: 3.9,
    fpf: 3.51,
    ftf: 4.86,
};
