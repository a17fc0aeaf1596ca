//! Reading and writing STL: round trips, format detection and every malformed-input error.

mod common;

use common::{cube, cube_at, soup, torus};
use kneesim_mesh::{
    MeshError, StlFormat, SurfaceMesh, parse_stl, read_stl_file, write_stl_ascii, write_stl_binary,
};
use nalgebra::Point3;

fn binary(mesh: &SurfaceMesh, header: &str) -> Vec<u8> {
    let mut out = Vec::new();
    write_stl_binary(&mut out, mesh, header).unwrap();
    out
}

fn ascii(solids: &[(&str, &SurfaceMesh)]) -> Vec<u8> {
    let mut out = Vec::new();
    write_stl_ascii(&mut out, solids).unwrap();
    out
}

/// Same triangles, position by position (vertex numbering may differ).
fn same_geometry(a: &SurfaceMesh, b: &SurfaceMesh, tol: f64) -> bool {
    a.triangle_count() == b.triangle_count()
        && (0..a.triangle_count()).all(|i| {
            a.triangle(i)
                .iter()
                .zip(b.triangle(i))
                .all(|(p, q)| (p - q).norm() <= tol)
        })
}

#[test]
fn binary_round_trip_welds_and_keeps_geometry() {
    let m = torus(24, 12, 30.0, 8.0);
    let bytes = binary(&m, "kneesim test");
    assert_eq!(bytes.len(), 84 + 50 * m.triangle_count());
    let doc = parse_stl(&bytes, "torus.stl").unwrap();
    assert_eq!(doc.format, StlFormat::Binary);
    assert_eq!(doc.header, "kneesim test");
    assert!(doc.warnings.is_empty());
    assert_eq!(doc.solids.len(), 1);
    let got = &doc.solids[0].mesh;
    assert_eq!(
        got.vertices.len(),
        m.vertices.len(),
        "bit-identical vertices shared"
    );
    assert!(got.is_closed());
    // f32 storage: relative error ~6e-8 of coordinates up to 38.
    assert!(same_geometry(&m, got, 1e-5));
    assert!((got.signed_volume() - m.signed_volume()).abs() < 1e-6 * m.signed_volume());
}

#[test]
fn binary_header_starting_with_solid_is_read_as_binary() {
    let m = cube();
    let bytes = binary(&m, "solid cube exported by SolidWorks");
    assert!(bytes.starts_with(b"solid"));
    let doc = parse_stl(&bytes, "sw.stl").unwrap();
    assert_eq!(doc.format, StlFormat::Binary);
    assert_eq!(doc.header, "solid cube exported by SolidWorks");
    assert!(same_geometry(&m, &doc.solids[0].mesh, 0.0));

    // Also with trailing garbage (size no longer matches): binary bytes betray it.
    let mut longer = bytes.clone();
    longer.extend_from_slice(&[0xde, 0xad, 0xbe, 0xef, 1, 2, 3]);
    let doc = parse_stl(&longer, "sw.stl").unwrap();
    assert_eq!(doc.format, StlFormat::Binary);
    assert_eq!(doc.triangle_count(), 12);
    assert_eq!(doc.warnings.len(), 1, "{:?}", doc.warnings);
}

#[test]
fn binary_trailing_bytes_are_tolerated_with_warning() {
    let mut bytes = binary(&cube(), "");
    bytes.extend_from_slice(&[7u8; 13]);
    let doc = parse_stl(&bytes, "pad.stl").unwrap();
    assert_eq!(doc.triangle_count(), 12);
    assert!(doc.warnings[0].contains("13 bytes"), "{:?}", doc.warnings);
}

#[test]
fn binary_zero_count_with_whole_records_is_read() {
    let mut bytes = binary(&cube(), "");
    bytes[80..84].copy_from_slice(&0u32.to_le_bytes());
    let doc = parse_stl(&bytes, "zero.stl").unwrap();
    assert_eq!(doc.triangle_count(), 12);
    assert_eq!(doc.warnings.len(), 1);
}

#[test]
fn truncated_binary_names_expected_and_actual_size() {
    let bytes = binary(&cube(), "");
    let cut = &bytes[..bytes.len() - 30];
    let err = parse_stl(cut, "cut.stl").unwrap_err();
    match &err {
        MeshError::BinaryTruncated {
            declared_triangles,
            expected_bytes,
            actual_bytes,
            complete_triangles,
            ..
        } => {
            assert_eq!(*declared_triangles, 12);
            assert_eq!(*expected_bytes, 684);
            assert_eq!(*actual_bytes, 654);
            assert_eq!(*complete_triangles, 11);
        }
        other => panic!("wrong error {other:?}"),
    }
    let msg = err.to_string();
    assert!(msg.starts_with("cut.stl: "), "{msg}");
    assert!(msg.contains("684") && msg.contains("654"), "{msg}");
}

