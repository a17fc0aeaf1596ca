//! [`ColorScale`]: continuous colour maps for values in [0, 1].

use crate::Rgb;

/// A continuous colour map, piecewise linear between anchor colours.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ColorScale {
    /// Perceptually uniform dark purple → blue → green → yellow (anchors of matplotlib's
    /// viridis at 0, ⅛, … 1); readable in grey and by colour-blind readers.
    #[default]
    Viridis,
    /// Light grey (0) → dark grey (1), for shading surfaces beneath coloured data.
    Greys,
}

const VIRIDIS: [Rgb; 9] = [
    Rgb(68, 1, 84),
    Rgb(71, 44, 122),
    Rgb(59, 81, 139),
    Rgb(44, 113, 142),
    Rgb(33, 144, 141),
    Rgb(39, 173, 129),
    Rgb(92, 200, 99),
    Rgb(170, 220, 50),
    Rgb(253, 231, 37),
];

const GREYS: [Rgb; 2] = [Rgb(240, 240, 240), Rgb(120, 120, 120)];

impl ColorScale {
    /// The colour at `t` (clamped to [0, 1]; NaN gives the colour at 0).
    #[must_use]
    pub fn at(self, t: f64) -> Rgb {
        let anchors: &[Rgb] = match self {
            ColorScale::Viridis => &VIRIDIS,
            ColorScale::Greys => &GREYS,
        };
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let f = t * (anchors.len() - 1) as f64;
        let i = (f.floor() as usize).min(anchors.len() - 2);
        let u = f - i as f64;
        let mix = |a: u8, b: u8| (f64::from(a) + u * (f64::from(b) - f64::from(a))).round() as u8;
        let (a, b) = (anchors[i], anchors[i + 1]);
        Rgb(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
    }

    /// The colour of `value` on the range `[lo, hi]` (`lo` when the range is empty).
    #[must_use]
    pub fn at_value(self, value: f64, lo: f64, hi: f64) -> Rgb {
        let t = if hi > lo {
            (value - lo) / (hi - lo)
        } else {
            0.0
        };
        self.at(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_and_clamping() {
        assert_eq!(ColorScale::Viridis.at(0.0), VIRIDIS[0]);
        assert_eq!(ColorScale::Viridis.at(1.0), VIRIDIS[8]);
        assert_eq!(ColorScale::Viridis.at(7.0), VIRIDIS[8]);
        assert_eq!(ColorScale::Viridis.at(f64::NAN), VIRIDIS[0]);
        assert_eq!(ColorScale::Greys.at(0.5), Rgb(180, 180, 180));
        assert_eq!(ColorScale::Viridis.at_value(5.0, 5.0, 5.0), VIRIDIS[0]);
        // Half-way between two anchors.
        let c = ColorScale::Viridis.at(1.0 / 16.0);
        assert_eq!(c, Rgb(70, 23, 103));
    }
}
