//! How a series line is stroked.

/// Stroke pattern of a series line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum LinePattern {
    /// Continuous line.
    #[default]
    Solid,
    /// Dashes of 8 px separated by 5 px gaps.
    Dashed,
}
