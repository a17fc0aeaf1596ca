//! Atomic file replacement: write a temporary file in the same directory, then rename.

use std::fs::{self, OpenOptions};
use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::PlotError;

/// Writes `bytes` to `path` atomically: the data go to a fresh temporary file in the same
/// directory (so the rename cannot cross file systems), which is flushed to disk and then
/// renamed over `path`. Readers see either the old file or the complete new one, never a
/// partial write. The temporary file is removed on failure.
///
/// # Errors
/// [`PlotError::InvalidPath`] if `path` has no file name; [`PlotError::Io`] otherwise.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let file_name = path
        .file_name()
        .ok_or_else(|| PlotError::InvalidPath(path.to_path_buf()))?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let tmp = dir.join(format!(
        ".{}.{}.{}.tmp",
        file_name.to_string_lossy(),
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let result = (|| {
        let mut file = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        drop(file);
        fs::rename(&tmp, path)
    })();
    result.map_err(|source| {
        // Best effort: the temporary file may not exist if `open` failed.
        let _ = fs::remove_file(&tmp);
        PlotError::Io {
            path: path.to_path_buf(),
            source,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_file_and_leaves_no_temporaries() {
        let dir = std::env::temp_dir().join(format!("kneesim-plot-aw-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let path = dir.join("out.txt");
        write_atomically(&path, b"first").unwrap();
        write_atomically(&path, b"second").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        let names: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
        let missing = dir.join("no-such-dir").join("x.txt");
        assert!(matches!(
            write_atomically(&missing, b"x"),
            Err(PlotError::Io { .. })
        ));
        fs::remove_dir_all(&dir).unwrap();
    }
}
