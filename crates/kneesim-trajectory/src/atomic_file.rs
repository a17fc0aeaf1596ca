//! [`write_file_atomically`]: whole-file writes that a crash cannot leave half done.

use std::io::{BufWriter, Write};
use std::path::Path;

/// Writes `path` through `fill` atomically: the bytes go to a fresh, uniquely named temporary
/// file in the same directory (`tempfile`), which is flushed and synced to disk and then
/// renamed over `path`. Readers see the old file or the complete new one, never a partial
/// write; on any error the temporary file is removed and `path` is untouched.
///
/// # Errors
/// The I/O error of creating, filling, syncing or renaming the temporary file.
pub fn write_file_atomically(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
    {
        let mut w = BufWriter::new(tmp.as_file_mut());
        fill(&mut w)?;
        w.flush()?;
    }
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_whole_files_and_leaves_nothing_on_failure() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        write_file_atomically(&path, |w| w.write_all(b"first")).unwrap();
        write_file_atomically(&path, |w| w.write_all(b"second")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        // A writer that fails half way leaves the previous file and no temporary behind.
        let err = write_file_atomically(&path, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("disk full"))
        });
        assert!(err.is_err());
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
