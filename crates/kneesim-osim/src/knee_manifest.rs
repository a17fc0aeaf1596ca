//! The kneesim manifest a [`KneeImport`] writes: every string escaped (one-line TOML basic
//! strings, comments without raw newlines), paths relative to the manifest, placements as
//! body-fixed XYZ angles, and never over the model, its meshes or a hand-written manifest.

use std::path::{Path, PathBuf};

use kneesim_prosthesis::{
    ComponentFiles, GeneratedPatella, Manifest, PatellaSource, Placement, Placements, Units,
};
use nalgebra::{Isometry3, Matrix3};

use crate::knee_import::ImportedMesh;
use crate::{KneeImport, OsimError};

/// How the first line of a manifest written by [`KneeImport::write_manifest`] starts: an
/// existing file at the manifest's path is replaced only if it starts so.
pub const MANIFEST_HEADER: &str = "# Written by import_osim from ";

/// `text` with its control characters escaped (`\n` as the two characters `\` `n`): safe
/// on one line of a TOML comment, where a newline from a model's names would start live TOML.
pub(crate) fn comment_safe(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// `text` as a TOML basic string on one line: `"` and `\` escaped, and every control
/// character (`\n`, `\r`, `\t`, DEL …) written as an escape.
fn basic_string(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", u32::from(c))),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// `toml_text` (as the `toml` serialiser wrote it) with every string value rewritten as a
/// one-line basic string ([`basic_string`]). The serialiser writes a string holding a newline
/// (a model's name with `&#10;`) as a multi-line string, whose lines would read like TOML
/// keys and tables to a person or a line-based tool; the strings' spans come from parsing
/// the text back, so nothing else changes.
fn one_line_strings(toml_text: &str) -> String {
    fn walk(v: &toml::Spanned<toml::de::DeValue>, out: &mut Vec<(std::ops::Range<usize>, String)>) {
        match v.get_ref() {
            toml::de::DeValue::String(s) => out.push((v.span(), basic_string(s))),
            toml::de::DeValue::Array(a) => a.iter().for_each(|x| walk(x, out)),
            toml::de::DeValue::Table(t) => t.values().for_each(|x| walk(x, out)),
            _ => {}
        }
    }
    let Ok(doc) = toml::de::DeTable::parse(toml_text) else {
        return toml_text.to_string();
    };
    let mut strings = Vec::new();
    doc.get_ref().values().for_each(|v| walk(v, &mut strings));
    strings.sort_by_key(|(span, _)| span.start);
    let mut out = String::with_capacity(toml_text.len());
    let mut at = 0;
    for (span, string) in strings {
        if span.start < at || span.end > toml_text.len() {
            return toml_text.to_string();
        }
        out.push_str(&toml_text[at..span.start]);
        out.push_str(&string);
        at = span.end;
    }
    out.push_str(&toml_text[at..]);
    out
}

/// Whether two paths are one file: the same device and inode (links and hard links
/// included) on Unix, the same canonical path elsewhere.
pub(crate) fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return x.dev() == y.dev() && x.ino() == y.ino();
        }
    }
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

/// Euler angles `[a, b, c]` (rad) with `R = Rx(a)·Ry(b)·Rz(c)`.
pub(crate) fn xyz_angles(m: &Matrix3<f64>) -> [f64; 3] {
    let b = m[(0, 2)].clamp(-1.0, 1.0).asin();
    if m[(0, 2)].abs() < 1.0 - 1e-12 {
        [
            (-m[(1, 2)]).atan2(m[(2, 2)]),
            b,
            (-m[(0, 1)]).atan2(m[(0, 0)]),
        ]
    } else {
        [m[(2, 1)].atan2(m[(1, 1)]), b, 0.0]
    }
}

/// `placement` as a manifest `[placement.…]` with body-fixed XYZ angles.
pub(crate) fn placement_of(iso: &Isometry3<f64>) -> Placement {
    let m = iso.rotation.to_rotation_matrix().into_inner();
    let t = iso.translation.vector;
    let angles = xyz_angles(&m);
    Placement {
        translation: [t.x, t.y, t.z],
        matrix: None,
        xyz_body_rotation: Some(angles.map(|a| if a == 0.0 { 0.0 } else { a })),
    }
}

/// `to` relative to the directory `from` (both made absolute first).
fn relative(from: &Path, to: &Path) -> PathBuf {
    let abs = |p: &Path| {
        std::fs::canonicalize(p).unwrap_or_else(|_| {
            std::env::current_dir()
                .map(|d| d.join(p))
                .unwrap_or_else(|_| p.to_path_buf())
        })
    };
    let (from, to) = (abs(from), abs(to));
    let f: Vec<_> = from.components().collect();
    let t: Vec<_> = to.components().collect();
    let common = f.iter().zip(&t).take_while(|(a, b)| a == b).count();
    if common == 0 {
        return to;
    }
    let mut out = PathBuf::new();
    for _ in common..f.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c.as_os_str());
    }
    out
}

