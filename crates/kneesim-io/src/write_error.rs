//! [`WriteError`]: an output file that could not be written.

use std::path::PathBuf;

/// Writing a file atomically failed (creating, filling, syncing or renaming its temporary
/// file, or a path without a file name); the destination is as it was before.
#[derive(Debug, thiserror::Error)]
#[error("writing {} failed: {source}", path.display())]
pub struct WriteError {
    /// The destination path.
    pub path: PathBuf,
    /// The I/O error.
    #[source]
    pub source: std::io::Error,
}
