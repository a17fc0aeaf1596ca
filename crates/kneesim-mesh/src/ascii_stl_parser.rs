//! [`AsciiStlParser`]: a tolerant, never-panicking parser for ASCII STL with any number of
//! (possibly unnamed, possibly non-UTF-8-named) solids.
//!
//! Grammar accepted (keywords case-insensitive, tokens separated by any whitespace):
//! ```text
//! file   := solid+
//! solid  := "solid" [name to end of line] facet* "endsolid" [name to end of line]
//! facet  := "facet" ("normal" n n n) ("outer" "loop") ("vertex" x y z){3,} ("endloop") "endfacet"
//! ```
//! Missing `outer loop`/`endloop` are accepted; polygons with more than three vertices
//! (fan-triangulated) and mismatched `endsolid` names are accepted with a warning. A missing
//! `endsolid` is an error: it almost always means the file was truncated.

use nalgebra::Point3;

use crate::MeshError;
use crate::stl_document::{NamedSolid, StlDocument, StlFormat};
use crate::surface_mesh::SurfaceMesh;
use crate::vertex_welder::VertexWelder;

/// At most this many warnings are kept (a hostile file could otherwise produce millions).
const MAX_WARNINGS: usize = 32;
/// Longest excerpt of offending text quoted in an error.
const MAX_FOUND: usize = 40;

/// Tokens examined when looking for the end of a solid name on a one-line file.
const NAME_WINDOW: usize = 64;

/// Which line a name is read from.
#[derive(Debug, Clone, Copy)]
enum NameOf {
    /// `solid <name>`: ends early at `endsolid` or `facet normal|outer`.
    Solid,
    /// `endsolid <name>`: ends early at a `solid` followed by `facet normal|outer` or
    /// `endsolid` (so `endsolid Solid Body 1` keeps its whole name).
    EndSolid,
}

/// One whitespace-separated word and the 1-based line it starts on.
#[derive(Debug, Clone, Copy)]
struct Token<'a> {
    text: &'a [u8],
    line: usize,
}

impl Token<'_> {
    fn is(&self, keyword: &str) -> bool {
        self.text.eq_ignore_ascii_case(keyword.as_bytes())
    }
}

/// Cursor over the bytes of an ASCII STL file.
pub(crate) struct AsciiStlParser<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
    origin: &'a str,
    warnings: Vec<String>,
}

fn is_space(b: u8) -> bool {
    b.is_ascii_whitespace() || b == 0 || b == 0x0b
}

/// Lossy, shortened rendering of a token for error messages.
fn quote(text: &[u8]) -> String {
    let s = String::from_utf8_lossy(text);
    let short: String = s.chars().take(MAX_FOUND).collect();
    if short.len() < s.len() {
        format!("`{short}…`")
    } else {
        format!("`{short}`")
    }
}

impl<'a> AsciiStlParser<'a> {
    /// A parser over `bytes`; `origin` names the file in errors.
    pub(crate) fn new(bytes: &'a [u8], origin: &'a str) -> Self {
        // Skip a UTF-8 byte-order mark.
        let pos = if bytes.starts_with(&[0xef, 0xbb, 0xbf]) {
            3
        } else {
            0
        };
        Self {
            bytes,
            pos,
            line: 1,
            origin,
            warnings: Vec::new(),
        }
    }

    fn warn(&mut self, msg: String) {
        if self.warnings.len() < MAX_WARNINGS {
            self.warnings.push(msg);
        } else if self.warnings.len() == MAX_WARNINGS {
            self.warnings.push("further warnings suppressed".to_owned());
        }
    }

    fn next_token(&mut self) -> Option<Token<'a>> {
        while let Some(&b) = self.bytes.get(self.pos) {
            if !is_space(b) {
                break;
            }
            if b == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
        let start = self.pos;
        while let Some(&b) = self.bytes.get(self.pos) {
            if is_space(b) {
                break;
            }
            self.pos += 1;
        }
        let text = self.bytes.get(start..self.pos)?;
        (!text.is_empty()).then_some(Token {
            text,
            line: self.line,
        })
    }

