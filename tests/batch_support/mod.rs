//! Helpers shared by the batch tests: coarse stand-ins in a temporary directory, a short
//! study, and the files of a batch output tree.

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use kneesim::batch::Study;
use kneesim::design::{ProsthesisDesign, Resolution};

/// Writes coarse (4 mm) versions of `designs` into `dir`; returns their STL paths.
pub fn coarse(dir: &Path, designs: &[ProsthesisDesign]) -> Vec<PathBuf> {
    designs
        .iter()
        .map(|d| {
            let g = d.generate(Resolution::Coarse).unwrap();
            g.write(dir).unwrap();
            dir.join(format!("{}.stl", g.name))
        })
        .collect()
}

/// A study of short squats: the default controlled descent stopped at `final_deg`.
pub fn short_study(prostheses: Vec<PathBuf>, final_deg: f64) -> Study {
    let squat: toml::Table =
        toml::from_str(&format!("drive = {{ final_flexion_deg = {final_deg:.1} }}")).unwrap();
    // 1° unsmoothed bins: a 10° descent then has enough bins for the cubic fits, whatever
    // the post-processor's defaults.
    let mut study = Study {
        name: "short".into(),
        prostheses,
        squat,
        analysis: kneesim::slideroll::SlideRollSettings::unsmoothed(),
        ..Study::default()
    };
    study.average.min_flexion_deg = final_deg - 5.0;
    study
}

/// Every file under `dir` (relative path → bytes) but the runs' `timing.json`, the only
/// output that holds wall-clock times (`summary.json` has none).
pub fn tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            if p.file_name().is_some_and(|n| n == "timing.json") {
                continue;
            }
            let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
            out.insert(rel, std::fs::read(&p).unwrap());
        }
    }
    out
}

/// Asserts two output trees hold the same files with the same bytes.
pub fn assert_same_tree(a: &Path, b: &Path) {
    let (ta, tb) = (tree(a), tree(b));
    let names_a: Vec<_> = ta.keys().collect();
    let names_b: Vec<_> = tb.keys().collect();
    assert_eq!(names_a, names_b, "different files");
    for (k, v) in &ta {
        assert!(v == &tb[k], "{k} differs");
    }
}

/// Copies every file under `from` into `to` (same relative paths), creating directories.
pub fn copy_tree(from: &Path, to: &Path) {
    for (rel, bytes) in raw_tree(from) {
        let dst = to.join(rel);
        std::fs::create_dir_all(dst.parent().unwrap()).unwrap();
        std::fs::write(dst, bytes).unwrap();
    }
}

fn raw_tree(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_path_buf();
                out.push((rel, std::fs::read(&p).unwrap()));
            }
        }
    }
    out
}
