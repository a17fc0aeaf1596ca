//! [`RawComponents`]: the meshes a manifest names, read in file units and frame, before they
//! are placed, repaired and converted.

use std::path::{Path, PathBuf};

use kneesim_mesh::{RepairSettings, StlDocument, SurfaceMesh, read_stl_file, repair, split_shells};
use nalgebra::Rotation3;

use crate::{ComponentKind, Manifest, PatellaSource, ProsthesisError, Units, classify_shells};

/// Meshes of one or more files in file units, before conversion, by [`ComponentKind`].
pub(crate) struct RawComponents {
    /// Each component's meshes (several for a component split over named solids or shells).
    pub meshes: [Vec<SurfaceMesh>; 3],
    /// The file each component was read from (the manifest for a generated patella).
    pub sources: [PathBuf; 3],
}

fn solid_kind(name: &str) -> Option<ComponentKind> {
    let n = name.to_ascii_lowercase();
    if n.contains("femur") || n.contains("femoral") {
        Some(ComponentKind::Femur)
    } else if n.contains("tibia") || n.contains("tibial") || n.contains("insert") {
        Some(ComponentKind::Tibia)
    } else if n.contains("patella") || n.contains("patellar") {
        Some(ComponentKind::Patella)
    } else {
        None
    }
}

impl RawComponents {
    /// Reads the meshes the manifest names, in file units and frame (a generated patella has
    /// none).
    pub(crate) fn read(
        manifest: &Manifest,
        manifest_path: &Path,
        base: &Path,
        rotation: &Rotation3<f64>,
    ) -> Result<RawComponents, ProsthesisError> {
        match (&manifest.stl, &manifest.components) {
            (Some(_), Some(_)) => Err(ProsthesisError::ManifestFiles {
                path: manifest_path.to_path_buf(),
                message: "gives both `stl` and [components]: keep one".into(),
            }),
            (None, None) => Err(ProsthesisError::ManifestFiles {
                path: manifest_path.to_path_buf(),
                message: "names no mesh: add `stl = \"file.stl\"` or a [components] table with femur, tibia and patella".into(),
            }),
            (Some(stl), None) => {
                let path = base.join(stl);
                check_named_file(manifest_path, "stl", &path)?;
                Self::read_combined(&path, manifest.units, rotation)
            }
            (None, Some(c)) => {
                let mut meshes: [Vec<SurfaceMesh>; 3] = Default::default();
                let patella = match &c.patella {
                    PatellaSource::File(p) => Some(base.join(p)),
                    PatellaSource::Generated(_) => None,
                };
                let sources = [
                    base.join(&c.femur),
                    base.join(&c.tibia),
                    patella.clone().unwrap_or_else(|| manifest_path.to_path_buf()),
                ];
                let keys = ["components.femur", "components.tibia", "components.patella"];
                for (k, p) in sources.iter().enumerate() {
                    if k == 2 && patella.is_none() {
                        continue;
                    }
                    check_named_file(manifest_path, keys[k], p)?;
                    let doc = read_doc(p)?;
                    meshes[k] = vec![doc.merged_mesh()];
                }
                Ok(RawComponents { meshes, sources })
            }
        }
    }

    /// Reads one STL holding all three components ([`from_combined`](Self::from_combined)).
    fn read_combined(
        path: &Path,
        units: Units,
        rotation: &Rotation3<f64>,
    ) -> Result<RawComponents, ProsthesisError> {
        Self::from_combined(read_doc(path)?, path, units, rotation)
    }

