//! [`Leftovers`]: the hidden files and directories an interrupted run leaves, found by name
//! and removed — a process's own when it is interrupted, a dead process's at the next start.
//!
//! Names (all hidden, in the directory they belong to):
//! - `.<name>.staging-<host>-<pid>-<n>/`, `.<name>.old-<host>-<pid>-<n>/`: an
//!   [`OutputDirectory`](crate::OutputDirectory)'s staging directory and the earlier output it
//!   moves aside while publishing;
//! - `.<name>.kneesim-lock`: an [`OutputLock`](crate::OutputLock), whose owner (host and pid)
//!   is read from the file and treated as a staging directory's;
//! - `.<file>.<pid>.<n>.tmp`: a temporary file of an atomic write (every output file is written
//!   through `kneesim_io::write_atomically`, whose [`TemporaryName`](kneesim_io::TemporaryName)
//!   this module reads back).
//!
//! A staging directory is another process's until that process is gone: it is swept only when
//! its host is this machine and no process `<pid>` runs here (`/proc/<pid>`), so shards of
//! one batch on other nodes of a shared file system keep theirs. A temporary file names no
//! host; it lives for the milliseconds to seconds of one write, so it is swept when no process
//! `<pid>` runs here and it is older than [`STALE_TEMPORARY_S`]. Elsewhere than Linux
//! (no `/proc`) nothing is taken for dead.

use std::path::{Path, PathBuf};
use std::time::Duration;

/// Age after which a temporary file of a process not running here is a leftover (s): one
/// atomic write takes at most seconds (a 130 MB trajectory).
pub const STALE_TEMPORARY_S: u64 = 600;

/// This machine's name as used in staging-directory names: the host name with every
/// character but ASCII letters and digits dropped (`localhost` when unknown).
pub fn host_tag() -> String {
    let raw = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| std::fs::read_to_string("/etc/hostname"))
        .unwrap_or_default();
    let tag: String = raw.chars().filter(char::is_ascii_alphanumeric).collect();
    if tag.is_empty() {
        "localhost".into()
    } else {
        tag
    }
}

/// What a hidden entry is, from its name.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Leftover {
    /// A staging or moved-aside directory of process `pid` on host `host`.
    Staging { host: String, pid: u32 },
    /// A temporary file of process `pid`.
    Temporary { pid: u32 },
}

fn classify(name: &str) -> Option<Leftover> {
    if !name.starts_with('.') {
        return None;
    }
    for marker in [".staging-", ".old-"] {
        if let Some(pos) = name.rfind(marker) {
            let tail = &name[pos + marker.len()..];
            let mut parts = tail.rsplitn(3, '-');
            let _n: u64 = parts.next()?.parse().ok()?;
            let pid: u32 = parts.next()?.parse().ok()?;
            let host = parts.next()?.to_string();
            return Some(Leftover::Staging { host, pid });
        }
    }
    kneesim_io::TemporaryName::owner(name).map(|t| Leftover::Temporary { pid: t.pid })
}

/// Whether process `pid` runs on this machine (`false` only when `/proc` says so).
pub(crate) fn running_here(pid: u32) -> bool {
    if !Path::new("/proc/self").exists() {
        return true;
    }
    Path::new(&format!("/proc/{pid}")).exists()
}

/// Removes a file or a directory tree; errors are ignored (another process may be removing
/// it too).
fn remove(path: &Path) -> bool {
    let result = if path.is_dir() {
        std::fs::remove_dir_all(path)
    } else {
        std::fs::remove_file(path)
    };
    result.is_ok()
}

/// The leftovers of interrupted runs in some directories.
#[derive(Debug, Clone, Default)]
pub struct Leftovers {
    /// The directories looked in (not their subdirectories).
    pub dirs: Vec<PathBuf>,
}

impl Leftovers {
    /// The leftovers in these directories.
    pub fn in_dirs(dirs: impl IntoIterator<Item = PathBuf>) -> Self {
        Self {
            dirs: dirs.into_iter().collect(),
        }
    }

    /// Removes those of processes that no longer run (see the module documentation); returns
    /// what it removed. Call it at start.
    pub fn sweep_stale(&self) -> Vec<PathBuf> {
        let host = host_tag();
        self.remove_where(|entry, kind| match kind {
            Leftover::Staging { host: h, pid } => *h == host && !running_here(*pid),
            Leftover::Temporary { pid } => {
                !running_here(*pid)
                    && entry
                        .metadata()
                        .and_then(|m| m.modified())
                        .ok()
                        .and_then(|t| t.elapsed().ok())
                        .is_some_and(|age| age > Duration::from_secs(STALE_TEMPORARY_S))
            }
        })
    }

    /// Removes this process's own (all of them: call it when interrupted, before exiting);
    /// returns what it removed.
    pub fn remove_own(&self) -> Vec<PathBuf> {
        let (host, me) = (host_tag(), std::process::id());
        self.remove_where(|_, kind| match kind {
            Leftover::Staging { host: h, pid } => *h == host && *pid == me,
            Leftover::Temporary { pid } => *pid == me,
        })
    }

    fn remove_where(
        &self,
        mut pick: impl FnMut(&std::fs::DirEntry, &Leftover) -> bool,
    ) -> Vec<PathBuf> {
        let mut removed = Vec::new();
        for dir in &self.dirs {
            let Ok(entries) = std::fs::read_dir(dir) else {
                continue;
            };
            for entry in entries.flatten() {
                let name = entry.file_name();
                let lock = name.to_str().is_some_and(|n| {
                    n.starts_with('.') && n.ends_with(crate::output_lock::LOCK_SUFFIX)
                });
                let kind = if lock {
                    crate::OutputLock::owner(&entry.path())
                        .map(|(host, pid)| Leftover::Staging { host, pid })
                } else {
                    name.to_str().and_then(classify)
                };
                let Some(kind) = kind else {
                    continue;
                };
                if pick(&entry, &kind) && remove(&entry.path()) {
                    removed.push(entry.path());
                }
            }
        }
        removed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_recognised_and_others_left_alone() {
        assert_eq!(
            classify(".knee.staging-node07-4242-3"),
            Some(Leftover::Staging {
                host: "node07".into(),
                pid: 4242
            })
        );
        assert_eq!(
            classify(".my-knee-2.old-node-a-17-0"),
            Some(Leftover::Staging {
                host: "node-a".into(),
                pid: 17
            })
        );
        assert_eq!(
            classify(".trajectory.json.4242.12.tmp"),
            Some(Leftover::Temporary { pid: 4242 })
        );
        for other in [
            "trajectory.json",
            ".gitignore",
            ".knee.staging-",
            ".x.tmp",
            "knee.staging-h-1-2",
            ".notes.1.tmp",
        ] {
            assert_eq!(classify(other), None, "{other}");
        }
    }
}