impl KneeImport {
    /// The kneesim manifest for this knee, with paths relative to `manifest_dir`.
    pub fn manifest(&self, manifest_dir: &Path) -> Manifest {
        let placed = |m: &ImportedMesh| Some(placement_of(&m.placement));
        Manifest {
            name: Some(self.model.clone()),
            description: Some(format!(
                "imported from {} by import_osim",
                self.source
                    .file_name()
                    .map(|f| f.to_string_lossy().into_owned())
                    .unwrap_or_default()
            )),
            units: Units::M,
            frame: self.frame,
            side: self.side,
            components: Some(ComponentFiles {
                femur: relative(manifest_dir, &self.femur.file),
                tibia: relative(manifest_dir, &self.tibia.file),
                patella: match &self.patella {
                    Some(p) => PatellaSource::File(relative(manifest_dir, &p.file)),
                    None => PatellaSource::Generated(GeneratedPatella::default()),
                },
            }),
            placement: Placements {
                femur: placed(&self.femur),
                tibia: placed(&self.tibia),
                patella: self.patella.as_ref().and_then(placed),
            },
            contact: self.contact,
            ligaments: self.ligaments.table.clone(),
            ..Manifest::default()
        }
    }

    /// The manifest's text: a header saying where it came from and what was inferred, then
    /// the TOML.
    pub fn manifest_text(&self, manifest_dir: &Path) -> String {
        let mut s = comment_safe(&format!(
            "{MANIFEST_HEADER}{} (model `{}`).",
            self.source.display(),
            self.model
        )) + "\n";
        for n in &self.notes {
            s += &format!("# {}\n", comment_safe(n));
        }
        // Inline arrays (`translation = [0.0, 0.008, -0.02]`) read better than the pretty
        // printer's one number per line; serialising plain data cannot fail. Every string
        // (names and paths from the model) one basic string on one line.
        s + &one_line_strings(&toml::to_string(&self.manifest(manifest_dir)).unwrap_or_default())
    }

    /// Writes the manifest to `path` atomically ([`kneesim_io::write_atomically`]): an error
    /// leaves no partial file. An existing `path` is replaced only if it is an earlier
    /// import's manifest (its first line starts with [`MANIFEST_HEADER`]): never an input of
    /// this import (the model, a mesh) nor a hand-written manifest.
    ///
    /// # Errors
    /// [`OsimError::Output`] naming the file if it exists and is not an earlier import's
    /// manifest; [`OsimError::Io`] naming the file if it cannot be written.
    pub fn write_manifest(&self, path: &Path) -> Result<(), OsimError> {
        self.check_manifest_destination(path)?;
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        kneesim_io::write_atomically(path, self.manifest_text(dir).as_bytes()).map_err(|e| {
            OsimError::Io {
                path: e.path,
                action: "cannot write",
                source: e.source,
            }
        })
    }
}

impl KneeImport {
    /// The input files of the import: the model and the meshes it names that were found.
    fn input_files(&self) -> Vec<(&'static str, &Path)> {
        let mut inputs = vec![("the OpenSim model", self.source.as_path())];
        for (what, mesh) in [
            ("the femoral mesh", Some(&self.femur)),
            ("the tibial mesh", Some(&self.tibia)),
            ("the patellar mesh", self.patella.as_ref()),
        ] {
            if let Some(m) = mesh.filter(|m| m.file_found) {
                inputs.push((what, m.file.as_path()));
            }
        }
        inputs
    }

    /// Refuses a manifest path that exists and is not an earlier import's manifest.
    fn check_manifest_destination(&self, path: &Path) -> Result<(), OsimError> {
        let refuse = |message: String| OsimError::Output {
            path: path.to_path_buf(),
            message,
        };
        let Ok(meta) = std::fs::metadata(path) else {
            // Absent (or a dangling link, which the write replaces): nothing to lose.
            return Ok(());
        };
        if let Some((what, _)) = self
            .input_files()
            .into_iter()
            .find(|(_, f)| same_file(path, f))
        {
            return Err(refuse(format!(
                "is {what} of this import, which the manifest would replace; give the manifest another name with --out, e.g. --out prosthesis.toml"
            )));
        }
        if !meta.is_file() {
            return Err(refuse(
                "exists and is not a regular file; give the manifest another name with --out"
                    .into(),
            ));
        }
        if !Self::is_earlier_manifest(path) {
            return Err(refuse(format!(
                "exists and was not written by import_osim (its first line does not start with `{}`), so it would be lost; give the manifest another name with --out, or delete the file if it may go",
                MANIFEST_HEADER.trim_end()
            )));
        }
        Ok(())
    }

    /// Whether the regular file `path` starts with an import's header line.
    fn is_earlier_manifest(path: &Path) -> bool {
        use std::io::Read;
        let mut head = Vec::new();
        std::fs::File::open(path)
            .and_then(|f| f.take(MANIFEST_HEADER.len() as u64).read_to_end(&mut head))
            .is_ok_and(|_| head == MANIFEST_HEADER.as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use kneesim_prosthesis::xyz_body_fixed;

    #[test]
    fn euler_angles_round_trip() {
        for a in [[0.1, -0.4, 0.7], [0.0, 0.0, 0.0], [-2.0, 1.2, 3.0]] {
            let m = xyz_body_fixed(a).into_inner();
            let b = xyz_angles(&m);
            assert!(
                (xyz_body_fixed(b).into_inner() - m).norm() < 1e-12,
                "{a:?} → {b:?}"
            );
        }
    }

    #[test]
    fn relative_paths() {
        let d = std::env::temp_dir();
        assert_eq!(
            relative(&d.join("a"), &d.join("a/b/c.stl")),
            PathBuf::from("b/c.stl")
        );
        assert_eq!(
            relative(&d.join("a/x"), &d.join("a/b/c.stl")),
            PathBuf::from("../b/c.stl")
        );
    }
}
