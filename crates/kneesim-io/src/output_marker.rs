//! [`OutputMarker`]: the hidden file by which a kneesim tool recognises a directory as its
//! own earlier output, and [`OutputRefusal`]: why a directory is not one.

use std::path::{Path, PathBuf};

use crate::{TemporaryName, WriteError, write_atomically};

/// The marker of a tool's output directory: the hidden file [`OutputMarker::FILE`] holding a
/// header line that names the tool and, one a line, the entries the tool wrote there.
///
/// A tool writes into a directory only if it is absent, empty, or holds this tool's marker
/// ([`OutputMarker::check_dir`]); `summary.json` or any other output file alone proves
/// nothing, since a user's directory may hold one too.
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use kneesim_io::OutputMarker;
/// let dir = tempfile::tempdir()?;
/// std::fs::write(dir.path().join("summary.json"), "{}")?;
/// // A summary.json alone is not a squat's output.
/// assert!(OutputMarker::check_dir(dir.path(), "squat", true).is_err());
/// OutputMarker::new("squat", ["summary.json"]).write(dir.path())?;
/// OutputMarker::check_dir(dir.path(), "squat", true)?;
/// // A file the tool did not write is named in the refusal.
/// std::fs::write(dir.path().join("notes.txt"), "mine")?;
/// let e = OutputMarker::check_dir(dir.path(), "squat", true).unwrap_err();
/// assert!(e.to_string().contains("notes.txt"), "{e}");
/// # Ok(())
/// # }
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputMarker {
    /// The tool that wrote the directory (`squat`, `batch`).
    pub tool: String,
    /// The entries (file and directory names) the tool wrote, without the marker itself.
    pub entries: Vec<String>,
}

/// A directory a tool may not write into: it would lose files that are not the tool's.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("output directory {}: {reason}", path.display())]
pub struct OutputRefusal {
    /// The directory given.
    pub path: PathBuf,
    /// Why, and what to do.
    pub reason: String,
}

/// Longest marker read (bytes): a few hundred names.
const MAX_MARKER_BYTES: u64 = 64 * 1024;

/// At most this many foreign entries are named in a refusal.
const NAMED_ENTRIES: usize = 5;

impl OutputMarker {
    /// The marker's file name, in the output directory.
    pub const FILE: &'static str = ".kneesim-output";

    /// A marker of `tool` listing `entries`.
    pub fn new<S: Into<String>>(tool: &str, entries: impl IntoIterator<Item = S>) -> Self {
        Self {
            tool: tool.into(),
            entries: entries.into_iter().map(Into::into).collect(),
        }
    }

    /// The header line of `tool`'s marker.
    fn header(tool: &str) -> String {
        format!(
            "# kneesim {tool} output: written by kneesim {tool}, which may replace this directory"
        )
    }

    /// The marker's text: the header, a comment, then one entry a line.
    pub fn text(&self) -> String {
        let mut s = Self::header(&self.tool) + "\n";
        s += "# The entries it wrote (a directory holding any other is not replaced):\n";
        for e in &self.entries {
            // A name that cannot stand on one line is left out: it then counts as foreign.
            if !e.contains(['\n', '\r']) {
                s += e;
                s.push('\n');
            }
        }
        s
    }

    /// Writes the marker into `dir` atomically.
    ///
    /// # Errors
    /// [`WriteError`] naming the marker file.
    pub fn write(&self, dir: &Path) -> Result<(), WriteError> {
        write_atomically(&dir.join(Self::FILE), self.text().as_bytes())
    }

    /// The marker in `dir`, if there is one (a regular file starting with a marker's header
    /// line); `None` otherwise, also when it cannot be read.
    pub fn read(dir: &Path) -> Option<Self> {
        let path = dir.join(Self::FILE);
        let bytes = crate::read_regular_file(&path, MAX_MARKER_BYTES).ok()?;
        let text = String::from_utf8(bytes).ok()?;
        let mut lines = text.lines();
        let first = lines.next()?;
        let tool = first
            .strip_prefix("# kneesim ")?
            .split_once(" output: ")?
            .0
            .to_string();
        if first != Self::header(&tool) {
            return None;
        }
        let entries = lines
            .filter(|l| !l.starts_with('#') && !l.is_empty())
            .map(str::to_string)
            .collect();
        Some(Self { tool, entries })
    }

