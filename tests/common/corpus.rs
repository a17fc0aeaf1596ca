//! The malformed-input corpus of `tests/corpus/`: every file is made here, by code, so the
//! committed files can be regenerated (`KNEESIM_WRITE_CORPUS=1 cargo test --test bad_inputs`)
//! and checked to be current. See `tests/corpus/SOURCE.md` for what each case is and why it is
//! an error.
//!
//! The knee-shaped error cases use three boxes placed where a femur, tibia and patella are
//! (mm, project frame: x medio-lateral, y superior, z anterior): small files that pass the
//! checks before the one each case breaks. Cases that need a loadable prosthesis (squat
//! settings) refer to the shipped default asset.

use kneesim::mesh::{SurfaceMesh, write_stl_ascii, write_stl_binary};
use nalgebra::Point3;

/// An axis-aligned box (mm) with outward winding.
pub fn cuboid(min: [f64; 3], max: [f64; 3]) -> SurfaceMesh {
    let v = |i: usize| {
        Point3::new(
            if i & 1 == 0 { min[0] } else { max[0] },
            if i & 2 == 0 { min[1] } else { max[1] },
            if i & 4 == 0 { min[2] } else { max[2] },
        )
    };
    let vertices = (0..8).map(v).collect();
    // Two triangles per face, counter-clockwise seen from outside.
    let quads: [[u32; 4]; 6] = [
        [0, 2, 3, 1], // -z
        [4, 5, 7, 6], // +z
        [0, 1, 5, 4], // -y
        [2, 6, 7, 3], // +y
        [0, 4, 6, 2], // -x
        [1, 3, 7, 5], // +x
    ];
    let triangles = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    SurfaceMesh::new(vertices, triangles)
}

/// Femur, tibia and patella stand-in boxes (mm): 70 × 40 × 50 mm femur 5 mm above a
/// 70 × 30 × 50 mm tibia, a 30 × 30 × 10 mm patella 5 mm in front of the femur.
pub fn knee_boxes() -> [SurfaceMesh; 3] {
    [
        cuboid([-35.0, 5.0, -25.0], [35.0, 45.0, 25.0]),
        cuboid([-35.0, -30.0, -25.0], [35.0, 0.0, 25.0]),
        cuboid([-15.0, 10.0, 30.0], [15.0, 40.0, 40.0]),
    ]
}

fn merged(meshes: &[SurfaceMesh]) -> SurfaceMesh {
    let mut all = SurfaceMesh::default();
    for m in meshes {
        all.append(m);
    }
    all
}

/// Binary STL bytes of a mesh.
pub fn binary(mesh: &SurfaceMesh, header: &str) -> Vec<u8> {
    let mut out = Vec::new();
    write_stl_binary(&mut out, mesh, header).expect("finite mesh");
    out
}

/// ASCII STL bytes of named solids.
pub fn ascii(solids: &[(&str, &SurfaceMesh)]) -> Vec<u8> {
    let mut out = Vec::new();
    write_stl_ascii(&mut out, solids).expect("finite mesh");
    out
}

