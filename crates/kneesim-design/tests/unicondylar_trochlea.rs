//! The unicondylar stand-in's trochlear shell carries the patella past the condyle shells'
//! inner edges: in the distal sector the groove's edges stand at least as far from the knee
//! centre as the condyle shells' inner edges, so a patellar dome wider than the shell never
//! rests on those sharp edges (it did with a 20 mm trochlea, and jammed at 101° under
//! compliant contact).

use kneesim_design::ProsthesisDesign;
use kneesim_mesh::SurfaceMesh;

/// Largest sagittal distance from the femoral origin (the knee centre) of the vertices with
/// `|x|` in `x_band` whose direction lies `sector` (rad from distal −y towards posterior).
fn outer_radius(mesh: &SurfaceMesh, x_band: [f64; 2], sector: [f64; 2]) -> Option<f64> {
    mesh.vertices
        .iter()
        .filter(|v| (x_band[0]..=x_band[1]).contains(&v.x.abs()))
        .filter(|v| (sector[0]..=sector[1]).contains(&(-v.z).atan2(-v.y)))
        .map(|v| v.y.hypot(v.z))
        .fold(None, |m: Option<f64>, r| Some(m.map_or(r, |m| m.max(r))))
}

#[test]
fn the_trochlea_stands_proud_of_the_condyle_edges_in_the_distal_sector() {
    let design = ProsthesisDesign::spherical_unicondylar();
    let meshes = design.femur.meshes(0.5e-3).unwrap();
    let (condyles, trochlea) = (&meshes[..2], &meshes[2]);
    let inner_x = design.femur.shells[0].x_range[0]
        .abs()
        .min(design.femur.shells[0].x_range[1].abs());
    let edge_x = design.femur.shells[2].x_range[1];
    assert!(edge_x < inner_x, "the shells overlap: {edge_x} ≥ {inner_x}");
    for k in 0..6 {
        let a = (k as f64 * 5.0).to_radians();
        let sector = [a, a + 5f64.to_radians()];
        let condyle_edge = condyles
            .iter()
            .filter_map(|m| outer_radius(m, [inner_x, inner_x + 0.5e-3], sector))
            .fold(0.0, f64::max);
        let groove_edge = outer_radius(trochlea, [edge_x - 0.5e-3, edge_x], sector)
            .expect("the trochlea covers the distal sector");
        println!(
            "{:.0}–{:.0}°: condyle inner edge {:.2} mm, trochlear edge {:.2} mm",
            sector[0].to_degrees(),
            sector[1].to_degrees(),
            condyle_edge * 1e3,
            groove_edge * 1e3
        );
        assert!(
            groove_edge >= condyle_edge,
            "at {:.0}° the condyle edge ({:.2} mm) stands proud of the trochlea ({:.2} mm)",
            a.to_degrees(),
            condyle_edge * 1e3,
            groove_edge * 1e3
        );
    }
}
