//! [`write_atomically`], [`write_atomically_with`]: whole-file writes that a crash cannot leave
//! half done.

use std::fs::OpenOptions;
use std::io::{BufWriter, Write};
use std::path::Path;

use crate::{TemporaryName, WriteError};

/// Writes `bytes` to `path` atomically ([`write_atomically_with`]).
///
/// # Errors
/// As [`write_atomically_with`].
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    write_atomically_with(path, |w| w.write_all(bytes))
}

/// Writes `path` through `fill` atomically: the bytes go to a fresh temporary file in the same
/// directory ([`TemporaryName`]: `.<name>.<pid>.<n>.tmp`, created new, so two writers never
/// share one), which is flushed and synced to disk and then renamed over `path`. Readers see
/// the old file or the complete new one, never a partial write; on any error the temporary
/// file is removed and `path` is untouched. The file gets the ordinary mode of a new file
/// (0666 less the umask, 0644 usually).
///
/// # Errors
/// [`WriteError`] with the I/O error of creating, filling, syncing or renaming the temporary
/// file (`InvalidInput` when `path` has no file name).
pub fn write_atomically_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), WriteError> {
    let error = |source| WriteError {
        path: path.to_path_buf(),
        source,
    };
    let tmp = TemporaryName::fresh().path_for(path).ok_or_else(|| {
        error(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "the path has no file name",
        ))
    })?;
    let result = (|| {
        let file = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        let mut w = BufWriter::new(file);
        fill(&mut w)?;
        w.flush()?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|source| {
        // Best effort: the temporary file may not exist if `open` failed.
        let _ = std::fs::remove_file(&tmp);
        error(source)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_whole_files_and_leaves_nothing_on_failure() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        write_atomically(&path, b"first").unwrap();
        write_atomically_with(&path, |w| w.write_all(b"second")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        // A writer that fails half way leaves the previous file and no temporary behind.
        let err = write_atomically_with(&path, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("disk full"))
        })
        .unwrap_err();
        assert_eq!(err.path, path);
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        // A missing directory and a path without a file name are errors naming the path.
        let missing = dir.path().join("no-such-dir").join("x.txt");
        let err = write_atomically(&missing, b"x").unwrap_err();
        assert_eq!(err.source.kind(), std::io::ErrorKind::NotFound);
        let err = write_atomically(Path::new("/"), b"x").unwrap_err();
        assert_eq!(err.source.kind(), std::io::ErrorKind::InvalidInput);
    }

    #[cfg(unix)]
    #[test]
    fn files_get_the_mode_of_any_new_file_not_0600() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let plain = dir.path().join("plain");
        std::fs::write(&plain, b"x").unwrap();
        let atomic = dir.path().join("atomic");
        write_atomically(&atomic, b"x").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&atomic), mode(&plain));
    }
}
