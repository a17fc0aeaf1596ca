//! File I/O shared by every kneesim crate that reads inputs or writes outputs:
//!
//! - [`write_atomically`] / [`write_atomically_with`]: whole-file writes that a crash or an
//!   error cannot leave half done, through one temporary-file naming scheme
//!   ([`TemporaryName`]) that the leftover sweep of `kneesim-job` recognises;
//! - [`OutputMarker`]: the marker by which a tool recognises its own earlier output directory
//!   (and refuses, [`OutputRefusal`], any other that holds files);
//! - [`read_regular_file`]: a whole regular file of bounded size (never a FIFO or device);
//! - [`with_key_suggestion`], [`nearest_name`], [`elide`]: "did you mean `dt_s`?" for serde's
//!   unknown-field errors, and long values cut short in messages.
//!
//! Generic: no kneesim type, no dependency but `thiserror` and `strsim`.
//!
//! ```
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("summary.json");
//! kneesim_io::write_atomically(&path, b"{}")?;
//! assert_eq!(kneesim_io::read_regular_file(&path, 1024)?, b"{}");
//! // Too large for the limit: refused, not read.
//! assert!(kneesim_io::read_regular_file(&path, 1).is_err());
//! let m = "unknown field `dt`, expected `dt_s` or `solver_iterations`";
//! assert!(kneesim_io::with_key_suggestion(m).ends_with("did you mean `dt_s`?"));
//! # Ok(())
//! # }
//! ```
#![warn(missing_docs)]

mod atomic_write;
mod error_chain;
mod key_suggestion;
mod output_marker;
mod read_refusal;
mod regular_file;
mod temporary_name;
mod write_error;

pub use atomic_write::{write_atomically, write_atomically_with};
pub use error_chain::error_chain;
pub use key_suggestion::{MAX_MESSAGE_CHARS, elide, nearest_name, with_key_suggestion};
pub use output_marker::{OutputMarker, OutputRefusal};
pub use read_refusal::ReadRefusal;
pub use regular_file::read_regular_file;
pub use temporary_name::TemporaryName;
pub use write_error::WriteError;