    /// The name after `solid`/`endsolid`: the rest of the line (trimmed), consuming its
    /// newline — unless the file continues on the same line (a file written on one line), in
    /// which case the name ends before the next structural keyword and the cursor is left on
    /// it. Only the first [`NAME_WINDOW`] tokens are examined, so this stays linear.
    fn name_on_line(&mut self, after: NameOf) -> &'a [u8] {
        let start = self.pos;
        let mut toks: Vec<&'a [u8]> = Vec::new();
        let mut starts: Vec<usize> = Vec::new();
        let mut i = start;
        let mut line_end = None;
        while toks.len() < NAME_WINDOW {
            while let Some(&b) = self.bytes.get(i) {
                if b == b'\n' || !is_space(b) {
                    break;
                }
                i += 1;
            }
            match self.bytes.get(i) {
                None | Some(b'\n') => {
                    line_end = Some(i);
                    break;
                }
                Some(_) => {}
            }
            let ts = i;
            while self.bytes.get(i).is_some_and(|&b| !is_space(b)) {
                i += 1;
            }
            toks.push(self.bytes.get(ts..i).unwrap_or_default());
            starts.push(ts);
        }
        let is = |k: usize, kw: &str| {
            toks.get(k)
                .is_some_and(|t| t.eq_ignore_ascii_case(kw.as_bytes()))
        };
        let facet_at = |k: usize| is(k, "facet") && (is(k + 1, "normal") || is(k + 1, "outer"));
        let stop = (0..toks.len()).find(|&k| match after {
            NameOf::Solid => is(k, "endsolid") || facet_at(k),
            NameOf::EndSolid => {
                is(k, "solid") && (k + 1..toks.len()).any(|j| facet_at(j) || is(j, "endsolid"))
            }
        });
        if let Some(&ts) = stop.and_then(|k| starts.get(k)) {
            self.pos = ts;
            return self.bytes.get(start..ts).unwrap_or_default().trim_ascii();
        }
        let end = line_end.unwrap_or_else(|| {
            let rest = self.bytes.get(i..).unwrap_or_default();
            i + rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len())
        });
        self.pos = end;
        if self.pos < self.bytes.len() {
            self.pos += 1;
            self.line += 1;
        }
        self.bytes.get(start..end).unwrap_or_default().trim_ascii()
    }

    fn syntax(&self, line: usize, expected: &str, found: Option<Token<'_>>) -> MeshError {
        MeshError::AsciiSyntax {
            origin: self.origin.to_owned(),
            line,
            expected: expected.to_owned(),
            found: found.map_or_else(|| "end of file".to_owned(), |t| quote(t.text)),
        }
    }

    fn eof(&self, context: &'static str) -> MeshError {
        MeshError::AsciiUnexpectedEnd {
            origin: self.origin.to_owned(),
            line: self.line,
            context,
        }
    }

    /// Next token, which must exist (`context` describes what is open).
    fn need(&mut self, context: &'static str) -> Result<Token<'a>, MeshError> {
        self.next_token().ok_or_else(|| self.eof(context))
    }

    /// Next token as a number (any `f64`, including NaN and infinities).
    fn number(&mut self, what: &str) -> Result<(f64, usize), MeshError> {
        let tok = self.need("a facet")?;
        std::str::from_utf8(tok.text)
            .ok()
            .and_then(|s| s.parse::<f64>().ok())
            .map(|v| (v, tok.line))
            .ok_or_else(|| self.syntax(tok.line, what, Some(tok)))
    }

    /// Parses the whole file.
    pub(crate) fn parse(mut self) -> Result<StlDocument, MeshError> {
        let mut solids = Vec::new();
        let mut header = None;
        while let Some(tok) = self.next_token() {
            if !tok.is("solid") {
                return Err(self.syntax(tok.line, "`solid`", Some(tok)));
            }
            let name = self.name_on_line(NameOf::Solid);
            if header.is_none() {
                let mut h = b"solid ".to_vec();
                h.extend_from_slice(name);
                header = Some(String::from_utf8_lossy(h.trim_ascii()).into_owned());
            }
            let name = (!name.is_empty()).then(|| String::from_utf8_lossy(name).into_owned());
            let index = solids.len();
            let mesh = self.parse_solid(index, name.as_deref())?;
            solids.push(NamedSolid { name, mesh });
        }
        let Some(header) = header else {
            return Err(MeshError::EmptyFile {
                origin: self.origin.to_owned(),
            });
        };
        if solids.iter().all(|s| s.mesh.is_empty()) {
            return Err(MeshError::NoTriangles {
                origin: self.origin.to_owned(),
                format: "ASCII",
            });
        }
        Ok(StlDocument {
            format: StlFormat::Ascii,
            solids,
            header,
            warnings: self.warnings,
        })
    }

    /// Parses facets up to and including `endsolid` (or the end of the file).
    ///
    /// Stages per facet: [`Self::facet_corners`] reads it (its vertices with
    /// [`Self::vertices`]), [`Self::weld_facet`] welds its corners and fan-triangulates it;
    /// [`Self::close_solid`] reads the `endsolid` line.
    fn parse_solid(&mut self, index: usize, name: Option<&str>) -> Result<SurfaceMesh, MeshError> {
        let mut welder = VertexWelder::new(0.0, 0);
        let mut triangles: Vec<[u32; 3]> = Vec::new();
        let mut corners: Vec<Point3<f64>> = Vec::with_capacity(3);
        loop {
            let tok = self.need("a solid (no `endsolid`)")?;
            if tok.is("endsolid") {
                self.close_solid(tok.line, name);
                break;
            }
            if !tok.is("facet") {
                return Err(self.syntax(tok.line, "`facet` or `endsolid`", Some(tok)));
            }
            self.facet_corners(tok.line, index, triangles.len(), &mut corners)?;
            self.weld_facet(&corners, &mut welder, &mut triangles)?;
        }
        Ok(SurfaceMesh::new(welder.into_points(), triangles))
    }

    /// Reads the name after `endsolid` (on line `line`) and warns when it is not the name the
    /// solid was opened with.
    fn close_solid(&mut self, line: usize, name: Option<&str>) {
        let end = self.name_on_line(NameOf::EndSolid);
        let end = String::from_utf8_lossy(end);
        if let Some(n) = name
            && !end.is_empty()
            && end != n
        {
            self.warn(format!("line {line}: `endsolid {end}` closes `solid {n}`"));
        }
    }

    /// Reads one facet after its `facet` keyword (on line `facet_line`) up to and including
    /// `endfacet` into `corners` (file units): the optional normal (ignored), optional
    /// `outer loop`/`endloop`, and at least three finite vertices ([`Self::vertices`]; more
    /// than three are warned about). `solid` and `triangle` (triangles so far) locate a
    /// non-finite coordinate in the error.
    fn facet_corners(
        &mut self,
        facet_line: usize,
        solid: usize,
        triangle: usize,
        corners: &mut Vec<Point3<f64>>,
    ) -> Result<(), MeshError> {
        corners.clear();
        let mut tok = self.need("a facet")?;
        if tok.is("normal") {
            for _ in 0..3 {
                self.number("a number (facet normal component)")?;
            }
            tok = self.need("a facet")?;
        }
        if tok.is("outer") {
            let t = self.need("a facet")?;
            if !t.is("loop") {
                return Err(self.syntax(t.line, "`loop` after `outer`", Some(t)));
            }
            tok = self.need("a facet")?;
        }
        tok = self.vertices(tok, solid, triangle, corners)?;
        if tok.is("endloop") {
            tok = self.need("a facet")?;
        }
        if !tok.is("endfacet") {
            return Err(self.syntax(tok.line, "`vertex`, `endloop` or `endfacet`", Some(tok)));
        }
        if corners.len() < 3 {
            return Err(MeshError::AsciiSyntax {
                origin: self.origin.to_owned(),
                line: facet_line,
                expected: "a facet with 3 vertices".to_owned(),
                found: format!("{} vertices", corners.len()),
            });
        }
        if corners.len() > 3 {
            self.warn(format!(
                "line {facet_line}: facet with {} vertices fan-triangulated",
                corners.len()
            ));
        }
        Ok(())
    }

    /// Reads `vertex x y z` lines, starting at token `tok`, into `corners` (file units, each
    /// coordinate finite) and returns the first token that is not `vertex`.
    fn vertices(
        &mut self,
        mut tok: Token<'a>,
        solid: usize,
        triangle: usize,
        corners: &mut Vec<Point3<f64>>,
    ) -> Result<Token<'a>, MeshError> {
        while tok.is("vertex") {
            let mut c = [0.0; 3];
            for v in &mut c {
                let (x, line) = self.number("a number (vertex coordinate)")?;
                if !x.is_finite() {
                    return Err(MeshError::NonFiniteCoordinate {
                        origin: self.origin.to_owned(),
                        solid,
                        triangle,
                        line: Some(line),
                    });
                }
                *v = x;
            }
            corners.push(Point3::from(c));
            tok = self.need("a facet")?;
        }
        Ok(tok)
    }

    /// Welds a facet's corners (exact positions) and adds its triangles, fanned from the
    /// first corner.
    fn weld_facet(
        &self,
        corners: &[Point3<f64>],
        welder: &mut VertexWelder,
        triangles: &mut Vec<[u32; 3]>,
    ) -> Result<(), MeshError> {
        let mut ids = Vec::with_capacity(corners.len());
        for p in corners {
            let id = welder
                .insert(*p)
                .ok_or_else(|| MeshError::TooManyVertices {
                    origin: self.origin.to_owned(),
                })?;
            ids.push(id);
        }
        if let Some((&first, rest)) = ids.split_first() {
            for w in rest.windows(2) {
                triangles.push([first, w[0], w[1]]);
            }
        }
        Ok(())
    }
}
