//! [`EdgeAdjacency`]: which triangles share which edge, built by sorting half-edges
//! (O(n log n), deterministic).

/// Marker for "no manifold neighbour across this edge".
pub(crate) const NO_NEIGHBOUR: u32 = u32::MAX;

/// Per-triangle flag: one of its edges is used by this triangle only.
pub(crate) const FLAG_BOUNDARY: u8 = 1;
/// Per-triangle flag: one of its edges is used by more than two triangles.
pub(crate) const FLAG_NON_MANIFOLD: u8 = 2;

/// Edge adjacency of a triangle list whose triangles each have three distinct vertices.
///
/// Slot `k` of triangle `t` is the edge from corner `k` to corner `(k + 1) % 3`.
#[derive(Debug, Clone)]
pub(crate) struct EdgeAdjacency {
    /// Neighbour across each slot when exactly two triangles share the edge, else
    /// [`NO_NEIGHBOUR`].
    pub(crate) neighbours: Vec<[u32; 3]>,
    /// Bit `k` set: the neighbour across slot `k` traverses the edge in the same direction
    /// (the two windings disagree).
    pub(crate) same_direction: Vec<u8>,
    /// [`FLAG_BOUNDARY`] / [`FLAG_NON_MANIFOLD`] per triangle.
    pub(crate) flags: Vec<u8>,
    /// Edges used by exactly one triangle.
    pub(crate) boundary_edges: usize,
    /// Edges used by more than two triangles.
    pub(crate) non_manifold_edges: usize,
}

impl EdgeAdjacency {
    /// Builds the adjacency of `triangles` (fewer than `u32::MAX` of them).
    pub(crate) fn build(triangles: &[[u32; 3]]) -> Self {
        let n = triangles.len();
        // (undirected edge key, triangle << 3 | slot << 1 | direction)
        let mut half: Vec<(u64, u64)> = Vec::with_capacity(3 * n);
        for (t, tri) in triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                let (lo, hi, dir) = if a < b { (a, b, 0) } else { (b, a, 1) };
                half.push((
                    (u64::from(lo) << 32) | u64::from(hi),
                    ((t as u64) << 3) | (k as u64) << 1 | dir,
                ));
            }
        }
        half.sort_unstable();

        let mut adj = Self {
            neighbours: vec![[NO_NEIGHBOUR; 3]; n],
            same_direction: vec![0; n],
            flags: vec![0; n],
            boundary_edges: 0,
            non_manifold_edges: 0,
        };
        let unpack = |p: u64| ((p >> 3) as usize, ((p >> 1) & 3) as usize, p & 1);
        for run in half.chunk_by(|x, y| x.0 == y.0) {
            match run {
                [(_, p)] => {
                    adj.boundary_edges += 1;
                    adj.flags[unpack(*p).0] |= FLAG_BOUNDARY;
                }
                [(_, p), (_, q)] => {
                    let (ta, sa, da) = unpack(*p);
                    let (tb, sb, db) = unpack(*q);
                    adj.neighbours[ta][sa] = tb as u32;
                    adj.neighbours[tb][sb] = ta as u32;
                    if da == db {
                        adj.same_direction[ta] |= 1 << sa;
                        adj.same_direction[tb] |= 1 << sb;
                    }
                }
                _ => {
                    adj.non_manifold_edges += 1;
                    for (_, p) in run {
                        adj.flags[unpack(*p).0] |= FLAG_NON_MANIFOLD;
                    }
                }
            }
        }
        adj
    }

    /// True if triangle `t` traverses the edge in slot `k` in the same direction as its
    /// neighbour there.
    pub(crate) fn same(&self, t: usize, k: usize) -> bool {
        self.same_direction[t] & (1 << k) != 0
    }
}
