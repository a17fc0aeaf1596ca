//! Any bytes as a bare prosthesis STL through the whole of `Prosthesis::load`: reading,
//! repair, shell classification, unit and plausibility checks, landmark detection (circle
//! fits, dwell points, …) and the contact-surface crop. Must never panic.
#![no_main]

use std::io::Write;

use kneesim_prosthesis::{ContactSurfaces, CropSettings, Prosthesis};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(dir) = tempfile::tempdir() else { return };
    let path = dir.path().join("fuzz.stl");
    let Ok(mut f) = std::fs::File::create(&path) else { return };
    if f.write_all(data).is_err() {
        return;
    }
    drop(f);
    if let Ok(p) = Prosthesis::load(&path) {
        let _ = ContactSurfaces::new(&p, &CropSettings::default());
    }
});
