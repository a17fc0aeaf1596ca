//! Registration of the embedded font with plotters' `ab_glyph` text backend.

use std::sync::OnceLock;

use plotters::style::{FontStyle, register_font};

use crate::PlotError;

/// Font family name under which the embedded font is registered and which every chart uses.
pub const FONT_FAMILY: &str = "sans-serif";

/// Registers DejaVu Sans (regular and bold; bytes embedded at compile time from the `dejavu`
/// crate) with plotters as `"sans-serif"`, `"serif"` and `"monospace"`, once per process.
///
/// PNG text is rasterised by `ab_glyph` from these bytes, so no system font, fontconfig or
/// network access is needed. SVG output writes `<text font-family="sans-serif">` and leaves
/// the glyphs to the viewer; the embedded font only measures the text for layout there.
///
/// # Errors
/// [`PlotError::Font`] if the embedded bytes are rejected (never expected).
pub fn ensure_fonts_registered() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = REGISTERED.get_or_init(|| {
        ["sans-serif", "serif", "monospace"].iter().all(|family| {
            register_font(family, FontStyle::Normal, dejavu::sans::regular()).is_ok()
                && register_font(family, FontStyle::Bold, dejavu::sans::bold()).is_ok()
        })
    });
    if *ok { Ok(()) } else { Err(PlotError::Font) }
}