    /// The components of one STL document `path` holding all three: named solids if every
    /// solid's name says which component it is, else connected shells classified by
    /// position.
    pub(crate) fn from_combined(
        doc: StlDocument,
        path: &Path,
        units: Units,
        rotation: &Rotation3<f64>,
    ) -> Result<RawComponents, ProsthesisError> {
        let sources = [path.to_path_buf(), path.to_path_buf(), path.to_path_buf()];
        let kinds: Vec<Option<ComponentKind>> = doc
            .solids
            .iter()
            .map(|s| s.name.as_deref().and_then(solid_kind))
            .collect();
        if doc.solids.len() >= 3 && kinds.iter().all(Option::is_some) {
            let mut meshes: [Vec<SurfaceMesh>; 3] = Default::default();
            for (s, k) in doc.solids.iter().zip(&kinds) {
                if let Some(k) = k {
                    meshes[*k as usize].push(s.mesh.clone());
                }
            }
            if let Some(missing) = ComponentKind::ALL
                .iter()
                .find(|k| meshes[**k as usize].is_empty())
            {
                return Err(ProsthesisError::Components {
                    path: path.to_path_buf(),
                    message: format!(
                        "named solids give no {}: name one solid `{}`",
                        missing.name(),
                        missing.name()
                    ),
                });
            }
            return Ok(RawComponents { meshes, sources });
        }
        // Classify in the project frame and metres, then hand back file-unit meshes.
        // Weld and drop degenerate triangles only: orientation does not matter for splitting
        // and classifying, and leaving it to each component's repair below keeps the flips
        // in that component's report.
        let merged = doc.merged_mesh();
        let weld_only = RepairSettings {
            orient: false,
            ..RepairSettings::default()
        };
        let (welded, _) = repair(&merged, &weld_only);
        if welded.triangle_count() == 0 {
            return Err(ProsthesisError::DegenerateMesh {
                path: path.to_path_buf(),
                what: "file",
                triangles: merged.triangle_count(),
                stray_vertex: stray_vertex(&merged),
            });
        }
        let scale = units.to_metres();
        let mut shells = split_shells(&welded);
        for s in &mut shells {
            s.scale(scale);
            s.rotate(rotation);
        }
        let classified = classify_shells(shells, path)?;
        let inv = rotation.inverse();
        let meshes = classified.map(|group| {
            group
                .into_iter()
                .map(|mut m| {
                    m.rotate(&inv);
                    m.scale(1.0 / scale);
                    m
                })
                .collect()
        });
        Ok(RawComponents { meshes, sources })
    }
}

/// Reads an STL file (a directory is an error naming it).
fn read_doc(path: &Path) -> Result<StlDocument, ProsthesisError> {
    if path.is_dir() {
        return Err(ProsthesisError::IsDirectory {
            path: path.to_path_buf(),
        });
    }
    Ok(read_stl_file(path)?)
}

/// A vertex that lies more than [`STRAY_VERTEX_FACTOR`] times the mesh's typical extent
/// from the median vertex (per axis), shown as `(x, y, z)` in the file's unit: one such
/// vertex (a coordinate of 1e20) makes the bounding box so large that every real triangle
/// counts as zero-area. The typical extent is the 90th percentile of the vertices' distances
/// from the median.
pub(crate) fn stray_vertex(mesh: &SurfaceMesh) -> Option<String> {
    let n = mesh.vertices.len();
    if n < 4 {
        return None;
    }
    let median = |axis: usize| {
        let mut c: Vec<f64> = mesh.vertices.iter().map(|v| v[axis]).collect();
        c.sort_by(f64::total_cmp);
        c[n / 2]
    };
    let centre = nalgebra::Point3::new(median(0), median(1), median(2));
    let mut d: Vec<f64> = mesh.vertices.iter().map(|v| (v - centre).norm()).collect();
    d.sort_by(f64::total_cmp);
    let typical = d[(n * 9) / 10];
    let far = mesh
        .vertices
        .iter()
        .max_by(|a, b| (*a - centre).norm().total_cmp(&(*b - centre).norm()))?;
    ((far - centre).norm() > STRAY_VERTEX_FACTOR * typical && typical > 0.0).then(|| {
        let show = |c: f64| {
            if c == 0.0 || (1e-3..1e6).contains(&c.abs()) {
                format!("{c:.3}")
            } else {
                format!("{c:.3e}")
            }
        };
        format!("({}, {}, {})", show(far.x), show(far.y), show(far.z))
    })
}

/// How far (in typical extents of the mesh) a vertex must lie to count as stray.
const STRAY_VERTEX_FACTOR: f64 = 1e3;

/// A path named by the manifest must be an existing file.
pub(crate) fn check_named_file(
    manifest: &Path,
    key: &'static str,
    path: &Path,
) -> Result<(), ProsthesisError> {
    if path.is_dir() {
        return Err(ProsthesisError::ManifestPathIsDirectory {
            manifest: manifest.to_path_buf(),
            key,
            path: path.to_path_buf(),
        });
    }
    match std::fs::metadata(path) {
        Ok(_) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(ProsthesisError::MissingFile {
            manifest: manifest.to_path_buf(),
            key,
            path: path.to_path_buf(),
        }),
        // A symbolic-link loop or no permission: the OS's reason, not "does not exist".
        Err(source) => Err(ProsthesisError::Io {
            path: path.to_path_buf(),
            cause: source,
        }),
    }
}
