//! Where `cargo test` puts the package's examples, for the tests that run them as a user would.
#![allow(dead_code)]

use std::path::PathBuf;

/// The example `name` built beside this test binary (`target/<profile>/examples/`), if it is
/// there: `cargo test` for the package builds the examples, `cargo test --test X` alone does
/// not, and the callers then skip with a note.
pub fn example_binary(name: &str) -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    let path = exe
        .parent()?
        .parent()?
        .join("examples")
        .join(format!("{name}{}", std::env::consts::EXE_SUFFIX));
    path.is_file().then_some(path)
}
