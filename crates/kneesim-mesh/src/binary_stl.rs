//! Binary STL: reading (bounds-checked, never trusting the header count) and writing.
//!
//! Layout: 80-byte header, little-endian `u32` triangle count, then per triangle 50 bytes:
//! normal (3 × `f32`), three vertices (9 × `f32`), `u16` attribute byte count.

use std::io::{self, Write};

use nalgebra::Point3;

use crate::MeshError;
use crate::stl_document::{NamedSolid, StlDocument, StlFormat};
use crate::surface_mesh::SurfaceMesh;
use crate::vertex_welder::VertexWelder;

/// Bytes before the first triangle record.
pub(crate) const HEADER_LEN: usize = 84;
/// Bytes per triangle record.
pub(crate) const RECORD_LEN: usize = 50;

/// Length in bytes of a binary STL with `count` triangles.
pub(crate) fn expected_len(count: u32) -> u64 {
    HEADER_LEN as u64 + RECORD_LEN as u64 * u64::from(count)
}

/// The triangle count stored at bytes 80..84, if the file is that long.
pub(crate) fn declared_count(bytes: &[u8]) -> Option<u32> {
    let c = bytes.get(80..HEADER_LEN)?;
    Some(u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
}

/// Little-endian `f32` at `offset` of a 50-byte record (offsets are constants below 48).
fn f32_at(rec: &[u8], offset: usize) -> f32 {
    match rec.get(offset..offset + 4) {
        Some(b) => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
        None => f32::NAN,
    }
}

/// Parses `bytes` as binary STL.
pub(crate) fn parse_binary(bytes: &[u8], origin: &str) -> Result<StlDocument, MeshError> {
    let actual_bytes = bytes.len() as u64;
    let (Some(header_bytes), Some(declared)) = (bytes.get(..80), declared_count(bytes)) else {
        return Err(MeshError::TooShort {
            origin: origin.to_owned(),
            actual_bytes,
        });
    };
    let body = bytes.get(HEADER_LEN..).unwrap_or_default();
    let mut warnings = Vec::new();
    let count = record_count(declared, body, origin, actual_bytes, &mut warnings)?;
    let used = count * RECORD_LEN;
    if body.len() > used {
        warnings.push(format!(
            "{} bytes after the last of the {count} triangles ignored",
            body.len() - used
        ));
    }
    if count == 0 {
        return Err(MeshError::NoTriangles {
            origin: origin.to_owned(),
            format: "binary",
        });
    }
    let mesh = read_records(body.get(..used).unwrap_or_default(), count, origin)?;
    let header = String::from_utf8_lossy(header_bytes)
        .trim_end_matches(|c: char| c == '\0' || c.is_whitespace())
        .to_owned();
    Ok(StlDocument {
        format: StlFormat::Binary,
        solids: vec![NamedSolid { name: None, mesh }],
        header,
        warnings,
    })
}

/// How many triangle records to read: the header's count if the body (the bytes after the
/// header) holds that many, every complete record when the header says 0 and the body is
/// whole records (with a warning); otherwise the error naming the mismatch.
fn record_count(
    declared: u32,
    body: &[u8],
    origin: &str,
    actual_bytes: u64,
    warnings: &mut Vec<String>,
) -> Result<usize, MeshError> {
    let complete = body.len() / RECORD_LEN;
    if declared == 0 && complete > 0 && body.len().is_multiple_of(RECORD_LEN) {
        warnings.push(format!(
            "header declares 0 triangles but the file holds exactly {complete} triangle \
             records; read them all"
        ));
        Ok(complete)
    } else if (declared as usize) <= complete {
        Ok(declared as usize)
    } else if body.len().is_multiple_of(RECORD_LEN) && complete > 0 {
        Err(MeshError::BinaryCountTooLarge {
            origin: origin.to_owned(),
            declared_triangles: declared,
            complete_triangles: complete as u64,
            actual_bytes,
        })
    } else {
        Err(MeshError::BinaryTruncated {
            origin: origin.to_owned(),
            declared_triangles: declared,
            expected_bytes: expected_len(declared),
            actual_bytes,
            complete_triangles: complete as u64,
        })
    }
}

/// The mesh of `count` triangle records (file units, bit-identical vertices shared); an
/// error for a non-finite coordinate or too many vertices.
fn read_records(records: &[u8], count: usize, origin: &str) -> Result<SurfaceMesh, MeshError> {
    // `count` is bounded by the file length, so these allocations are too.
    let mut welder = VertexWelder::new(0.0, count / 2 + 3);
    let mut triangles = Vec::with_capacity(count);
    for (i, rec) in records.chunks_exact(RECORD_LEN).enumerate() {
        let mut tri = [0u32; 3];
        for (k, slot) in tri.iter_mut().enumerate() {
            let o = 12 + 12 * k;
            let p = [f32_at(rec, o), f32_at(rec, o + 4), f32_at(rec, o + 8)];
            if !p.iter().all(|c| c.is_finite()) {
                return Err(MeshError::NonFiniteCoordinate {
                    origin: origin.to_owned(),
                    solid: 0,
                    triangle: i,
                    line: None,
                });
            }
            let p = Point3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
            *slot = welder.insert(p).ok_or_else(|| MeshError::TooManyVertices {
                origin: origin.to_owned(),
            })?;
        }
        triangles.push(tri);
    }
    Ok(SurfaceMesh::new(welder.into_points(), triangles))
}

/// Writes `mesh` as binary STL.
///
/// `header` is stored in the 80-byte header (cut at a character boundary to fit, padded with
/// NULs); avoid starting it with `solid`, which confuses some other readers (this crate's
/// reader copes). Coordinates are written as `f32` in the mesh's unit; the stored normals are
/// the unit right-hand-rule normals (zero for degenerate triangles); attribute bytes are 0.
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] — before anything is written — if a triangle indexes a
/// missing vertex, a used coordinate is not finite as `f32`, or there are more than
/// `u32::MAX` triangles; otherwise any error of `w`.
pub fn write_stl_binary(w: &mut impl Write, mesh: &SurfaceMesh, header: &str) -> io::Result<()> {
    let count = u32::try_from(mesh.triangles.len()).map_err(|_| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            "more than u32::MAX triangles for binary STL",
        )
    })?;
    check_writable(mesh, true)?;

    let mut head = [0u8; HEADER_LEN];
    let mut n = header.len().min(80);
    while !header.is_char_boundary(n) {
        n -= 1;
    }
    head[..n].copy_from_slice(&header.as_bytes()[..n]);
    head[80..].copy_from_slice(&count.to_le_bytes());

    const CHUNK: usize = 1 << 16;
    let mut buf = Vec::with_capacity(CHUNK + RECORD_LEN);
    buf.extend_from_slice(&head);
    for i in 0..mesh.triangles.len() {
        let normal = mesh.triangle_unit_normal(i);
        for c in normal.iter() {
            buf.extend_from_slice(&(*c as f32).to_le_bytes());
        }
        for p in mesh.triangle(i) {
            for c in p.coords.iter() {
                buf.extend_from_slice(&(*c as f32).to_le_bytes());
            }
        }
        buf.extend_from_slice(&0u16.to_le_bytes());
        if buf.len() >= CHUNK {
            w.write_all(&buf)?;
            buf.clear();
        }
    }
    w.write_all(&buf)?;
    w.flush()
}

/// Checks that every triangle's indices are valid and its coordinates finite (as `f32` if
/// `as_f32`), so that writers never panic nor produce unreadable files.
pub(crate) fn check_writable(mesh: &SurfaceMesh, as_f32: bool) -> io::Result<()> {
    if let Some(i) = mesh.first_invalid_triangle() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("triangle {i} indexes a vertex that does not exist"),
        ));
    }
    for (i, t) in mesh.triangles.iter().enumerate() {
        for &v in t {
            let p = mesh.vertices[v as usize];
            let ok = if as_f32 {
                p.coords.iter().all(|c| (*c as f32).is_finite())
            } else {
                p.coords.iter().all(|c| c.is_finite())
            };
            if !ok {
                return Err(io::Error::new(
                    io::ErrorKind::InvalidInput,
                    format!(
                        "triangle {i} has a coordinate that is not finite{}",
                        if as_f32 { " as f32" } else { "" }
                    ),
                ));
            }
        }
    }
    Ok(())
}
