//! [`read_regular_file`]: a whole regular file, never more than a limit.

use std::path::Path;

use crate::ReadRefusal;

/// Reads a whole file if it is a regular file (symbolic links followed) of at most
/// `max_bytes`; never opens a FIFO or device, and never reads more than `max_bytes` + 1 bytes
/// even if the file grows meanwhile.
///
/// # Errors
/// [`ReadRefusal`].
pub fn read_regular_file(path: &Path, max_bytes: u64) -> Result<Vec<u8>, ReadRefusal> {
    use std::io::Read;
    let meta = std::fs::metadata(path).map_err(ReadRefusal::Io)?;
    let kind = meta.file_type();
    if !kind.is_file() {
        return Err(ReadRefusal::NotARegularFile(file_kind(&kind)));
    }
    if meta.len() > max_bytes {
        return Err(ReadRefusal::TooLarge(meta.len(), max_bytes));
    }
    let file = std::fs::File::open(path).map_err(ReadRefusal::Io)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(max_bytes + 1)
        .read_to_end(&mut bytes)
        .map_err(ReadRefusal::Io)?;
    if bytes.len() as u64 > max_bytes {
        return Err(ReadRefusal::TooLarge(bytes.len() as u64, max_bytes));
    }
    Ok(bytes)
}

/// A name for a file type that is not a regular file.
fn file_kind(kind: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "FIFO (named pipe)";
        }
        if kind.is_char_device() {
            return "character device";
        }
        if kind.is_block_device() {
            return "block device";
        }
        if kind.is_socket() {
            return "socket";
        }
    }
    if kind.is_dir() {
        "directory"
    } else {
        "special file"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directories_and_oversized_files_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        assert!(matches!(
            read_regular_file(dir.path(), 10),
            Err(ReadRefusal::NotARegularFile("directory"))
        ));
        let path = dir.path().join("f");
        std::fs::write(&path, b"12345").unwrap();
        assert!(matches!(
            read_regular_file(&path, 4),
            Err(ReadRefusal::TooLarge(5, 4))
        ));
        assert_eq!(read_regular_file(&path, 5).unwrap(), b"12345");
        let missing = read_regular_file(&dir.path().join("none"), 5).unwrap_err();
        assert_eq!(
            std::io::Error::from(missing).kind(),
            std::io::ErrorKind::NotFound
        );
    }
}
