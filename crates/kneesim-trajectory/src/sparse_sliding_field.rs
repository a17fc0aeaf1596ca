//! The file form of a [`SlidingField`]: only the nodes ever loaded, checked on reading.

use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};

use crate::{DIRECTION_BINS, MAX_SLIDING_NODES, NodeSums, SlidingField};

/// A loaded node as written: its index, surface height and sums.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct LoadedNode {
    node: usize,
    /// `None` for a node off the surface (a rim node an edge element shared its load with).
    height_m: Option<f64>,
    pressure_sliding_pa_m: f64,
    contact_sliding_m: f64,
    contact_time_s: f64,
    friction_work_j_m2: f64,
    direction_pa_m: Vec<f64>,
}

impl LoadedNode {
    fn sums(&self) -> Option<NodeSums> {
        Some(NodeSums {
            pressure_sliding_pa_m: self.pressure_sliding_pa_m,
            contact_sliding_m: self.contact_sliding_m,
            contact_time_s: self.contact_time_s,
            friction_work_j_m2: self.friction_work_j_m2,
            direction_pa_m: self.direction_pa_m.clone().try_into().ok()?,
        })
    }
}

/// The file form of a [`SlidingField`]: only the nodes ever loaded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct SparseSlidingField {
    surface: String,
    grid_in_body: Isometry3<f64>,
    spacing_m: f64,
    nodes: [usize; 2],
    duration_s: f64,
    loaded: Vec<LoadedNode>,
}

impl From<SlidingField> for SparseSlidingField {
    fn from(f: SlidingField) -> Self {
        let loaded = f
            .loaded_nodes()
            .map(|k| {
                let s = &f.sums[k];
                LoadedNode {
                    node: k,
                    height_m: Some(f.heights_m[k]).filter(|h| h.is_finite()),
                    pressure_sliding_pa_m: s.pressure_sliding_pa_m,
                    contact_sliding_m: s.contact_sliding_m,
                    contact_time_s: s.contact_time_s,
                    friction_work_j_m2: s.friction_work_j_m2,
                    direction_pa_m: s.direction_pa_m.to_vec(),
                }
            })
            .collect();
        Self {
            surface: f.surface,
            grid_in_body: f.grid_in_body,
            spacing_m: f.spacing_m,
            nodes: f.nodes,
            duration_s: f.duration_s,
            loaded,
        }
    }
}

impl TryFrom<SparseSlidingField> for SlidingField {
    type Error = String;

    fn try_from(f: SparseSlidingField) -> Result<Self, String> {
        let count = f.nodes[0]
            .checked_mul(f.nodes[1])
            .filter(|&n| n <= MAX_SLIDING_NODES);
        let Some(count) = count else {
            return Err(format!(
                "sliding field of the {} surface: {} × {} nodes, more than {MAX_SLIDING_NODES}",
                f.surface, f.nodes[0], f.nodes[1]
            ));
        };
        if !(f.spacing_m > 0.0 && f.spacing_m.is_finite() && f.duration_s >= 0.0) {
            return Err(format!(
                "sliding field of the {} surface: spacing_m must be positive and duration_s ≥ 0",
                f.surface
            ));
        }
        let mut field = SlidingField::new(
            &f.surface,
            f.grid_in_body,
            f.spacing_m,
            f.nodes,
            vec![f64::NAN; count],
        );
        field.duration_s = f.duration_s;
        for n in f.loaded {
            let Some(sums) = n.sums() else {
                return Err(format!(
                    "sliding field of the {} surface: node {} needs {DIRECTION_BINS} direction sums",
                    f.surface, n.node
                ));
            };
            let finite = [
                sums.pressure_sliding_pa_m,
                sums.contact_sliding_m,
                sums.contact_time_s,
                sums.friction_work_j_m2,
            ]
            .iter()
            .chain(sums.direction_pa_m.iter())
            .all(|x| x.is_finite() && *x >= 0.0);
            if n.node >= count || !finite {
                return Err(format!(
                    "sliding field of the {} surface: node {} is outside the grid or has a negative or non-finite sum",
                    f.surface, n.node
                ));
            }
            field.heights_m[n.node] = n.height_m.filter(|h| h.is_finite()).unwrap_or(f64::NAN);
            field.sums[n.node] = sums;
        }
        Ok(field)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SlidingDeposit;
    use crate::sliding_field::tests::flat;
    use nalgebra::Vector3;

    #[test]
    fn the_file_form_keeps_only_loaded_nodes_and_reads_back_equal() {
        let mut f = flat(50);
        // A loaded node off the surface (a rim node sharing an edge element's load).
        f.heights_m[20 * 50 + 10] = f64::NAN;
        for i in 0..10 {
            f.deposit(&SlidingDeposit {
                grid_uv: [10e-3 + i as f64 * 1e-4, 20e-3],
                area_m2: 0.1e-6,
                pressure_pa: 1e7,
                sliding_m_s: Vector3::new(0.01, 0.0, 0.0),
                friction_coefficient: 0.0,
                dt_s: 1e-3,
            });
        }
        f.advance(0.5);
        let json = serde_json::to_string(&f).unwrap();
        assert!(json.len() < 10_000, "sparse: {} bytes", json.len());
        let back: SlidingField = serde_json::from_str(&json).unwrap();
        let again: SlidingField =
            serde_json::from_str(&serde_json::to_string(&back).unwrap()).unwrap();
        assert_eq!(again, back, "a NaN height compares equal to itself");
        assert!(back.heights_m[20 * 50 + 10].is_nan());
        assert_eq!(back.sums(), f.sums());
        assert_eq!(back.duration_s, 0.5);
        for k in f.loaded_nodes().filter(|&k| k != 20 * 50 + 10) {
            assert_eq!(back.heights_m[k], 0.0);
        }
    }

    #[test]
    fn a_hostile_field_is_refused() {
        let f = flat(3);
        let mut v = serde_json::to_value(&f).unwrap();
        v["nodes"] = serde_json::json!([1usize << 40, 1usize << 40]);
        let e = serde_json::from_value::<SlidingField>(v)
            .unwrap_err()
            .to_string();
        assert!(e.contains("more than"), "{e}");
        let mut g = flat(3);
        g.deposit(&SlidingDeposit {
            grid_uv: [0.5e-3, 0.5e-3],
            area_m2: 1e-7,
            pressure_pa: 1.0,
            sliding_m_s: Vector3::x(),
            friction_coefficient: 0.0,
            dt_s: 1.0,
        });
        let mut v = serde_json::to_value(&g).unwrap();
        v["loaded"][0]["node"] = serde_json::json!(99);
        let e = serde_json::from_value::<SlidingField>(v)
            .unwrap_err()
            .to_string();
        assert!(e.contains("outside the grid"), "{e}");
    }
}
