//! [`VertexWelder`]: merges coincident vertices, exactly (bit-identical) or within a distance
//! tolerance using a uniform hash grid.

use nalgebra::Point3;

use crate::fast_hash::{FastHashMap, fast_map_with_capacity};

/// Sentinel for "no entry" in the grid's per-cell chains.
const NONE: u32 = u32::MAX;

/// Incrementally welds vertices: every [`VertexWelder::insert`] returns the index of the
/// representative the point was merged into, allocating a new one if none is close enough.
///
/// With tolerance `<= 0` (or non-finite) points are merged only when their coordinates are
/// bit-identical (`-0.0` and `0.0` are treated as equal). With tolerance `t > 0` a point is
/// merged into the first earlier representative within Euclidean distance `t` (greedy, in
/// insertion order, so the result is deterministic).
#[derive(Debug)]
pub(crate) struct VertexWelder {
    mode: Mode,
    /// Representative positions, in creation order.
    points: Vec<Point3<f64>>,
}

#[derive(Debug)]
enum Mode {
    Exact(FastHashMap<(u64, u64, u64), u32>),
    Grid {
        tolerance: f64,
        cell: f64,
        /// Head of each cell's chain of representatives.
        heads: FastHashMap<(i64, i64, i64), u32>,
        /// Next representative in the same cell (indexed like `points`).
        next: Vec<u32>,
    },
}

/// Bit pattern used as the exact-weld key (`-0.0` folded into `0.0`).
fn key_bits(x: f64) -> u64 {
    if x == 0.0 { 0 } else { x.to_bits() }
}

impl VertexWelder {
    /// A welder with the given absolute tolerance (file units) and expected vertex count
    /// (a capacity hint only).
    pub(crate) fn new(tolerance: f64, capacity_hint: usize) -> Self {
        let mode = if tolerance > 0.0 && tolerance.is_finite() {
            Mode::Grid {
                tolerance,
                // Cells a few tolerances wide: the query cube [p - t, p + t] then usually
                // touches only one or two cells per axis.
                cell: tolerance * 4.0,
                heads: fast_map_with_capacity(capacity_hint),
                next: Vec::with_capacity(capacity_hint),
            }
        } else {
            Mode::Exact(fast_map_with_capacity(capacity_hint))
        };
        Self {
            mode,
            points: Vec::with_capacity(capacity_hint),
        }
    }

    /// Index of the representative of `p`; `None` if a new representative would not fit a
    /// `u32` index. `p` must be finite in grid mode (callers filter non-finite points).
    pub(crate) fn insert(&mut self, p: Point3<f64>) -> Option<u32> {
        match &mut self.mode {
            Mode::Exact(map) => {
                let key = (key_bits(p.x), key_bits(p.y), key_bits(p.z));
                if let Some(&i) = map.get(&key) {
                    return Some(i);
                }
                let i = u32::try_from(self.points.len())
                    .ok()
                    .filter(|&i| i != NONE)?;
                map.insert(key, i);
                self.points.push(p);
                Some(i)
            }
            Mode::Grid {
                tolerance,
                cell,
                heads,
                next,
            } => {
                let t = *tolerance;
                let c = *cell;
                let lo = [p.x - t, p.y - t, p.z - t].map(|v| (v / c).floor() as i64);
                let hi = [p.x + t, p.y + t, p.z + t].map(|v| (v / c).floor() as i64);
                let t2 = t * t;
                // Saturating casts keep the loops short even for absurd coordinates.
                for ix in lo[0]..=hi[0] {
                    for iy in lo[1]..=hi[1] {
                        for iz in lo[2]..=hi[2] {
                            let mut j = heads.get(&(ix, iy, iz)).copied().unwrap_or(NONE);
                            while j != NONE {
                                let q = self.points[j as usize];
                                if (q - p).norm_squared() <= t2 {
                                    return Some(j);
                                }
                                j = next[j as usize];
                            }
                        }
                    }
                }
                let i = u32::try_from(self.points.len())
                    .ok()
                    .filter(|&i| i != NONE)?;
                let home = [p.x, p.y, p.z].map(|v| (v / c).floor() as i64);
                let home = (home[0], home[1], home[2]);
                let prev = heads.insert(home, i).unwrap_or(NONE);
                next.push(prev);
                self.points.push(p);
                Some(i)
            }
        }
    }

    /// Number of representatives so far.
    pub(crate) fn len(&self) -> usize {
        self.points.len()
    }

    /// The representative positions, in creation order.
    pub(crate) fn into_points(self) -> Vec<Point3<f64>> {
        self.points
    }
}
