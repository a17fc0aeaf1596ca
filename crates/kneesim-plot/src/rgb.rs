//! Colours.

/// An sRGB colour, 8 bits per channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// A colour-blind-safe default palette (Okabe & Ito 2008), used in series order when a
    /// series has no explicit colour.
    pub const PALETTE: [Rgb; 8] = [
        Rgb(0, 114, 178),   // blue
        Rgb(213, 94, 0),    // vermillion
        Rgb(0, 158, 115),   // bluish green
        Rgb(204, 121, 167), // reddish purple
        Rgb(230, 159, 0),   // orange
        Rgb(86, 180, 233),  // sky blue
        Rgb(0, 0, 0),       // black
        Rgb(240, 228, 66),  // yellow
    ];

    /// The palette colour for series number `index` (cycling).
    #[must_use]
    pub fn palette(index: usize) -> Rgb {
        Self::PALETTE[index % Self::PALETTE.len()]
    }

    pub(crate) fn to_plotters(self) -> plotters::style::RGBColor {
        plotters::style::RGBColor(self.0, self.1, self.2)
    }
}
