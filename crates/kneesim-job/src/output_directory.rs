//! [`OutputDirectory`]: a job's output directory, filled through a staging directory and put
//! in place as a whole.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::JobError;

/// The file every complete or stopped job writes; a directory holding it is a previous job's
/// output and may be replaced.
pub const SUMMARY_FILE: &str = "summary.json";

/// Where a job writes: the final directory `dir` and a staging directory beside it
/// (`.<name>.staging-<host>-<pid>-<n>` in the same parent, so the final rename stays on one
/// file system). Preparing sweeps the parent of the staging directories of runs that were
/// killed ([`Leftovers::sweep_stale`](crate::Leftovers::sweep_stale)).
///
/// [`prepare`](Self::prepare) checks `dir` before anything is simulated: it must not exist, be
/// an empty directory, or be a previous job's output (it holds `summary.json`); anything else
/// (a file, a directory of other files) is refused rather than overwritten.
/// [`publish`](Self::publish) replaces `dir` by the staging directory, so `dir` never mixes
/// the files of two runs; [`discard`](Self::discard) (also on drop) removes the staging
/// directory.
#[derive(Debug)]
pub struct OutputDirectory {
    dir: PathBuf,
    staging: PathBuf,
    published: bool,
}

/// Distinguishes the staging directories of concurrent jobs in one process.
static STAGING_COUNTER: AtomicUsize = AtomicUsize::new(0);

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> JobError + '_ {
    move |source| JobError::Io {
        path: path.to_path_buf(),
        source,
    }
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

    /// Checks `dir` and creates an empty staging directory beside it (creating the parent
    /// directories).
    ///
    /// # Errors
    /// [`JobError::OutputDirectory`] if `dir` is a file, a directory that is neither empty nor
    /// a previous job's output, or has no final component; [`JobError::Io`] if the staging
    /// directory cannot be made.
    pub fn prepare(dir: &Path) -> Result<Self, JobError> {
        Self::check(dir)?;
        let name = dir.file_name().ok_or_else(|| JobError::OutputDirectory {
            path: dir.to_path_buf(),
            reason: "has no final component; name the directory, e.g. results/knee".into(),
        })?;
        let parent = match dir.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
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
        // Another job finishing may remove an empty parent it made between the mkdirs of
        // create_dir_all; try again a few times.
        let mut made = std::fs::create_dir_all(&staging);
        for _ in 0..3 {
            if made.is_ok() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
            made = std::fs::create_dir_all(&staging);
        }
        made.map_err(io_error(&staging))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            staging,
            published: false,
        })
    }

    fn check(dir: &Path) -> Result<(), JobError> {
        let refuse = |reason: &str| JobError::OutputDirectory {
            path: dir.to_path_buf(),
            reason: reason.into(),
        };
        if !dir.exists() {
            return Ok(());
        }
        if !dir.is_dir() {
            return Err(refuse(
                "is a file, not a directory; give a new or empty directory",
            ));
        }
        let mut entries = std::fs::read_dir(dir).map_err(io_error(dir))?;
        if entries.next().is_none() || dir.join(SUMMARY_FILE).is_file() {
            return Ok(());
        }
        Err(refuse(
            "holds other files and no summary.json of an earlier squat, so it would be overwritten; give a new or empty directory",
        ))
    }

    /// The final directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The staging directory the outputs are written into.
    pub fn staging(&self) -> &Path {
        &self.staging
    }

    /// Replaces the final directory by the staging directory: an earlier output there is
    /// moved aside, the staging directory renamed into place, and the earlier one removed.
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
        assert_eq!(names, ["summary.json", "trajectory-partial.json"]);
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
            Err(JobError::Io { .. })
        ));
        assert_eq!(std::fs::read(dir.join("notes.txt")).unwrap(), b"mine");
    }
}
