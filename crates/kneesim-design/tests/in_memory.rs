//! A generated design made a `Prosthesis` in memory is the one its written files load as.

use kneesim_design::{ProsthesisDesign, Resolution};
use kneesim_prosthesis::Prosthesis;

#[test]
fn the_in_memory_prosthesis_is_the_written_one_without_files() {
    let g = ProsthesisDesign::multi_radius_primary()
        .generate(Resolution::Coarse)
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    g.write(dir.path()).unwrap();
    let loaded = Prosthesis::load(&dir.path().join("multi-radius-primary.stl")).unwrap();
    let mut memory = g.prosthesis().unwrap();
    assert!(
        memory.input_files().is_empty(),
        "{:?}",
        memory.input_files()
    );
    assert_eq!(memory.source, std::path::PathBuf::new());
    // Only the file names differ.
    memory.source = loaded.source.clone();
    for (m, l) in [
        (&mut memory.femur, &loaded.femur),
        (&mut memory.tibia, &loaded.tibia),
        (&mut memory.patella, &loaded.patella),
    ] {
        m.source = l.source.clone();
    }
    assert_eq!(format!("{memory:?}"), format!("{loaded:?}"));
    assert_eq!(memory.name, "multi-radius-primary");
}