/// Every file of `tests/corpus/` except SOURCE.md: (path relative to the corpus, bytes).
/// Top-level files are the cases; `parts/` holds the inputs they refer to.
pub fn files() -> Vec<(String, Vec<u8>)> {
    let boxes = knee_boxes();
    let knee = merged(&boxes);
    let knee_bin = binary(&knee, "kneesim corpus: three boxes");
    let mut f: Vec<(String, Vec<u8>)> = Vec::new();
    let mut add = |name: &str, bytes: Vec<u8>| f.push((name.to_string(), bytes));

    // Inputs the manifest cases refer to (valid STL; boxes, not a knee).
    add("parts/knee-boxes.stl", knee_bin.clone());
    add("parts/femur-box.stl", binary(&boxes[0], "femur box"));
    add("parts/tibia-box.stl", binary(&boxes[1], "tibia box"));
    add("parts/patella-box.stl", binary(&boxes[2], "patella box"));

    // --- STL bytes ---
    add("empty.stl", Vec::new());
    add("whitespace-only.stl", b"  \n\t\r\n  \n".to_vec());
    let mut short = b"\x00\x01binary STL cut inside its header".to_vec();
    short.resize(60, 0);
    add("truncated-header.stl", short);
    // Cut 20 bytes into the 30th triangle record.
    add(
        "truncated-records.stl",
        knee_bin[..84 + 50 * 29 + 20].to_vec(),
    );
    let mut count = knee_bin.clone();
    count[80..84].copy_from_slice(&1_000_000u32.to_le_bytes());
    add("count-larger-than-file.stl", count);
    let mut zero = knee_bin[..80].to_vec();
    zero.extend_from_slice(&0u32.to_le_bytes());
    add("zero-triangles.stl", zero);
    let mut nan = knee_bin.clone();
    // Triangle 7, vertex 2, y coordinate.
    let at = 84 + 50 * 7 + 12 + 12 + 4;
    nan[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    add("nan-coordinate.stl", nan);
    // The first vertex of an ASCII femur box gets x = 1e999, which overflows to +∞.
    let inf_text = {
        let text = String::from_utf8(ascii(&[("femur", &boxes[0])])).expect("ASCII");
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        if let Some(l) = lines
            .iter_mut()
            .find(|l| l.trim_start().starts_with("vertex"))
        {
            let indent = l[..l.len() - l.trim_start().len()].to_string();
            *l = format!("{indent}vertex 1e999 5 -25");
        }
        lines.join("\n") + "\n"
    };
    add("infinite-coordinate-ascii.stl", inf_text.into_bytes());
    let mut all_zero = vec![0u8; 80];
    all_zero[..18].copy_from_slice(b"all-zero triangles");
    all_zero.extend_from_slice(&36u32.to_le_bytes());
    all_zero.extend(std::iter::repeat_n(0u8, 50 * 36));
    add("all-zero-triangles.stl", all_zero);
    let good_ascii = String::from_utf8(ascii(&[
        ("femur", &boxes[0]),
        ("tibia", &boxes[1]),
        ("patella", &boxes[2]),
    ]))
    .expect("ASCII");
    let garbage = good_ascii.replacen(
        "    endloop\n",
        "    endloop\nEXPORTED BY SCANNER v2.1 -- 3 shells, 36 facets\n",
        3,
    );
    add("ascii-garbage-lines.stl", garbage.into_bytes());
    let cut = good_ascii.find("  facet normal").map_or(0, |i| i + 200);
    add(
        "ascii-truncated.stl",
        good_ascii.as_bytes()[..cut.min(good_ascii.len())].to_vec(),
    );
    add(
        "ascii-no-facets.stl",
        b"solid femur\nendsolid femur\nsolid tibia\nendsolid tibia\n".to_vec(),
    );

    // --- Components in one STL ---
    add("boxes-not-a-knee.stl", knee_bin.clone());
    add("one-shell.stl", binary(&boxes[0], "only the femur"));
    let mut four = knee.clone();
    four.append(&cuboid([100.0, 10.0, 30.0], [130.0, 40.0, 40.0]));
    add(
        "four-shells.stl",
        binary(&four, "a second patella 85 mm lateral"),
    );
    let mut metres = knee.clone();
    metres.scale(1e-3);
    add("metres-declared-as-mm.stl", binary(&metres, "metres"));
    add(
        "not-a-prosthesis.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec(),
    );

    // --- Manifests ---
    let toml = |s: &str| s.as_bytes().to_vec();
    add(
        "mm-declared-as-metres.toml",
        toml("stl = \"parts/knee-boxes.stl\"\nunits = \"m\"\n"),
    );
    add(
        "wrong-frame.toml",
        toml("stl = \"parts/knee-boxes.stl\"\nframe = \"opensim\"\n"),
    );
    add(
        "mirror-frame.toml",
        toml(
            "stl = \"parts/knee-boxes.stl\"\nframe = { rotation = [[-1, 0, 0], [0, 1, 0], [0, 0, 1]] }\n",
        ),
    );
    add(
        "components-swapped.toml",
        toml(
            "[components]\nfemur = \"parts/tibia-box.stl\"\ntibia = \"parts/femur-box.stl\"\npatella = \"parts/patella-box.stl\"\n",
        ),
    );
    add(
        "unknown-key.toml",
        toml("stl = \"parts/knee-boxes.stl\"\nsides = \"left\"\n"),
    );
    add("wrong-type.toml", toml("stl = 3\n"));
    add(
        "unknown-unit.toml",
        toml("stl = \"parts/knee-boxes.stl\"\nunits = \"inch\"\n"),
    );
    add(
        "syntax-error.toml",
        toml("stl = \"parts/knee-boxes.stl\n[segments\n"),
    );
    let mut latin1 = b"name = \"Kn".to_vec();
    latin1.push(0xe9); // é in Latin-1: not UTF-8
    latin1.extend_from_slice(b"e\"\nstl = \"parts/knee-boxes.stl\"\n");
    add("not-utf8.toml", latin1);
    add(
        "missing-file.toml",
        toml("stl = \"parts/no-such-file.stl\"\n"),
    );
    add("directory-path.toml", toml("stl = \"parts\"\n"));
    add(
        "missing-component-key.toml",
        toml("[components]\nfemur = \"parts/femur-box.stl\"\ntibia = \"parts/tibia-box.stl\"\n"),
    );
    add(
        "both-mesh-forms.toml",
        toml(
            "stl = \"parts/knee-boxes.stl\"\n[components]\nfemur = \"parts/femur-box.stl\"\ntibia = \"parts/tibia-box.stl\"\npatella = \"parts/patella-box.stl\"\n",
        ),
    );
    add("no-mesh.toml", toml("name = \"nothing\"\n"));
    add(
        "nan-landmark.toml",
        toml("stl = \"parts/knee-boxes.stl\"\n[landmarks.tibia]\ntuberosity = [0.0, nan, 28.0]\n"),
    );
    add(
        "zero-body-weight.toml",
        toml("stl = \"parts/knee-boxes.stl\"\n[segments]\nbody_weight_n = 0.0\n"),
    );
    // Squat settings: a loadable prosthesis (the shipped default) with one bad setting.
    let shipped = "stl = \"../../assets/multi-radius-primary.stl\"\n";
    let squat = |extra: &str| toml(&format!("{shipped}[squat]\n{extra}"));
    add(
        "negative-stiffness.toml",
        squat("quadriceps_stiffness_n_per_mm = -40.0\n"),
    );
    add(
        "zero-squat-body-weight.toml",
        squat("body_weight_n = 0.0\n"),
    );
    add(
        "flexion-below-0.toml",
        squat("initial_flexion_deg = -10.0\n"),
    );
    add(
        "flexion-above-160.toml",
        squat(
            "[squat.drive]\nmode = \"controlled\"\nflexion_rate_deg_s = 50.0\nfinal_flexion_deg = 170.0\nsettle_s = 0.15\ngain_mm_per_deg = 10.0\nintegral_time_s = 0.2\nderivative_time_s = 0.05\n",
        ),
    );
    add("infinite-duration.toml", squat("max_time_s = inf\n"));
    add("zero-record-interval.toml", squat("record_every = 0\n"));
    add(
        "zero-solver-sweeps.toml",
        squat("[squat.solver]\npgs_iterations = 0\n"),
    );
    add("unknown-squat-key.toml", squat("quad_stiffness = 40.0\n"));

    // --- Round two (issue 16): careless input ---
    // Typos at depth in [squat]: each gets the nearest valid name.
    add("squat-solver-dt.toml", squat("[squat.solver]\ndt = 0.01\n"));
    add(
        "squat-health-typo.toml",
        squat("[squat.health]\nmax_penetration = 1.0\n"),
    );
    add(
        "squat-drive-typo.toml",
        squat("[squat.drive]\nmode = \"controlled\"\nfinal_flexion = 60.0\n"),
    );
    add(
        "squat-drive-mode-typo.toml",
        squat("[squat.drive]\nmode = \"controled\"\n"),
    );
    // A landmark with four coordinates (the fourth used to be dropped without a word).
    add(
        "landmark-four-coordinates.toml",
        toml(
            "stl = \"parts/knee-boxes.stl\"\n[landmarks.tibia]\ntuberosity = [0.0, 5.0, 28.0, 1.0]\n",
        ),
    );
    // Not STL at all, given as one: a manifest, a text file, UTF-16 text.
    add(
        "manifest-as-stl.stl",
        toml("name = \"knee\"\nstl = \"manifest-as-stl.stl\"\n[squat]\nligaments = true\n"),
    );
    add(
        "text-file.stl",
        toml("root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1:daemon:/usr/sbin:/usr/sbin/nologin\n"),
    );
    let mut utf16 = vec![0xff, 0xfe];
    for c in good_ascii
        .chars()
        .take(400)
        .collect::<String>()
        .encode_utf16()
    {
        utf16.extend_from_slice(&c.to_le_bytes());
    }
    add("utf16.stl", utf16);
    // One vertex at x = 1e20 (triangle 5, vertex 0): the bounding box so large that every
    // triangle counts as zero-area.
    let mut stray = knee_bin.clone();
    let at = 84 + 50 * 5 + 12;
    stray[at..at + 4].copy_from_slice(&1e20f32.to_le_bytes());
    add("stray-vertex.stl", stray);
    // A manifest that names itself as its STL.
    add("names-itself.toml", toml("stl = \"names-itself.toml\"\n"));
    f
}
