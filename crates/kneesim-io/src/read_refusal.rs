//! [`ReadRefusal`]: why a bounded read of a regular file refused or failed.

/// Why [`read_regular_file`](crate::read_regular_file) refused or failed.
#[derive(Debug)]
pub enum ReadRefusal {
    /// Not a regular file: what it is.
    NotARegularFile(&'static str),
    /// Larger than the limit: its size and the limit (bytes).
    TooLarge(u64, u64),
    /// The read itself failed.
    Io(std::io::Error),
}

impl std::fmt::Display for ReadRefusal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReadRefusal::NotARegularFile(kind) => {
                write!(
                    f,
                    "not a regular file but a {kind}: give the path of a file"
                )
            }
            ReadRefusal::TooLarge(bytes, limit) => {
                write!(f, "{bytes} bytes, more than the limit of {limit} bytes")
            }
            ReadRefusal::Io(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ReadRefusal {}

impl From<ReadRefusal> for std::io::Error {
    /// The I/O error itself, or an `InvalidData` error saying why the file was refused.
    fn from(refusal: ReadRefusal) -> Self {
        match refusal {
            ReadRefusal::Io(e) => e,
            other => std::io::Error::new(std::io::ErrorKind::InvalidData, other.to_string()),
        }
    }
}
