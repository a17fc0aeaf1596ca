//! Reading STL: format detection ([`parse_stl`]) and file loading ([`read_stl_file`]).

use std::path::Path;

use kneesim_io::ReadRefusal;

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

/// What a file that is text looks like (and advice for it), or `None` for binary data:
/// UTF-16 (a byte-order mark, or every other byte NUL among printable ASCII), a TOML file
/// (a `[table]` or `key = value` line), or other UTF-8 text without control characters.
fn text_kind(bytes: &[u8]) -> Option<(&'static str, &'static str)> {
    const UTF16_HINT: &str = "; re-save it as ASCII/UTF-8 or export a binary STL";
    if bytes.starts_with(&[0xff, 0xfe]) || bytes.starts_with(&[0xfe, 0xff]) {
        return Some(("UTF-16 text", UTF16_HINT));
    }
    let head = &bytes[..bytes.len().min(512)];
    let printable = |b: u8| (0x20..0x7f).contains(&b) || matches!(b, b'\t' | b'\n' | b'\r');
    let interleaved = |nul_at: usize| {
        head.len() >= 8
            && head.iter().enumerate().all(|(i, &b)| {
                if i % 2 == nul_at {
                    b == 0
                } else {
                    printable(b)
                }
            })
    };
    if interleaved(0) || interleaved(1) {
        return Some(("UTF-16 text", UTF16_HINT));
    }
    let text = std::str::from_utf8(bytes).ok()?;
    if text.trim().is_empty()
        || text
            .chars()
            .any(|c| c.is_control() && !matches!(c, '\t' | '\n' | '\r'))
    {
        return None;
    }
    let toml_like = text.lines().map(str::trim).any(|l| {
        (l.starts_with('[') && l.ends_with(']'))
            || l.split_once('=').is_some_and(|(k, _)| {
                let k = k.trim().trim_matches('"');
                !k.is_empty()
                    && k.chars()
                        .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c))
            })
    });
    Some(if toml_like {
        (
            "a TOML file",
            "; if it is the prosthesis manifest, give it as the prosthesis (not as a component's STL)",
        )
    } else {
        ("a text file", "")
    })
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
        StlFormat::Binary => {
            // Text that is no ASCII STL and whose length fits no binary one: say what it is
            // rather than quoting a triangle count read from its first characters.
            let exact =
                declared_count(bytes).is_some_and(|n| expected_len(n) == bytes.len() as u64);
            match (exact, text_kind(bytes)) {
                (false, Some((kind, hint))) => Err(MeshError::NotAnStl {
                    origin: origin.to_owned(),
                    kind,
                    hint,
                }),
                _ => parse_binary(bytes, origin),
            }
        }
        StlFormat::Ascii => {
            let end = bytes.iter().rposition(|&b| b != 0).map_or(0, |i| i + 1);
            AsciiStlParser::new(bytes.get(..end).unwrap_or_default(), origin).parse()
        }
    }
}

/// Largest STL file read by [`read_stl_file`] (bytes): 512 MiB, ten million triangles in
/// binary, far beyond any implant scan (15k–60k triangles, 1–3 MB binary).
pub const MAX_STL_BYTES: u64 = 512 * 1024 * 1024;

/// Reads and parses the STL file at `path` (see [`parse_stl`]); errors name the path. Only
/// regular files of at most [`MAX_STL_BYTES`] are read.
///
/// # Errors
/// [`MeshError::NotARegularFile`] for a FIFO, device, socket or directory,
/// [`MeshError::FileTooLarge`] above the limit, [`MeshError::Io`] if the file cannot be read,
/// otherwise as [`parse_stl`].
pub fn read_stl_file(path: &Path) -> Result<StlDocument, MeshError> {
    read_stl_file_with_limit(path, MAX_STL_BYTES)
}

/// [`read_stl_file`] with another size limit (bytes).
///
/// # Errors
/// As [`read_stl_file`].
pub fn read_stl_file_with_limit(path: &Path, max_bytes: u64) -> Result<StlDocument, MeshError> {
    let origin = path.display().to_string();
    let bytes = kneesim_io::read_regular_file(path, max_bytes)
        .map_err(|e| refusal_error(e, origin.clone()))?;
    parse_stl(&bytes, &origin)
}

/// The [`MeshError`] of a refused or failed read of the STL file `origin`.
fn refusal_error(refusal: ReadRefusal, origin: String) -> MeshError {
    match refusal {
        ReadRefusal::NotARegularFile(kind) => MeshError::NotARegularFile { origin, kind },
        ReadRefusal::TooLarge(bytes, limit) => MeshError::FileTooLarge {
            origin,
            bytes,
            limit,
        },
        ReadRefusal::Io(source) => MeshError::Io {
            origin,
            cause: source,
        },
    }
}
