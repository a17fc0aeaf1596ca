//! [`ProsthesisSource`]: a prosthesis input file, read with a study's segment overrides.

use std::path::{Path, PathBuf};

use kneesim_prosthesis::{Manifest, ManifestInput, Prosthesis, ProsthesisError, SegmentOverrides};
use sha2::{Digest, Sha256};

/// A prosthesis input (`.stl`, with its optional sidecar `name.toml`, or a `.toml` manifest).
#[derive(Debug, Clone, PartialEq)]
pub struct ProsthesisSource {
    /// The file the user gave.
    pub path: PathBuf,
}

fn overlay(base: &mut SegmentOverrides, top: &SegmentOverrides) {
    let pairs: [(&mut Option<f64>, Option<f64>); 7] = [
        (&mut base.body_weight_n, top.body_weight_n),
        (&mut base.femur_length_m, top.femur_length_m),
        (&mut base.tibia_length_m, top.tibia_length_m),
        (&mut base.femur_mass_kg, top.femur_mass_kg),
        (&mut base.tibia_mass_kg, top.tibia_mass_kg),
        (&mut base.patella_mass_kg, top.patella_mass_kg),
        (
            &mut base.patellar_tendon_length_m,
            top.patellar_tendon_length_m,
        ),
    ];
    for (b, t) in pairs {
        if t.is_some() {
            *b = t;
        }
    }
}

impl ProsthesisSource {
    /// The input at `path`.
    pub fn new(path: impl Into<PathBuf>) -> Self {
        Self { path: path.into() }
    }

    /// File stem: the default prosthesis name and the start of its run ids.
    pub fn stem(&self) -> String {
        self.path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    }

    /// The manifest the loader uses and the path it is named by in errors, resolved as
    /// [`Prosthesis::load`] does: the `.toml` itself, or the sidecar of an `.stl` (an empty
    /// manifest naming the `.stl` when there is none).
    pub fn manifest(&self) -> Result<(Manifest, PathBuf), ProsthesisError> {
        let p = &self.path;
        let is_toml = p
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
        if is_toml {
            return Ok((Manifest::read(p)?, p.clone()));
        }
        let sidecar = p.with_extension("toml");
        let mut m = if sidecar.is_file() {
            Manifest::read(&sidecar)?
        } else {
            Manifest::default()
        };
        if m.components.is_none() {
            m.stl = Some(p.file_name().map(PathBuf::from).unwrap_or_default());
        }
        Ok((m, sidecar))
    }

    /// Loads the prosthesis; `segments` (a study's overrides) replace the manifest's
    /// `[segments]` values they set, before landmarks (hip, ankle) and masses are derived
    /// from them. Without overrides this is exactly [`Prosthesis::load`].
    pub fn load(&self, segments: &SegmentOverrides) -> Result<Prosthesis, ProsthesisError> {
        if *segments == SegmentOverrides::default() {
            return Prosthesis::load(&self.path);
        }
        if !self.path.is_file() {
            // Let the loader produce its own error for a missing file or a directory.
            return Prosthesis::load(&self.path);
        }
        let (mut manifest, manifest_path) = self.manifest()?;
        overlay(&mut manifest.segments, segments);
        let base = self.path.parent().unwrap_or(Path::new("."));
        Prosthesis::from_manifest(ManifestInput {
            manifest,
            manifest_path: &manifest_path,
            base,
            default_name: &self.stem(),
            source: &self.path,
        })
    }

    /// SHA-256 (hex) over the bytes of every file the prosthesis was read from: the input,
    /// its sidecar, and the component files, each once, in path order.
    pub fn sha256(&self, p: &Prosthesis) -> Result<String, std::io::Error> {
        let mut files: Vec<PathBuf> = vec![self.path.clone()];
        let sidecar = self.path.with_extension("toml");
        if sidecar.is_file() {
            files.push(sidecar);
        }
        for c in [&p.femur, &p.tibia, &p.patella] {
            files.push(c.source.clone());
        }
        files.sort();
        files.dedup();
        let mut h = Sha256::new();
        for f in files {
            h.update(
                f.file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default(),
            );
            h.update(std::fs::read(&f)?);
        }
        Ok(h.finalize().iter().map(|b| format!("{b:02x}")).collect())
    }
}
