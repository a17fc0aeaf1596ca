//! [`TemporaryName`]: the one naming scheme of the temporary files of atomic writes.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The temporary file of an atomic write of `<dir>/<name>`: `<dir>/.<name>.<pid>.<n>.tmp`,
/// hidden, beside its destination (so the rename cannot cross file systems), unique per
/// process (`pid`) and write (`n`, a counter of this process). A sweep of leftovers reads the
/// owning process back from the name ([`TemporaryName::owner`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TemporaryName {
    /// The process that writes (wrote) the temporary file.
    pub pid: u32,
    /// The write's number within that process.
    pub n: u64,
}

impl TemporaryName {
    /// A fresh name for a write of this process.
    pub fn fresh() -> Self {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        Self {
            pid: std::process::id(),
            n: COUNTER.fetch_add(1, Ordering::Relaxed),
        }
    }

    /// The temporary path for the destination `path` (in its directory, `.` if it has none).
    /// `None` if `path` has no file name.
    pub fn path_for(&self, path: &Path) -> Option<PathBuf> {
        let name = path.file_name()?;
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        Some(dir.join(self.file_name(name)))
    }

    fn file_name(&self, name: &OsStr) -> String {
        format!(".{}.{}.{}.tmp", name.to_string_lossy(), self.pid, self.n)
    }

    /// The name's process and write number if `file_name` is a temporary file of this scheme
    /// (`.trajectory.json.4242.12.tmp` → pid 4242, n 12), else `None`.
    ///
    /// ```
    /// use kneesim_io::TemporaryName;
    /// let t = TemporaryName::owner(".trajectory.json.4242.12.tmp");
    /// assert_eq!(t, Some(TemporaryName { pid: 4242, n: 12 }));
    /// assert_eq!(TemporaryName::owner("trajectory.json"), None);
    /// ```
    pub fn owner(file_name: &str) -> Option<Self> {
        let stem = file_name.strip_prefix('.')?.strip_suffix(".tmp")?;
        let mut parts = stem.rsplitn(3, '.');
        let n: u64 = parts.next()?.parse().ok()?;
        let pid: u32 = parts.next()?.parse().ok()?;
        parts.next().filter(|name| !name.is_empty())?;
        Some(Self { pid, n })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back_and_others_are_not_temporaries() {
        let t = TemporaryName { pid: 17, n: 3 };
        let path = t.path_for(Path::new("out/chi.csv")).unwrap();
        assert_eq!(path, Path::new("out/.chi.csv.17.3.tmp"));
        let name = path.file_name().unwrap().to_str().unwrap();
        assert_eq!(TemporaryName::owner(name), Some(t));
        assert_eq!(
            t.path_for(Path::new("x.svg")).unwrap(),
            Path::new("./.x.svg.17.3.tmp")
        );
        assert_eq!(t.path_for(Path::new("/")), None);
        for other in [
            "trajectory.json",
            ".gitignore",
            ".x.tmp",
            ".notes.1.tmp",
            ".1.2.tmp",
            ".1.2.tmp",
            ".a.x.2.tmp",
        ] {
            assert_eq!(TemporaryName::owner(other), None, "{other}");
        }
    }
}
