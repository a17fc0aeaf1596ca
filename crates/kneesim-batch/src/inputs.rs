//! [`expand_inputs`]: prosthesis files from the files and directories a user gives.

use std::path::{Path, PathBuf};

use crate::BatchError;

fn extension(p: &Path) -> Option<String> {
    p.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
}

/// The prostheses named by `paths`: a file (`.stl` with its optional sidecar, or a `.toml`
/// manifest) is taken as it is; a directory gives every `.stl` in it and every `.toml` that
/// is not the sidecar of an `.stl` beside it, sorted by file name. Errors name the path: a
/// missing file, another extension, a directory without prostheses.
pub fn expand_inputs(paths: &[PathBuf]) -> Result<Vec<PathBuf>, BatchError> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(BatchError::io(p))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.is_file())
                .filter(|f| match extension(f).as_deref() {
                    Some("stl") => true,
                    Some("toml") => !f.with_extension("stl").is_file(),
                    _ => false,
                })
                .collect();
            found.sort();
            if found.is_empty() {
                return Err(BatchError::Input {
                    path: p.clone(),
                    message: "the directory holds no .stl or .toml prosthesis".into(),
                });
            }
            out.extend(found);
        } else if p.is_file() {
            match extension(p).as_deref() {
                Some("stl") | Some("toml") => out.push(p.clone()),
                _ => {
                    return Err(BatchError::Input {
                        path: p.clone(),
                        message: "not a prosthesis: give an .stl (all three components) or a .toml manifest".into(),
                    });
                }
            }
        } else {
            return Err(BatchError::Input {
                path: p.clone(),
                message: "no such file or directory".into(),
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directory_skips_sidecars() {
        let d = tempfile::tempdir().unwrap();
        for f in ["b.stl", "b.toml", "a.stl", "m.toml", "notes.txt"] {
            std::fs::write(d.path().join(f), "x").unwrap();
        }
        let got = expand_inputs(&[d.path().to_path_buf()]).unwrap();
        let names: Vec<_> = got
            .iter()
            .map(|p| p.file_name().unwrap().to_str().unwrap())
            .collect();
        assert_eq!(names, ["a.stl", "b.stl", "m.toml"]);
        assert!(expand_inputs(&[d.path().join("notes.txt")]).is_err());
        assert!(expand_inputs(&[d.path().join("missing.stl")]).is_err());
        let empty = tempfile::tempdir().unwrap();
        assert!(expand_inputs(&[empty.path().to_path_buf()]).is_err());
    }
}
