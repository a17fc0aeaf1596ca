//! [`ContactError`]: why a compliant contact could not be built.

/// Errors building a compliant contact from its surfaces.
#[derive(Debug, thiserror::Error)]
pub enum ContactError {
    /// No triangle of the surface faces the contact (or it is empty).
    #[error(
        "the {0} articular surface has no triangle facing its contact partner: check the component's orientation (frame) and placement"
    )]
    EmptySurface(String),
    /// The surface is too large for a height field at this spacing.
    #[error(
        "the {surface} articular surface needs {nodes} height-field nodes at {cell_m} m spacing: check the units (a surface in mm read as m?) or raise grid_cell_m"
    )]
    GridTooLarge {
        /// The surface.
        surface: String,
        /// Nodes needed.
        nodes: usize,
        /// Spacing (m).
        cell_m: f64,
    },
}