#[test]
fn huge_count_is_an_error_not_an_allocation() {
    // Whole records but a corrupt count: its own variant.
    let mut bytes = binary(&cube(), "");
    bytes[80..84].copy_from_slice(&u32::MAX.to_le_bytes());
    let err = parse_stl(&bytes, "huge.stl").unwrap_err();
    assert!(
        matches!(
            err,
            MeshError::BinaryCountTooLarge {
                declared_triangles: u32::MAX,
                complete_triangles: 12,
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("header count is corrupt"), "{err}");
    // Cut mid-record: truncated, with the size the count needs.
    let cut = &bytes[..bytes.len() - 7];
    let err = parse_stl(cut, "huge.stl").unwrap_err();
    assert!(
        matches!(
            err,
            MeshError::BinaryTruncated {
                declared_triangles: u32::MAX,
                ..
            }
        ),
        "{err:?}"
    );
    assert!(
        err.to_string()
            .contains(&(84 + 50 * u64::from(u32::MAX)).to_string())
    );
}

#[test]
fn short_non_stl_is_too_short() {
    let err = parse_stl(b"\x01\x02 hello!", "x.stl").unwrap_err();
    assert!(
        matches!(
            err,
            MeshError::TooShort {
                actual_bytes: 9,
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn empty_inputs_have_their_own_errors() {
    for bytes in [&b""[..], b"   \n\t  "] {
        let err = parse_stl(bytes, "empty.stl").unwrap_err();
        assert!(matches!(err, MeshError::EmptyFile { .. }), "{err:?}");
        assert!(err.to_string().starts_with("empty.stl: "));
    }
    // Binary header with zero triangles.
    let err = parse_stl(&[0u8; 84], "none.stl").unwrap_err();
    assert!(
        matches!(
            err,
            MeshError::NoTriangles {
                format: "binary",
                ..
            }
        ),
        "{err:?}"
    );
    // ASCII solid with no facet.
    let err = parse_stl(b"solid nothing\nendsolid nothing\n", "none.stl").unwrap_err();
    assert!(
        matches!(
            err,
            MeshError::NoTriangles {
                format: "ASCII",
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn nan_coordinates_are_rejected_with_triangle_index() {
    let mut m = cube();
    m.vertices.push(Point3::new(0.0, f64::NAN, 0.0));
    m.triangles[5] = [0, 1, 8];
    // The writers refuse to write it…
    let mut sink = Vec::new();
    assert!(write_stl_binary(&mut sink, &m, "").is_err());
    assert!(sink.is_empty(), "nothing written on invalid input");
    // …so patch a valid binary file instead.
    let mut bytes = binary(&cube(), "");
    let off = 84 + 50 * 5 + 12 + 4;
    bytes[off..off + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    let err = parse_stl(&bytes, "nan.stl").unwrap_err();
    assert!(
        matches!(
            err,
            MeshError::NonFiniteCoordinate {
                triangle: 5,
                solid: 0,
                line: None,
                ..
            }
        ),
        "{err:?}"
    );

    let text =
        b"solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n\
endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex inf 0 0\nvertex 0 1 0\n\
endloop\nendfacet\nendsolid a\n";
    let err = parse_stl(text, "inf.stl").unwrap_err();
    assert!(
        matches!(
            err,
            MeshError::NonFiniteCoordinate {
                triangle: 1,
                line: Some(12),
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("line 12"));
}

#[test]
fn nan_facet_normals_are_tolerated() {
    let text = b"solid a\nfacet normal nan nan nan\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
vertex 0 1 0\nendloop\nendfacet\nendsolid a\n";
    assert_eq!(parse_stl(text, "n.stl").unwrap().triangle_count(), 1);
}

#[test]
fn ascii_round_trip_three_named_solids() {
    let a = cube();
    let b = cube_at(Point3::new(5.0, 0.0, 0.0), 2.0);
    let c = torus(10, 6, 3.0, 1.0);
    let bytes = ascii(&[("femur", &a), ("tibia insert", &b), ("patella", &c)]);
    let doc = parse_stl(&bytes, "three.stl").unwrap();
    assert_eq!(doc.format, StlFormat::Ascii);
    assert_eq!(doc.header, "solid femur");
    assert!(doc.warnings.is_empty(), "{:?}", doc.warnings);
    let names: Vec<_> = doc.solids.iter().map(|s| s.name.as_deref()).collect();
    assert_eq!(
        names,
        [Some("femur"), Some("tibia insert"), Some("patella")]
    );
    // ASCII stores f64 exactly.
    assert!(same_geometry(&doc.solids[0].mesh, &a, 0.0));
    assert!(same_geometry(&doc.solids[1].mesh, &b, 0.0));
    assert_eq!(doc.solids[1].mesh.vertices.len(), 8);
    assert!(same_geometry(&doc.solids[2].mesh, &c, 0.0));
    assert_eq!(
        doc.solid("patella").unwrap().mesh.vertices.len(),
        c.vertices.len()
    );
    assert_eq!(doc.triangle_count(), 12 + 12 + c.triangle_count());
    assert_eq!(doc.merged_mesh().triangle_count(), doc.triangle_count());
}

#[test]
fn ascii_bare_solid_line_and_unnamed_endsolid() {
    let bytes = ascii(&[("", &cube())]);
    assert!(bytes.starts_with(b"solid\n"));
    let doc = parse_stl(&bytes, "bare.stl").unwrap();
    assert_eq!(doc.solids.len(), 1);
    assert_eq!(doc.solids[0].name, None);
    assert_eq!(doc.header, "solid");
    assert!(same_geometry(&doc.solids[0].mesh, &cube(), 0.0));
}

#[test]
fn ascii_messy_but_valid_variants() {
    // Upper case, CRLF, tabs, BOM, no outer loop, a quad, non-UTF-8 name, mismatched
    // endsolid name, bare endsolid.
    let mut text = b"\xef\xbb\xbf  SOLID caf\xe9\r\n".to_vec();
    text.extend_from_slice(
        b"FACET NORMAL 0 0 1\r\n\tVERTEX 0 0 0\r\n\tVERTEX 1 0 0\r\n\tVERTEX 1 1 0\r\n\
\tVERTEX 0 1 0\r\nENDFACET\r\nendsolid other\r\nsolid second\n facet normal 0 0 1\n\
outer loop\n vertex 0 0 1\n vertex 1 0 1\n vertex 0 1 1\n endloop\n endfacet\nendsolid\n",
    );
    let doc = parse_stl(&text, "messy.stl").unwrap();
    assert_eq!(doc.format, StlFormat::Ascii);
    assert_eq!(doc.solids.len(), 2);
    assert_eq!(doc.solids[0].name.as_deref(), Some("caf\u{fffd}"));
    assert_eq!(
        doc.solids[0].mesh.triangle_count(),
        2,
        "quad fan-triangulated"
    );
    assert_eq!(doc.solids[1].mesh.triangle_count(), 1);
    assert_eq!(doc.warnings.len(), 2, "{:?}", doc.warnings);
}

#[test]
fn ascii_on_a_single_line() {
    let text = b"solid one facet normal 0 0 1 outer loop vertex 0 0 0 vertex 1 0 0 vertex 0 1 0 \
endloop endfacet endsolid one";
    let doc = parse_stl(text, "oneline.stl").unwrap();
    assert_eq!(doc.solids[0].name.as_deref(), Some("one"));
    assert_eq!(doc.triangle_count(), 1);
}

#[test]
fn ascii_names_containing_keywords_survive() {
    let m = cube();
    let bytes = ascii(&[("Solid Body 1", &m), ("facet plate", &m), ("solid", &m)]);
    let doc = parse_stl(&bytes, "names.stl").unwrap();
    let names: Vec<_> = doc.solids.iter().map(|s| s.name.as_deref()).collect();
    assert_eq!(
        names,
        [Some("Solid Body 1"), Some("facet plate"), Some("solid")]
    );
    assert!(doc.warnings.is_empty(), "{:?}", doc.warnings);
}

#[test]
fn many_solids_on_one_line_parse_in_linear_time() {
    let facet =
        "facet normal 0 0 1 outer loop vertex 0 0 0 vertex 1 0 0 vertex 0 1 0 endloop endfacet";
    let one = format!("solid part {facet} endsolid part ");
    let n = 20_000;
    let text = one.repeat(n);
    let t = std::time::Instant::now();
    let doc = parse_stl(text.as_bytes(), "long.stl").unwrap();
    assert_eq!(doc.solids.len(), n);
    assert!(doc.solids.iter().all(|s| s.name.as_deref() == Some("part")));
    assert!(t.elapsed().as_secs_f64() < 5.0, "took {:?}", t.elapsed());
}

#[test]
fn ascii_garbage_line_is_reported_with_line_number() {
    let mut text = String::from_utf8(ascii(&[("a", &cube())])).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines.insert(9, "this is not stl");
    text = lines.join("\n");
    let err = parse_stl(text.as_bytes(), "garbage.stl").unwrap_err();
    match &err {
        MeshError::AsciiSyntax { line, found, .. } => {
            assert_eq!(*line, 10);
            assert_eq!(found, "`this`");
        }
        other => panic!("wrong error {other:?}"),
    }
    assert!(
        err.to_string()
            .starts_with("garbage.stl: line 10: expected"),
        "{err}"
    );

    let err = parse_stl(
        b"solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0,5 0\n",
        "c.stl",
    )
    .unwrap_err();
    assert!(
        matches!(err, MeshError::AsciiSyntax { line: 4, .. }),
        "{err:?}"
    );

    let err = parse_stl(
        b"solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nendloop\nendfacet\n",
        "f.stl",
    )
    .unwrap_err();
    assert!(
        matches!(err, MeshError::AsciiSyntax { line: 2, .. }),
        "{err:?}"
    );
}

#[test]
fn ascii_truncated_mid_facet() {
    let text = ascii(&[("a", &cube())]);
    // Cut inside a facet, and between two facets: both are truncation.
    let mid_facet = text.len() / 2;
    let between = text.windows(8).position(|w| w == b"endfacet").unwrap() + 9;
    for cut in [mid_facet, between] {
        let err = parse_stl(&text[..cut], "half.stl").unwrap_err();
        assert!(
            matches!(err, MeshError::AsciiUnexpectedEnd { .. }),
            "{err:?}"
        );
        assert!(err.to_string().contains("truncated"), "{err}");
    }
}

#[test]
fn ascii_with_trailing_nul_padding_is_ascii() {
    let mut text = ascii(&[("a", &cube())]);
    text.extend_from_slice(&[0u8; 100]);
    let doc = parse_stl(&text, "nul.stl").unwrap();
    assert_eq!(doc.format, StlFormat::Ascii);
    assert_eq!(doc.triangle_count(), 12);
}

#[test]
fn soup_is_welded_on_read() {
    let bytes = binary(&soup(&cube()), "");
    let m = parse_stl(&bytes, "soup.stl").unwrap().solids.remove(0).mesh;
    assert_eq!(m.vertices.len(), 8);
    assert!(m.is_closed());
}

#[test]
fn interoperates_with_stl_io() {
    let m = torus(16, 8, 20.0, 5.0);
    // Ours → stl_io (binary and single-solid ASCII).
    for bytes in [binary(&m, "x"), ascii(&[("t", &m)])] {
        let theirs = stl_io::read_stl(&mut std::io::Cursor::new(bytes)).unwrap();
        assert_eq!(theirs.faces.len(), m.triangle_count());
        assert_eq!(theirs.vertices.len(), m.vertices.len());
    }
    // stl_io → ours.
    let tris: Vec<stl_io::Triangle> = (0..m.triangle_count())
        .map(|i| {
            let [a, b, c] = m
                .triangle(i)
                .map(|p| stl_io::Vertex::new(p.coords.map(|x| x as f32).into()));
            stl_io::Triangle {
                normal: stl_io::Normal::new([0.0; 3]),
                vertices: [a, b, c],
            }
        })
        .collect();
    let mut bytes = Vec::new();
    stl_io::write_stl(&mut bytes, tris.iter()).unwrap();
    let doc = parse_stl(&bytes, "stl_io.stl").unwrap();
    assert!(same_geometry(&doc.solids[0].mesh, &m, 1e-5));
}

#[test]
fn read_stl_file_names_the_path() {
    let dir = std::env::temp_dir().join(format!("kneesim-mesh-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("cube.stl");
    std::fs::write(&path, binary(&cube(), "c")).unwrap();
    assert_eq!(read_stl_file(&path).unwrap().triangle_count(), 12);
    std::fs::remove_file(&path).unwrap();
    let err = read_stl_file(&path).unwrap_err();
    assert!(matches!(err, MeshError::Io { .. }));
    assert!(err.to_string().contains("cube.stl"), "{err}");
    std::fs::remove_dir(&dir).ok();
}

#[test]
fn writers_reject_bad_indices_without_panicking() {
    let mut m = cube();
    m.triangles.push([0, 1, 42]);
    let mut sink = Vec::new();
    let e = write_stl_binary(&mut sink, &m, "").unwrap_err();
    assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
    let e = write_stl_ascii(&mut sink, &[("a", &m)]).unwrap_err();
    assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
    assert!(sink.is_empty());
}
