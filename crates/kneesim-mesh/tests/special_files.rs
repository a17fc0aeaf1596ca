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

#[test]
fn text_that_is_not_an_stl_is_named_as_such() {
    // Before: "binary STL header declares 3407927 triangles … truncated".
    let manifest = b"name = \"knee\"\nstl = \"knee.stl\"\n[squat]\nligaments = true\n".to_vec();
    let passwd =
        b"root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1:daemon:/usr/sbin:/usr/sbin/nologin\n"
            .to_vec();
    let mut utf16 = vec![0xff, 0xfe];
    for c in "solid knee\n facet normal 0 0 1\n".encode_utf16() {
        utf16.extend_from_slice(&c.to_le_bytes());
    }
    let utf16_no_bom: Vec<u8> = utf16[2..].to_vec();
    for (bytes, kind) in [
        (manifest, "a TOML file"),
        (passwd, "a text file"),
        (utf16, "UTF-16 text"),
        (utf16_no_bom, "UTF-16 text"),
    ] {
        let e = kneesim_mesh::parse_stl(&bytes, "femur.stl").unwrap_err();
        assert!(
            matches!(&e, MeshError::NotAnStl { kind: k, .. } if *k == kind),
            "{kind}: {e}"
        );
        let msg = e.to_string();
        assert!(
            msg.contains("femur.stl") && msg.contains("not an STL"),
            "{msg}"
        );
        assert!(!msg.contains("triangles"), "{msg}");
    }
}
