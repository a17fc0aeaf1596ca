//! Deterministic fuzzing: random and mutated bytes must never make `parse_stl` (or what is
//! done with its result) panic, and allocation must stay bounded by the input.

mod common;

use std::panic::{AssertUnwindSafe, catch_unwind};

use common::{XorShift, cube, torus};
use kneesim_mesh::{
    RepairSettings, parse_stl, repair, split_shells, write_stl_ascii, write_stl_binary,
};

const TOKENS: &[&str] = &[
    "solid", "endsolid", "facet", "normal", "outer", "loop", "vertex", "endloop", "endfacet",
    "SOLID", "0", "1", "-1", "1e30", "1e-30", "nan", "inf", "-inf", "1e999", "0.5", "x", "\u{e9}",
    "\n", "\r\n", "\t", " ", "\0", "\u{feff}", "1,5", "+2", ".5", "5.",
];

/// Runs everything downstream code would on `bytes`; panics propagate. True if it parsed.
fn exercise(bytes: &[u8]) -> bool {
    let Ok(doc) = parse_stl(bytes, "fuzz.stl") else {
        return false;
    };
    assert!(doc.triangle_count() > 0);
    for s in &doc.solids {
        for tol in [0.0, 1e-9, 0.25] {
            let (m, r) = repair(
                &s.mesh,
                &RepairSettings {
                    weld_tolerance: tol,
                    orient: true,
                },
            );
            assert_eq!(r.output_triangles, m.triangle_count());
            assert!(m.first_invalid_triangle().is_none());
            let _ = m.is_closed();
            let _ = r.to_string();
        }
        let shells = split_shells(&s.mesh);
        assert!(
            shells.iter().map(|m| m.triangle_count()).sum::<usize>() <= s.mesh.triangle_count()
        );
        // Whatever the writers accept, the reader reads back.
        let n = s.mesh.triangle_count();
        let mut out = Vec::new();
        if write_stl_binary(&mut out, &s.mesh, &doc.header).is_ok() && n > 0 {
            let back = parse_stl(&out, "back.stl").expect("binary round trip");
            assert_eq!(back.triangle_count(), n);
        }
        let name = s.name.as_deref().unwrap_or("");
        out.clear();
        if write_stl_ascii(&mut out, &[(name, &s.mesh)]).is_ok() && n > 0 {
            let back = parse_stl(&out, "back.stl").expect("ASCII round trip");
            assert_eq!(back.triangle_count(), n);
            assert_eq!(back.solids[0].mesh.vertices, s.mesh.vertices);
        }
    }
    true
}

/// [`exercise`], turning a panic into a message with the offending input.
fn check(bytes: &[u8], what: &str, iteration: usize) -> bool {
    catch_unwind(AssertUnwindSafe(|| exercise(bytes))).unwrap_or_else(|_| {
        let hex: String = bytes.iter().take(400).map(|b| format!("{b:02x}")).collect();
        panic!(
            "{what} #{iteration} panicked; input ({} bytes) starts {hex}",
            bytes.len()
        )
    })
}

fn seeds() -> Vec<Vec<u8>> {
    let mut bin = Vec::new();
    write_stl_binary(&mut bin, &cube(), "solid binary with solid header").unwrap();
    let mut bin2 = Vec::new();
    write_stl_binary(&mut bin2, &torus(6, 4, 3.0, 1.0), "").unwrap();
    let mut asc = Vec::new();
    write_stl_ascii(&mut asc, &[("a", &cube()), ("", &torus(5, 3, 3.0, 1.0))]).unwrap();
    vec![bin, bin2, asc]
}

