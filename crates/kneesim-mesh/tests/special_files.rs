//! Inputs that are not regular files, or far too large, are refused at once — they neither
//! block (a FIFO) nor exhaust memory (`/dev/zero`) — with errors naming the file.

use kneesim_mesh::{MeshError, read_stl_file, read_stl_file_with_limit};

#[cfg(unix)]
#[test]
fn a_fifo_is_refused_without_blocking() {
    let dir = std::env::temp_dir().join(format!("kneesim-fifo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("femur.stl");
    let _ = std::fs::remove_file(&fifo);
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("mkfifo unavailable: skipped");
        return;
    }
    // A read of the FIFO would block this test forever.
    let err = read_stl_file(&fifo).unwrap_err();
    assert!(
        matches!(err, MeshError::NotARegularFile { kind, .. } if kind.contains("FIFO")),
        "{err}"
    );
    assert!(err.to_string().contains("femur.stl"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn a_link_to_dev_zero_is_refused_as_a_device() {
    let dir = std::env::temp_dir().join(format!("kneesim-zero-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let link = dir.join("tibia.stl");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    let err = read_stl_file(&link).unwrap_err();
    assert!(
        matches!(
            err,
            MeshError::NotARegularFile {
                kind: "character device",
                ..
            }
        ),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_file_above_the_limit_is_refused_before_it_is_read() {
    let dir = std::env::temp_dir().join(format!("kneesim-big-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("big.stl");
    std::fs::write(&path, vec![b' '; 4096]).unwrap();
    let err = read_stl_file_with_limit(&path, 1000).unwrap_err();
    assert!(
        matches!(
            err,
            MeshError::FileTooLarge {
                bytes: 4096,
                limit: 1000,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("big.stl") && err.to_string().contains("decimate"));
    std::fs::remove_dir_all(&dir).unwrap();
}
