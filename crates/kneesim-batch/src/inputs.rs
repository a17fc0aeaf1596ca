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
                .filter(|f| !f.is_dir())
                .filter(|f| match extension(f).as_deref() {
                    Some("stl") => true,
                    Some("toml") => !f.with_extension("stl").is_file(),
                    _ => false,
                })
                .collect();
            // A FIFO, device or broken link named like a prosthesis is refused by name, not
            // skipped.
            for f in &found {
                check_regular(f)?;
            }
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
            check_regular(p)?;
        }
    }
    Ok(out)
}

/// Errors unless `path` (links followed) is a regular file, saying what it is instead.
fn check_regular(path: &Path) -> Result<(), BatchError> {
    let refuse = |message: String| BatchError::Input {
        path: path.to_path_buf(),
        message,
    };
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => Ok(()),
        Ok(m) => Err(refuse(format!(
            "not a regular file but a {}: give prosthesis files (.stl, .toml) or directories of them",
            special_kind(&m.file_type())
        ))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            Err(refuse("no such file or directory".into()))
        }
        Err(e) => Err(refuse(e.to_string())),
    }
}

/// What a file that is neither regular nor a directory is.
fn special_kind(kind: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "FIFO (named pipe)";
        }
        if kind.is_char_device() || kind.is_block_device() {
            return "device";
        }
        if kind.is_socket() {
            return "socket";
        }
    }
    let _ = kind;
    "special file"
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

    #[cfg(unix)]
    #[test]
    fn a_fifo_named_like_a_prosthesis_is_refused_not_skipped() {
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("a.stl"), "x").unwrap();
        let fifo = d.path().join("pipe.stl");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if !made.is_ok_and(|s| s.success()) {
            eprintln!("mkfifo unavailable: skipped");
            return;
        }
        for given in [d.path().to_path_buf(), fifo.clone()] {
            let e = expand_inputs(&[given]).unwrap_err().to_string();
            assert!(e.contains("pipe.stl") && e.contains("FIFO"), "{e}");
        }
        let looped = d.path().join("loop.stl");
        std::os::unix::fs::symlink(&looped, &looped).unwrap();
        let e = expand_inputs(&[looped]).unwrap_err().to_string();
        assert!(
            e.contains("loop.stl") && e.contains("symbolic links"),
            "{e}"
        );
    }
}
