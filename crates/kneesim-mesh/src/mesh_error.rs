//! [`MeshError`]: everything that can go wrong while reading an STL file.

use thiserror::Error;

/// Why an STL file could not be read. Every variant names the file (`origin`, as passed to
/// [`crate::parse_stl`]) and says how to fix the problem.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum MeshError {
    /// The file could not be read from disk.
    #[error("{origin}: cannot read file: {cause} (check the path and permissions)")]
    Io {
        /// File name.
        origin: String,
        /// Underlying I/O error.
        cause: std::io::Error,
    },

    /// The path is not a regular file (a FIFO, a device, a socket, a directory): reading it
    /// could block forever or never end.
    #[error("{origin}: not a regular file but a {kind}: give the path of an STL file")]
    NotARegularFile {
        /// File name.
        origin: String,
        /// What it is instead.
        kind: &'static str,
    },

    /// The file is larger than any implant mesh needs.
    #[error(
        "{origin}: {bytes} bytes is larger than the {limit}-byte limit for an STL file (a 60k-triangle scan is 3 MB binary, 15 MB ASCII): decimate the mesh, or raise the limit with read_stl_file_with_limit"
    )]
    FileTooLarge {
        /// File name.
        origin: String,
        /// Its size.
        bytes: u64,
        /// The limit.
        limit: u64,
    },

    /// The file is text (or UTF-16 text) that is not an ASCII STL, and its length does not fit
    /// a binary STL: a manifest, a note or a UTF-16 export given as the mesh.
    #[error(
        "{origin}: not an STL file but {kind}: give the implant's STL export (binary, or ASCII text starting with `solid`){hint}"
    )]
    NotAnStl {
        /// File name.
        origin: String,
        /// What it looks like (`a text file`, `UTF-16 text`, `a TOML file`).
        kind: &'static str,
        /// More advice for this kind (may be empty).
        hint: &'static str,
    },

    /// The file has no content (zero bytes, or only whitespace).
    #[error("{origin}: file is empty (re-export the mesh from CAD; the export may have failed)")]
    EmptyFile {
        /// File name.
        origin: String,
    },

    /// The file parsed but contains no triangle at all.
    #[error(
        "{origin}: {format} STL contains no triangles (re-export the part; check that the right \
         body was selected for export)"
    )]
    NoTriangles {
        /// File name.
        origin: String,
        /// `"ASCII"` or `"binary"`.
        format: &'static str,
    },

    /// Not an ASCII STL and shorter than the 84-byte binary header plus count.
    #[error(
        "{origin}: not an ASCII STL (does not start with `solid`) and only {actual_bytes} bytes \
         long, shorter than the 84-byte binary STL header; the file is truncated or not an STL"
    )]
    TooShort {
        /// File name.
        origin: String,
        /// File length in bytes.
        actual_bytes: u64,
    },

    /// Binary STL whose triangle count needs more bytes than the file has.
    #[error(
        "{origin}: binary STL header declares {declared_triangles} triangles, which needs \
         {expected_bytes} bytes, but the file has only {actual_bytes} bytes (room for \
         {complete_triangles} complete triangles); the file was truncated (re-copy or \
         re-export it) or its header count is corrupt"
    )]
    BinaryTruncated {
        /// File name.
        origin: String,
        /// Triangle count in the header.
        declared_triangles: u32,
        /// `84 + 50 * declared_triangles`.
        expected_bytes: u64,
        /// Actual file length in bytes.
        actual_bytes: u64,
        /// How many whole 50-byte triangle records the file holds after the header.
        complete_triangles: u64,
    },

    /// Binary STL that holds only whole triangle records, but fewer than its header count: the
    /// count field is corrupt (or the file was cut exactly at a record boundary).
    #[error(
        "{origin}: binary STL header declares {declared_triangles} triangles, but the file holds \
         exactly {complete_triangles} whole triangle records ({actual_bytes} bytes); the header \
         count is corrupt or the file was cut (re-export the mesh; a tool that rewrites the \
         count, e.g. re-saving in a mesh editor, also fixes it)"
    )]
    BinaryCountTooLarge {
        /// File name.
        origin: String,
        /// Triangle count in the header.
        declared_triangles: u32,
        /// Whole 50-byte records after the header.
        complete_triangles: u64,
        /// Actual file length in bytes.
        actual_bytes: u64,
    },

    /// ASCII STL with a token that does not fit the grammar.
    #[error(
        "{origin}: line {line}: expected {expected}, found {found} (fix or delete that line, or \
         re-export the file as binary STL)"
    )]
    AsciiSyntax {
        /// File name.
        origin: String,
        /// 1-based line number.
        line: usize,
        /// What the parser was looking for.
        expected: String,
        /// What it found (shortened, lossy UTF-8).
        found: String,
    },

    /// ASCII STL that ends inside a solid or facet.
    #[error(
        "{origin}: line {line}: file ends inside {context}; the file was truncated (re-copy or \
         re-export it)"
    )]
    AsciiUnexpectedEnd {
        /// File name.
        origin: String,
        /// 1-based line number of the end of the file.
        line: usize,
        /// What was open, e.g. `"a facet"`.
        context: &'static str,
    },

    /// A vertex coordinate is NaN or infinite.
    #[error(
        "{origin}: triangle {triangle} of solid {solid}{} has a non-finite (NaN or infinite) \
         vertex coordinate; repair or re-export the mesh in CAD",
        fmt_line(*.line)
    )]
    NonFiniteCoordinate {
        /// File name.
        origin: String,
        /// 0-based solid index within the file (always 0 for binary STL).
        solid: usize,
        /// 0-based triangle index within that solid.
        triangle: usize,
        /// 1-based line number for ASCII files.
        line: Option<usize>,
    },

    /// More distinct vertices than a `u32` index can address.
    #[error(
        "{origin}: more than 4294967295 distinct vertices in one solid; split the part into \
         several files"
    )]
    TooManyVertices {
        /// File name.
        origin: String,
    },
}

/// `" (line N)"` or nothing.
fn fmt_line(line: Option<usize>) -> String {
    line.map(|l| format!(" (line {l})")).unwrap_or_default()
}