fn mutate(rng: &mut XorShift, base: &[u8]) -> Vec<u8> {
    let mut b = base.to_vec();
    for _ in 0..1 + rng.below(6) {
        let len = b.len().max(1);
        match rng.below(8) {
            0 => {
                let i = rng.below(len);
                if let Some(x) = b.get_mut(i) {
                    *x = rng.next_u64() as u8;
                }
            }
            1 => b.truncate(rng.below(len + 1)),
            2 => {
                let i = rng.below(len);
                let n = rng.below(64);
                let junk: Vec<u8> = (0..n).map(|_| rng.next_u64() as u8).collect();
                let at = i.min(b.len());
                b.splice(at..at, junk);
            }
            3 => {
                let i = rng.below(len).min(b.len());
                let j = (i + rng.below(200)).min(b.len());
                b.drain(i..j);
            }
            4 if b.len() >= 84 => {
                // Rewrite the binary triangle count.
                let n = match rng.below(3) {
                    0 => rng.next_u64() as u32,
                    1 => u32::MAX,
                    _ => (b.len().saturating_sub(84) / 50) as u32 + rng.below(3) as u32,
                };
                b[80..84].copy_from_slice(&n.to_le_bytes());
            }
            5 => {
                // Insert an STL-ish token.
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                let at = rng.below(len).min(b.len());
                b.splice(at..at, t.iter().copied().chain([b' ']));
            }
            6 => {
                // Duplicate a chunk.
                let i = rng.below(len).min(b.len());
                let j = (i + rng.below(300)).min(b.len());
                let chunk = b[i..j].to_vec();
                b.extend_from_slice(&chunk);
            }
            _ => {
                // Write a special float somewhere.
                let specials = [f32::NAN, f32::INFINITY, f32::MAX, 1e-45, -0.0, 1e38];
                let f = specials[rng.below(specials.len())].to_le_bytes();
                let i = rng.below(len);
                if i + 4 <= b.len() {
                    b[i..i + 4].copy_from_slice(&f);
                }
            }
        }
    }
    b
}

#[test]
fn mutated_stl_files_never_panic() {
    let seeds = seeds();
    let mut rng = XorShift(0x2545_f491_4f6c_dd1d);
    let mut parsed = 0;
    for iteration in 0..3000 {
        let base = &seeds[iteration % seeds.len()];
        let bytes = mutate(&mut rng, base);
        parsed += usize::from(check(&bytes, "mutated", iteration));
    }
    eprintln!("mutated: {parsed}/3000 parsed");
    assert!(parsed > 300, "mutations should leave many files readable");
}

#[test]
fn random_bytes_never_panic() {
    let mut rng = XorShift(0xdead_beef_cafe_f00d);
    let mut parsed = 0;
    for iteration in 0..2000 {
        let len = rng.below(600);
        let mut bytes: Vec<u8> = (0..len).map(|_| rng.next_u64() as u8).collect();
        match iteration % 3 {
            // Some look like they start ASCII…
            0 => drop(bytes.splice(0..0, b"solid ".iter().copied())),
            // …some are binary with a matching count (random floats, often NaN-free).
            1 if bytes.len() >= 84 => {
                let n = (bytes.len() - 84) / 50;
                bytes.truncate(84 + 50 * n);
                bytes[80..84].copy_from_slice(&(n as u32).to_le_bytes());
            }
            _ => {}
        }
        parsed += usize::from(check(&bytes, "random", iteration));
    }
    eprintln!("random: {parsed}/2000 parsed");
    assert!(parsed > 20, "some random binary files should be readable");
}

#[test]
fn random_token_streams_never_panic() {
    let mut rng = XorShift(0x1234_5678_9abc_def1);
    let mut parsed = 0;
    for iteration in 0..3000 {
        // Mostly grammatical files on a coarse grid (so welding, duplicates, degenerates and
        // non-manifold edges all occur), with occasional noise tokens and omissions.
        let noisy = iteration % 4 == 0;
        let mut parts: Vec<String> = Vec::new();
        for _ in 0..1 + rng.below(3) {
            parts.push(format!("solid s{}\n", rng.below(5)));
            for _ in 0..rng.below(40) {
                parts.push("facet normal 0 0 1\nouter loop\n".into());
                let k = if noisy && rng.below(10) == 0 {
                    rng.below(6)
                } else {
                    3
                };
                for _ in 0..k {
                    let v = [0, 1, 2].map(|_| rng.below(3) as f64 * 0.5);
                    parts.push(format!("vertex {} {} {}\n", v[0], v[1], v[2]));
                }
                parts.push("endloop\nendfacet\n".into());
            }
            parts.push("endsolid\n".into());
        }
        if noisy {
            for _ in 0..1 + rng.below(3) {
                let at = rng.below(parts.len() + 1);
                if rng.below(2) == 0 {
                    parts.insert(at, format!("{} ", TOKENS[rng.below(TOKENS.len())]));
                } else if at < parts.len() {
                    parts.remove(at);
                }
            }
        }
        let s = parts.concat();
        parsed += usize::from(check(s.as_bytes(), "tokens", iteration));
    }
    eprintln!("tokens: {parsed}/3000 parsed");
    assert!(
        parsed > 1000,
        "the generator should mostly produce valid files"
    );
}
