//! Any bytes through the STL reader, the repair, the shell splitter and the shell classifier
//! of `Prosthesis::load`: must never panic; whatever parses must repair to a valid mesh.
#![no_main]

use std::path::Path;

use kneesim_mesh::{RepairSettings, parse_stl, repair, split_shells};
use kneesim_prosthesis::classify_shells;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(doc) = parse_stl(data, "fuzz.stl") else {
        return;
    };
    assert!(doc.triangle_count() > 0, "a parsed STL has triangles");
    let merged = doc.merged_mesh();
    let (m, r) = repair(&merged, &RepairSettings::default());
    assert_eq!(r.output_triangles, m.triangle_count());
    assert!(m.first_invalid_triangle().is_none());
    let mut shells = split_shells(&m);
    assert_eq!(
        shells.iter().map(|s| s.triangle_count()).sum::<usize>(),
        m.triangle_count()
    );
    for s in &mut shells {
        s.scale(1e-3);
    }
    let _ = classify_shells(shells, Path::new("fuzz.stl"));
});
