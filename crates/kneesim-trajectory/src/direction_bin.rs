//! The sliding-direction bins of the wear record: directions modulo π in [`DIRECTION_BINS`]
//! bins of 5°.

/// Sliding-direction bins of [`NodeSums::direction_pa_m`](crate::NodeSums::direction_pa_m): directions are taken modulo π (a
/// reciprocating line is one direction), bin `b` centred on `b·π/36` (5° bins; 0° and 90° are
/// bin centres).
pub const DIRECTION_BINS: usize = 36;

/// The bin of a sliding direction at `angle` (rad from the grid's u axis): modulo π, nearest
/// bin centre `b·π/DIRECTION_BINS`.
pub fn direction_bin(angle: f64) -> usize {
    let width = std::f64::consts::PI / DIRECTION_BINS as f64;
    let b = (angle / width).round() as i64;
    b.rem_euclid(DIRECTION_BINS as i64) as usize
}

/// Cells of [`DirectionBins`]' table over the pseudo-angle `[0, 2)`: 64 per unit, so that no
/// cell holds two bin edges (the edges are at least `0.5·π/36 ≈ 0.044` apart in pseudo-angle,
/// where it grows slowest, at 45° and 135°).
const CELLS: usize = 128;

/// The pseudo-angle of a direction `(x, y)` in the upper half-plane (`y ≥ 0`): `y/(x + y)`
/// for `x ≥ 0`, `1 + (−x)/(y − x)` otherwise — in `[0, 2)`, growing with the angle from the u
/// axis (0 at 0°, 1 at 90°), without a trigonometric call. NaN for the zero vector.
#[inline]
fn pseudo_angle(x: f64, y: f64) -> f64 {
    if x >= 0.0 {
        y / (x + y)
    } else {
        1.0 - x / (y - x)
    }
}

/// The bin finder of the deposit's hot path: for each of [`CELLS`] cells of the pseudo-angle,
/// the bin at the cell's start and the pseudo-angle of the one bin edge inside it (+∞ if
/// none), so that a direction's bin is one division, one table read and one comparison.
#[derive(Debug, Clone)]
pub(crate) struct DirectionBins {
    first: [u8; CELLS],
    edge: [f64; CELLS],
}

impl DirectionBins {
    /// The table of the edges `(b + ½)·π/36`, `b = 0 … 35`.
    pub(crate) fn new() -> Self {
        let edges: [f64; DIRECTION_BINS] = std::array::from_fn(|b| {
            let a = (b as f64 + 0.5) * std::f64::consts::PI / DIRECTION_BINS as f64;
            pseudo_angle(a.cos(), a.sin())
        });
        let mut first = [0u8; CELLS];
        let mut edge = [f64::INFINITY; CELLS];
        for c in 0..CELLS {
            let (lo, hi) = (c as f64 / 64.0, (c + 1) as f64 / 64.0);
            first[c] = edges.iter().filter(|&&e| e < lo).count() as u8;
            if let Some(&e) = edges.iter().find(|&&e| e >= lo && e < hi) {
                edge[c] = e;
            }
        }
        Self { first, edge }
    }

    /// [`direction_bin`] of the direction `(x, y)` (any length; the zero vector is bin 0):
    /// turned into the upper half-plane (modulo π), the edges below its pseudo-angle counted.
    #[inline]
    pub(crate) fn bin_of(&self, x: f64, y: f64) -> usize {
        let (x, y) = if y < 0.0 || (y == 0.0 && x < 0.0) {
            (-x, -y)
        } else {
            (x, y)
        };
        let p = pseudo_angle(x, y);
        // NaN (the zero vector) casts to cell 0.
        let c = ((p * 64.0) as usize).min(CELLS - 1);
        let below = self.first[c] as usize + usize::from(p > self.edge[c]);
        below % DIRECTION_BINS
    }
}

static BINS: std::sync::LazyLock<DirectionBins> = std::sync::LazyLock::new(DirectionBins::new);

/// [`direction_bin`] of the direction `(x, y)` without a trigonometric call: the direction
/// turned into the upper half-plane (modulo π), then the bin edges below its pseudo-angle
/// counted from a table ([`SlidingField`](crate::SlidingField) holds its own copy for the
/// deposit's hot path).
#[inline]
pub fn direction_bin_of(x: f64, y: f64) -> usize {
    BINS.bin_of(x, y)
}

/// The angle of bin `b`'s centre (rad, in `[0, π)`).
pub fn direction_bin_angle(b: usize) -> f64 {
    b as f64 * std::f64::consts::PI / DIRECTION_BINS as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tabled_bin_is_the_rounded_angle_s() {
        for i in 0..100_000 {
            let a = -7.0 + 14.0 * i as f64 / 100_000.0;
            let (x, y) = (a.cos() * 0.03, a.sin() * 0.03);
            let exact = direction_bin(y.atan2(x));
            let tabled = direction_bin_of(x, y);
            // Equal, but within rounding of a bin edge either neighbour will do.
            let width = std::f64::consts::PI / DIRECTION_BINS as f64;
            let off_edge = ((a / width).rem_euclid(1.0) - 0.5).abs() > 1e-9;
            assert!(exact == tabled || !off_edge, "{a}: {exact} vs {tabled}");
        }
        assert_eq!(direction_bin_of(1.0, 0.0), 0);
        assert_eq!(direction_bin_of(-1.0, 0.0), 0);
        assert_eq!(direction_bin_of(0.0, -2.0), 18);
        assert_eq!(direction_bin_of(0.0, 0.0), 0);
        assert_eq!(direction_bin_of(-1e-300, 1e-300), 27);
    }

    #[test]
    fn no_table_cell_holds_two_edges() {
        // Edges b and b + 1 fall in different cells of the pseudo-angle.
        let p: Vec<f64> = (0..DIRECTION_BINS)
            .map(|b| {
                let a = (b as f64 + 0.5) * std::f64::consts::PI / DIRECTION_BINS as f64;
                pseudo_angle(a.cos(), a.sin())
            })
            .collect();
        for w in p.windows(2) {
            assert!((w[1] * 64.0).floor() > (w[0] * 64.0).floor(), "{w:?}");
        }
    }

    #[test]
    fn directions_are_taken_modulo_pi() {
        assert_eq!(direction_bin(0.0), 0);
        assert_eq!(direction_bin(std::f64::consts::PI), 0);
        assert_eq!(direction_bin(-std::f64::consts::FRAC_PI_2), 18);
        assert_eq!(direction_bin(5f64.to_radians() * 0.49), 0);
        assert_eq!(direction_bin(5f64.to_radians() * 0.51), 1);
        assert_eq!(direction_bin(-5f64.to_radians()), 35);
    }
}
