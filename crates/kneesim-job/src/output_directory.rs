//! [`OutputDirectory`]: a job's output directory, filled through a staging directory and put
//! in place as a whole.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::{JobError, OutputLock};
use kneesim_io::OutputMarker;

/// The file every complete or stopped job writes. It does not make a directory a job's
/// output: only the marker does ([`OUTPUT_TOOL`]).
pub const SUMMARY_FILE: &str = "summary.json";

/// The tool named in the [`kneesim_io::OutputMarker`] of a job's output directory.
pub const OUTPUT_TOOL: &str = "squat";

/// Where a job writes: the final directory `dir` and a staging directory beside it
/// (`.<name>.staging-<host>-<pid>-<n>` in the same parent, so the final rename stays on one
/// file system). Preparing sweeps the parent of the staging directories of runs that were
/// killed ([`Leftovers::sweep_stale`](crate::Leftovers::sweep_stale)).
///
/// [`prepare`](Self::prepare) claims `dir` ([`OutputLock`]: a second run on the same
/// directory is refused while the first goes on) and checks it before anything is simulated:
/// it must not exist, be an empty directory, or be a previous job's output — recognised by
/// the [`kneesim_io::OutputMarker`] a job writes into it (not by `summary.json`, which a
/// user's directory may hold too), holding nothing but the entries that marker lists.
/// Anything else (a file, a directory of other files, an earlier output the user added
/// files to) is refused rather than overwritten. [`publish`](Self::publish) writes the
/// marker and replaces `dir` by the staging directory, so `dir` never mixes the files of two
/// runs; [`discard`](Self::discard) (also on drop) removes the staging directory. The lock
/// is released when the value is dropped.
#[derive(Debug)]
pub struct OutputDirectory {
    dir: PathBuf,
    staging: PathBuf,
    published: bool,
    _lock: OutputLock,
}

/// Distinguishes the staging directories of concurrent jobs in one process.
static STAGING_COUNTER: AtomicUsize = AtomicUsize::new(0);

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> JobError + '_ {
    move |source| JobError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// An [`OutputMarker::check_dir`] refusal as a job error.
fn refusal(r: kneesim_io::OutputRefusal) -> JobError {
    JobError::OutputDirectory {
        path: r.path,
        reason: r.reason,
    }
}

/// `create_dir_all`, tried again a few times: another job finishing may remove an empty
/// parent it made between the mkdirs.
fn create_parent(dir: &Path) -> std::io::Result<()> {
    let mut made = std::fs::create_dir_all(dir);
    for _ in 0..3 {
        if made.is_ok() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
        made = std::fs::create_dir_all(dir);
    }
    made
}

/// Longest file name [`OutputDirectory::file_name_for`] gives (characters).
const MAX_NAME_CHARS: usize = 100;

