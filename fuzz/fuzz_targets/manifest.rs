//! Any text through the manifest parser and what `Prosthesis::load` derives from a manifest
//! before reading meshes (frame rotation, segment properties): must never panic; a parsed
//! manifest must serialise and parse back to the same text.
#![no_main]

use std::path::Path;

use kneesim_prosthesis::{Anthropometry, Manifest};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let origin = Path::new("fuzz.toml");
    let Ok(m) = Manifest::from_toml(text, origin) else {
        return;
    };
    let _ = m.frame.rotation();
    let _ = Anthropometry::from_overrides(&m.segments, origin);
    let once = toml::to_string_pretty(&m).expect("a parsed manifest serialises");
    let back = Manifest::from_toml(&once, origin).expect("a serialised manifest parses");
    let twice = toml::to_string_pretty(&back).expect("serialises again");
    assert_eq!(once, twice, "manifest TOML round trip is not stable");
});
