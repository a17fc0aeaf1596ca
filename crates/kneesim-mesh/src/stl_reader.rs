//! Reading STL: format detection ([`parse_stl`]) and file loading ([`read_stl_file`]).

use std::path::Path;

use crate::MeshError;
use crate::ascii_stl_parser::AsciiStlParser;
use crate::binary_stl::{declared_count, expected_len, parse_binary};
use crate::stl_document::{StlDocument, StlFormat};

/// Decides whether `bytes` are ASCII or binary STL.
///
/// Binary wins when the header count matches the file length exactly (even if the header
/// starts with `solid`, as many exporters write). Otherwise the file is ASCII if it starts
/// with `solid` (after an optional byte-order mark and whitespace, any case) and contains no
/// control bytes other than whitespace and trailing NUL padding; else binary.
pub fn detect_stl_format(bytes: &[u8]) -> StlFormat {
    if let Some(n) = declared_count(bytes)
        && expected_len(n) == bytes.len() as u64
    {
        return StlFormat::Binary;
    }
    let text = bytes.strip_prefix(&[0xef, 0xbb, 0xbf]).unwrap_or(bytes);
    let text = text.trim_ascii_start();
    let starts_solid = text
        .get(..5)
        .is_some_and(|s| s.eq_ignore_ascii_case(b"solid"));
    if starts_solid && looks_textual(bytes) {
        StlFormat::Ascii
    } else {
        StlFormat::Binary
    }
}

/// No control bytes except whitespace; NULs allowed only as trailing padding.
fn looks_textual(bytes: &[u8]) -> bool {
    let end = bytes.iter().rposition(|&b| b != 0).map_or(0, |i| i + 1);
    bytes
        .get(..end)
        .unwrap_or_default()
        .iter()
        .all(|&b| !(b < 0x20 || b == 0x7f) || matches!(b, b'\t' | b'\n' | b'\r' | 0x0b | 0x0c))
}

/// Parses an STL file held in memory; `origin` (usually the file name) is quoted in errors.
///
/// ASCII and binary are told apart by [`detect_stl_format`]. Vertex coordinates are converted
/// to `f64` without changing their unit; bit-identical vertices within a solid are shared.
/// Never panics, whatever the bytes; allocation is bounded by the input length.
///
/// # Errors
/// Any [`MeshError`] except [`MeshError::Io`]: empty input, no triangles, truncated binary
/// (the header count needs more bytes than there are), ASCII syntax errors (with line number),
/// NaN/infinite coordinates (with triangle index).
pub fn parse_stl(bytes: &[u8], origin: &str) -> Result<StlDocument, MeshError> {
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(MeshError::EmptyFile {
            origin: origin.to_owned(),
        });
    }
    match detect_stl_format(bytes) {
        StlFormat::Binary => parse_binary(bytes, origin),
        StlFormat::Ascii => {
            let end = bytes.iter().rposition(|&b| b != 0).map_or(0, |i| i + 1);
            AsciiStlParser::new(bytes.get(..end).unwrap_or_default(), origin).parse()
        }
    }
}

/// Reads and parses the STL file at `path` (see [`parse_stl`]); errors name the path.
///
/// # Errors
/// [`MeshError::Io`] if the file cannot be read, otherwise as [`parse_stl`].
pub fn read_stl_file(path: &Path) -> Result<StlDocument, MeshError> {
    let origin = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| MeshError::Io {
        origin: origin.clone(),
        source,
    })?;
    parse_stl(&bytes, &origin)
}