impl OutputDirectory {
    /// A prosthesis name (a manifest's `name`, free text) made a single, safe file name, for
    /// the default output directory `results/<name>/`: every character but ASCII letters,
    /// digits and `._-+` becomes `_` (so `/`, `\` and `..` cannot leave the results root),
    /// leading dots are dropped (no hidden or `..` directory), at most 100 characters, and
    /// `prosthesis` if nothing is left.
    ///
    /// ```
    /// use kneesim_job::OutputDirectory;
    /// assert_eq!(OutputDirectory::file_name_for("../../../../tmp/x"), "_.._.._.._tmp_x");
    /// assert_eq!(OutputDirectory::file_name_for("/tmp/x"), "_tmp_x");
    /// assert_eq!(OutputDirectory::file_name_for("PS knee, size 3"), "PS_knee__size_3");
    /// assert_eq!(OutputDirectory::file_name_for(".."), "prosthesis");
    /// ```
    pub fn file_name_for(name: &str) -> String {
        let safe: String = name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || "._-+".contains(c) {
                    c
                } else {
                    '_'
                }
            })
            .skip_while(|&c| c == '.')
            .take(MAX_NAME_CHARS)
            .collect();
        if safe.is_empty() {
            "prosthesis".into()
        } else {
            safe
        }
    }

    /// Claims and checks `dir` and creates an empty staging directory beside it (creating
    /// the parent directories).
    ///
    /// # Errors
    /// [`JobError::OutputDirectory`], naming `dir`, if `dir` is a file, a directory that is
    /// neither empty nor a previous job's output (or holds entries that output did not),
    /// has no final component, is being written by another run, or cannot be made (its
    /// parent is not writable).
    pub fn prepare(dir: &Path) -> Result<Self, JobError> {
        let refuse = |reason: String| JobError::OutputDirectory {
            path: dir.to_path_buf(),
            reason,
        };
        let name = dir.file_name().ok_or_else(|| {
            refuse("has no final component; name the directory, e.g. results/knee".into())
        })?;
        let parent = match dir.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        // A file in the way is named as such before anything is made.
        OutputMarker::check_dir(dir, OUTPUT_TOOL, true).map_err(refusal)?;
        create_parent(&parent).map_err(|e| {
            refuse(format!(
                "cannot be made: its parent directory {} cannot be created ({e}); choose another --out",
                parent.display()
            ))
        })?;
        let lock = OutputLock::acquire(dir)?;
        // Again under the lock: another run may have published in between.
        OutputMarker::check_dir(dir, OUTPUT_TOOL, true).map_err(refusal)?;
        // Leftovers of interrupted runs beside it (of processes gone from this machine).
        crate::Leftovers::in_dirs([parent.clone()]).sweep_stale();
        let staging = parent.join(format!(
            ".{}.staging-{}-{}-{}",
            name.to_string_lossy(),
            crate::host_tag(),
            std::process::id(),
            STAGING_COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&staging);
        create_parent(&staging).map_err(|e| {
            refuse(format!(
                "cannot be written: no directory can be made in its parent {} ({e}); choose a writable --out",
                parent.display()
            ))
        })?;
        Ok(Self {
            dir: dir.to_path_buf(),
            staging,
            published: false,
            _lock: lock,
        })
    }

    /// The final directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The staging directory the outputs are written into.
    pub fn staging(&self) -> &Path {
        &self.staging
    }

    /// Writes the marker listing the staging directory's entries, then replaces the final
    /// directory by the staging directory: an earlier output there is moved aside, the staging directory renamed into place, and the earlier one removed.
    ///
    /// # Errors
    /// [`JobError::Io`] if a rename fails (the earlier output is then put back).
    pub fn publish(mut self) -> Result<PathBuf, JobError> {
        let old = self.staging.with_file_name(
            self.staging
                .file_name()
                .map(|n| n.to_string_lossy().replace(".staging-", ".old-"))
                .unwrap_or_default(),
        );
        let mut entries: Vec<String> = std::fs::read_dir(&self.staging)
            .map_err(io_error(&self.staging))?
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n != OutputMarker::FILE)
            .collect();
        entries.sort();
        OutputMarker::new(OUTPUT_TOOL, entries)
            .write(&self.staging)
            .map_err(|e| JobError::Io {
                path: e.path,
                source: e.source,
            })?;
        let had_old = self.dir.exists();
        if had_old {
            let _ = std::fs::remove_dir_all(&old);
            std::fs::rename(&self.dir, &old).map_err(io_error(&self.dir))?;
        }
        if let Err(e) = std::fs::rename(&self.staging, &self.dir) {
            if had_old {
                let _ = std::fs::rename(&old, &self.dir);
            }
            return Err(io_error(&self.dir)(e));
        }
        self.published = true;
        if had_old {
            std::fs::remove_dir_all(&old).map_err(io_error(&old))?;
        }
        Ok(self.dir.clone())
    }

    /// Removes the staging directory and what was written into it.
    pub fn discard(self) {
        // Drop does it.
    }
}

impl Drop for OutputDirectory {
    fn drop(&mut self) {
        if !self.published {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_published_run_replaces_the_earlier_one_as_a_whole() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("knee");
        let first = OutputDirectory::prepare(&dir).unwrap();
        std::fs::write(first.staging().join(SUMMARY_FILE), "1").unwrap();
        std::fs::write(first.staging().join("trajectory.json"), "complete").unwrap();
        assert!(!dir.exists(), "nothing appears before publishing");
        first.publish().unwrap();
        let second = OutputDirectory::prepare(&dir).unwrap();
        std::fs::write(second.staging().join(SUMMARY_FILE), "2").unwrap();
        std::fs::write(second.staging().join("trajectory-partial.json"), "stopped").unwrap();
        second.publish().unwrap();
        let mut names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        assert_eq!(
            names,
            [
                OutputMarker::FILE,
                "summary.json",
                "trajectory-partial.json"
            ]
        );
        // Nothing left beside it but the output directory.
        assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_discarded_run_leaves_nothing_and_foreign_directories_are_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("knee");
        let job = OutputDirectory::prepare(&dir).unwrap();
        std::fs::write(job.staging().join(SUMMARY_FILE), "1").unwrap();
        job.discard();
        assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0);

        std::fs::create_dir(&dir).unwrap();
        std::fs::write(dir.join("notes.txt"), "mine").unwrap();
        let e = OutputDirectory::prepare(&dir).unwrap_err();
        assert!(matches!(e, JobError::OutputDirectory { .. }), "{e}");
        let file = tmp.path().join("file");
        std::fs::write(&file, "x").unwrap();
        assert!(matches!(
            OutputDirectory::prepare(&file),
            Err(JobError::OutputDirectory { .. })
        ));
        assert!(matches!(
            OutputDirectory::prepare(&file.join("below")),
            Err(JobError::OutputDirectory { .. })
        ));
        assert_eq!(std::fs::read(dir.join("notes.txt")).unwrap(), b"mine");
    }
}
