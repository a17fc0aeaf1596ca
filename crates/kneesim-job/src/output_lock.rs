//! [`OutputLock`]: one job at a time writes a given output directory.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::JobError;

/// An exclusive claim on an output directory `dir`: the hidden file `.<name>.kneesim-lock`
/// beside it (in its parent), created with `create_new` (so of two runs racing for it, one
/// wins), holding `<host> <pid>` of its owner, and removed on drop.
///
/// A lock whose owner is gone — its host is this machine and no process `<pid>` runs here —
/// is taken over (a killed run's); Ctrl-C removes its own
/// ([`Leftovers::remove_own`](crate::Leftovers::remove_own)).
#[derive(Debug)]
pub struct OutputLock {
    path: PathBuf,
}

/// What ends a lock file's name.
pub(crate) const LOCK_SUFFIX: &str = ".kneesim-lock";

impl OutputLock {
    /// The lock file of output directory `dir` (`None` if `dir` has no final component).
    pub fn path_for(dir: &Path) -> Option<PathBuf> {
        let name = dir.file_name()?;
        let parent = match dir.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        Some(parent.join(format!(".{}{LOCK_SUFFIX}", name.to_string_lossy())))
    }

    /// The owner (`host`, `pid`) written in the lock file at `path`, if it can be read.
    pub(crate) fn owner(path: &Path) -> Option<(String, u32)> {
        let text = kneesim_io::read_regular_file(path, 1024).ok()?;
        let text = String::from_utf8(text).ok()?;
        let (host, pid) = text.trim().split_once(' ')?;
        Some((host.to_string(), pid.parse().ok()?))
    }

    /// Claims `dir` for this process. Its parent must exist.
    ///
    /// # Errors
    /// [`JobError::OutputDirectory`] naming `dir` if another run (live, or on another host)
    /// holds it, or if no lock file can be made in its parent (a read-only parent).
    pub fn acquire(dir: &Path) -> Result<Self, JobError> {
        let refuse = |reason: String| JobError::OutputDirectory {
            path: dir.to_path_buf(),
            reason,
        };
        let path = Self::path_for(dir).ok_or_else(|| {
            refuse("has no final component; name the directory, e.g. results/knee".into())
        })?;
        let me = format!("{} {}\n", crate::host_tag(), std::process::id());
        for attempt in 0..2 {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    let written = f.write_all(me.as_bytes()).and_then(|()| f.sync_all());
                    let lock = Self { path };
                    written.map_err(|e| {
                        refuse(format!(
                            "cannot write its lock file {} ({e})",
                            lock.path.display()
                        ))
                    })?;
                    return Ok(lock);
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let owner = Self::owner(&path);
                    let dead = owner.as_ref().is_some_and(|(host, pid)| {
                        *host == crate::host_tag() && !crate::leftovers::running_here(*pid)
                    });
                    if dead && attempt == 0 {
                        // A killed run's: take it over.
                        let _ = std::fs::remove_file(&path);
                        continue;
                    }
                    let who = match owner {
                        Some((host, pid)) => format!("process {pid} on {host}"),
                        None => "a run that is starting".into(),
                    };
                    return Err(refuse(format!(
                        "is being written by another run ({who}, lock file {}); wait for it to finish, or choose another --out (delete the lock file only if no such run is going on)",
                        path.display()
                    )));
                }
                Err(e) => {
                    let parent = path.parent().unwrap_or(Path::new("."));
                    return Err(refuse(format!(
                        "cannot be written: nothing can be created in its parent directory {} ({e}); choose a writable --out",
                        parent.display()
                    )));
                }
            }
        }
        Err(refuse(format!(
            "its lock file {} keeps reappearing; wait for the other run, or choose another --out",
            path.display()
        )))
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}