    /// Whether `tool` may write into `dir`: it is absent, an empty directory, or holds `tool`'s
    /// marker — and, if `listed_only` (a tool that replaces the directory as a whole), nothing
    /// but the entries the marker lists, the marker and temporary files of atomic writes.
    ///
    /// # Errors
    /// [`OutputRefusal`] naming the directory, what in it is not the tool's, and what to do.
    pub fn check_dir(dir: &Path, tool: &str, listed_only: bool) -> Result<(), OutputRefusal> {
        let refuse = |reason: String| OutputRefusal {
            path: dir.to_path_buf(),
            reason,
        };
        let meta = match std::fs::metadata(dir) {
            Ok(m) => m,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
            Err(e) => {
                return Err(refuse(format!(
                    "cannot be inspected ({e}); choose another --out"
                )));
            }
        };
        if !meta.is_dir() {
            return Err(refuse(
                "is a file, not a directory; give a new or empty directory".into(),
            ));
        }
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .map_err(|e| refuse(format!("cannot be listed ({e}); choose another --out")))?
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        if names.is_empty() {
            return Ok(());
        }
        names.sort();
        let shown = |names: &[String]| {
            let mut s = names
                .iter()
                .take(NAMED_ENTRIES)
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(", ");
            if names.len() > NAMED_ENTRIES {
                s += &format!(" and {} more", names.len() - NAMED_ENTRIES);
            }
            s
        };
        match Self::read(dir) {
            // Only temporary files of atomic writes (another process of the same output
            // writing its marker at this moment, as the shards of a SLURM array do, or a
            // killed run's leftovers): as good as empty.
            None if names.iter().all(|n| TemporaryName::owner(n).is_some()) => Ok(()),
            None => Err(refuse(format!(
                "holds files that kneesim {tool} did not write ({}; it has no {} marker of an earlier {tool} output), so they would be lost; choose another --out, or move them out of it",
                shown(&names),
                Self::FILE
            ))),
            Some(m) if m.tool != tool => Err(refuse(format!(
                "is the output of kneesim {}, not of {tool}; choose another --out",
                m.tool
            ))),
            Some(m) if listed_only => {
                let foreign: Vec<String> = names
                    .into_iter()
                    .filter(|n| {
                        n != Self::FILE
                            && !m.entries.contains(n)
                            && TemporaryName::owner(n).is_none()
                    })
                    .collect();
                if foreign.is_empty() {
                    Ok(())
                } else {
                    Err(refuse(format!(
                        "is an earlier {tool} output, but also holds {} that {tool} did not write, and the next run replaces the directory as a whole; move {} out of it, or choose another --out",
                        shown(&foreign),
                        if foreign.len() == 1 { "it" } else { "them" }
                    )))
                }
            }
            Some(_) => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markers_read_back_and_foreign_or_edited_ones_do_not_count() {
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(OutputMarker::read(dir.path()), None);
        let m = OutputMarker::new("batch", ["report.md", "figures", "bad\nname"]);
        m.write(dir.path()).unwrap();
        let back = OutputMarker::read(dir.path()).unwrap();
        assert_eq!(back.tool, "batch");
        assert_eq!(back.entries, ["report.md", "figures"]);
        // A squat may not write into a batch's output, nor anyone into a directory whose
        // marker's header was edited.
        let e = OutputMarker::check_dir(dir.path(), "squat", true).unwrap_err();
        assert!(e.reason.contains("kneesim batch"), "{e}");
        std::fs::write(dir.path().join(OutputMarker::FILE), "summary.json\n").unwrap();
        assert_eq!(OutputMarker::read(dir.path()), None);
        let e = OutputMarker::check_dir(dir.path(), "batch", false).unwrap_err();
        assert!(e.reason.contains(OutputMarker::FILE), "{e}");
    }

    #[test]
    fn absent_and_empty_directories_may_be_written_files_may_not() {
        let dir = tempfile::tempdir().unwrap();
        OutputMarker::check_dir(&dir.path().join("new"), "squat", true).unwrap();
        OutputMarker::check_dir(dir.path(), "squat", true).unwrap();
        let file = dir.path().join("f");
        std::fs::write(&file, "x").unwrap();
        let e = OutputMarker::check_dir(&file, "squat", true).unwrap_err();
        assert!(e.reason.contains("is a file"), "{e}");
        assert_eq!(e.path, file);
    }

    #[test]
    fn a_listed_output_may_hold_temporaries_but_not_unlisted_entries() {
        let dir = tempfile::tempdir().unwrap();
        OutputMarker::new("squat", ["summary.json"])
            .write(dir.path())
            .unwrap();
        std::fs::write(dir.path().join("summary.json"), "{}").unwrap();
        std::fs::write(dir.path().join(".chi.csv.17.3.tmp"), "").unwrap();
        OutputMarker::check_dir(dir.path(), "squat", true).unwrap();
        std::fs::create_dir(dir.path().join("mine")).unwrap();
        let e = OutputMarker::check_dir(dir.path(), "squat", true).unwrap_err();
        assert!(e.reason.contains("`mine`"), "{e}");
        // A tool that only adds and overwrites its own files does not mind them.
        OutputMarker::check_dir(dir.path(), "squat", false).unwrap();
    }

    #[test]
    fn a_marker_being_written_by_another_shard_is_not_a_users_file() {
        // A SLURM array's shards claim one directory at once: one of them may be writing the
        // marker (its temporary name) while another looks.
        let dir = tempfile::tempdir().unwrap();
        let writing = dir
            .path()
            .join(format!("..kneesim-output.{}.0.tmp", u32::MAX));
        std::fs::write(&writing, "# kneesim batch output: …").unwrap();
        OutputMarker::check_dir(dir.path(), "batch", false).unwrap();
        std::fs::write(dir.path().join("notes.txt"), "mine").unwrap();
        let e = OutputMarker::check_dir(dir.path(), "batch", false).unwrap_err();
        assert!(e.reason.contains("`notes.txt`"), "{e}");
    }
}
