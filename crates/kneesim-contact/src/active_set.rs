//! [`ActiveSet`]: which elements of the rigid surface an [`ArticularContact`](crate::ArticularContact)
//! evaluates at a step, kept up to date as the bodies move.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

use crate::recheck_schedule::RecheckSchedule;
use crate::{CullStatistics, ElasticFoundationSettings, GridSample, HeightField, SurfaceElements};

/// The candidate set is rebuilt once the relative motion since the last rebuild could have
/// closed this fraction of the search margin.
const RECULL_FRACTION: f64 = 1.0 / 3.0;

/// The candidates are rebuilt at least every [`RECULL_FRACTION`] of this motion (m), however
/// large the search margin: an element off the height field's grid at a rebuild is no
/// candidate and can join only at the next one. With the rebuilds a third of a 0.1 m margin
/// apart, the posterior condyles rotating onto the insert in deep flexion were missed, the
/// femur sank 2.5 mm and the squat stopped at 57–83° (issue 25). The default margin.
const MAX_RECULL_MARGIN_M: f64 = 1e-3;

/// An active element found farther than this many active margins from the surface leaves the
/// active set (hysteresis, so that an element hovering at the margin does not come and go).
const RETIRE_MARGINS: f64 = 2.0;

/// Width of the schedule's buckets, in active margins.
const BUCKET_MARGINS: f64 = 0.25;

/// A scheduled element is tested again once the bodies could have moved it this fraction of
/// its clearance. The clearance is measured to the surface's tangent plane under the element;
/// over a dish of radius `R` curving up towards it the true distance is shorter, by about
/// `c·(1 − n_z²)/(2R·n_z)` of itself (`n_z` the normal's up component): under 8 % for
/// `c ≤ 1 mm`, `R ≥ 10 mm` and a normal within 60° of up, so 0.75 leaves room.
const RECHECK_FRACTION: f64 = 0.75;

/// Two levels of culling of the rigid surface's elements against the compliant height field:
///
/// 1. **Candidates:** the elements within the search margin of the surface (height gap and
///    perpendicular gap) whose normals face it, found by testing the elements of every cluster
///    that could reach the surface ([`HeightField::max_height_over`]); rebuilt when
///    the bodies could have moved a third of the margin relative to each other since (the
///    motion bound of the whole element set's bounding sphere: the shift of its centre plus
///    the turn times its radius).
/// 2. **Active elements:** the candidates within the active margin, evaluated every time. A
///    candidate beyond it is tested again only when the bodies could have moved it three
///    quarters of its clearance (the motion bound of the candidates' bounding sphere, summed
///    step by step: [`RecheckSchedule`]); an active element found more than twice the margin
///    clear leaves. The clearance is that of the element's deepest vertex. An element reaches the surface only after the bodies have moved at least
///    its clearance, so every loaded element is active: the loads are those of all
///    candidates, element for element and in the same order. The exception: the deepest
///    vertex is extrapolated from the tangent plane of the height-field cell under the
///    centroid, so the clearance jumps where that cell's slope jumps (a facet edge of the
///    rasterised mesh), faster than the motion; an element that switches on there can be seen
///    a step late (once in the coarse test squat: a covered fraction of 1.4·10⁻⁵, 4·10⁻⁷ N;
///    `culling_exactness`).
#[derive(Debug, Clone)]
pub(crate) struct ActiveSet {
    search_margin_m: f64,
    active_margin_m: f64,
    min_facing_cos: f64,
    candidates: Vec<u32>,
    /// A sphere holding every candidate (rigid body frame, m).
    candidate_sphere: (Point3<f64>, f64),
    culled_at: Option<Isometry3<f64>>,
    previous: Option<Isometry3<f64>>,
    /// Active elements, ascending.
    active: Vec<u32>,
    schedule: RecheckSchedule,
    due: Vec<u32>,
    entering: Vec<u32>,
    statistics: CullStatistics,
}

/// How much deeper than its centroid an element's deepest vertex can lie (m, perpendicular):
/// `|∇δ|·r` for the element's radius `r` and the gradient of the depth across its plane, the
/// surface slope under the centroid less the element's own (`ne`, its normal in the grid
/// frame), times the surface normal's `up` component `normal_z`. Nil for an element whose plane
/// is vertical in the grid frame.
#[inline]
pub(crate) fn straddle_span(
    s: &GridSample,
    normal_z: f64,
    ne: &Vector3<f64>,
    radius_m: f64,
) -> f64 {
    if !(ne.z < 0.0) {
        return 0.0;
    }
    let inverse = 1.0 / ne.z;
    let gu = s.slope[0] + ne.x * inverse;
    let gv = s.slope[1] + ne.y * inverse;
    (gu * gu + gv * gv).sqrt() * normal_z * radius_m
}

/// Clearance of an element's deepest vertex above the surface along the surface normal (m,
/// positive above), from its centroid's grid coordinates `x`, its normal in the grid frame
/// `ne` and radius, and the sample above the centroid; `None` off the surface.
#[inline]
fn clearance(
    x: &Vector3<f64>,
    ne: &Vector3<f64>,
    radius_m: f64,
    s: Option<GridSample>,
) -> Option<f64> {
    s.map(|s| {
        let normal_z = s.normal().z;
        (x.z - s.height_m) * normal_z - straddle_span(&s, normal_z, ne, radius_m)
    })
}

/// The bounding sphere of some elements: the centre of their bounding box and the largest
/// distance from it (m); a nil sphere at the origin for none.
fn bounding_sphere(elements: &SurfaceElements, indices: &[u32]) -> (Point3<f64>, f64) {
    let mut points = indices
        .iter()
        .map(|&i| elements.elements[i as usize].position.coords);
    let Some(first) = points.next() else {
        return (Point3::origin(), 0.0);
    };
    let (lo, hi) = points.fold((first, first), |(lo, hi), p| (lo.inf(&p), hi.sup(&p)));
    let centre = Point3::from((lo + hi) / 2.0);
    let radius = indices
        .iter()
        .map(|&i| (elements.elements[i as usize].position - centre).norm())
        .fold(0.0, f64::max);
    (centre, radius)
}

/// An upper bound on how far any point within the sphere `(centre, radius)` (rigid body frame)
/// has moved relative to the compliant body between the relative poses `from` and `to` (m).
fn moved_between(
    to: &Isometry3<f64>,
    from: &Isometry3<f64>,
    (centre, radius): (&Point3<f64>, f64),
) -> f64 {
    let shift = (to * centre - from * centre).norm();
    let turn = (to.rotation * from.rotation.inverse()).angle();
    shift + turn * radius
}

impl ActiveSet {
    /// An empty set for these margins; the first [`update`](Self::update) builds it.
    pub(crate) fn new(settings: &ElasticFoundationSettings) -> Self {
        let active_margin_m = settings.active_margin_m.min(settings.search_margin_m);
        Self {
            search_margin_m: settings.search_margin_m,
            active_margin_m,
            min_facing_cos: settings.min_facing_cos,
            candidates: Vec::new(),
            candidate_sphere: (Point3::origin(), 0.0),
            culled_at: None,
            previous: None,
            active: Vec::new(),
            schedule: RecheckSchedule::new(
                BUCKET_MARGINS * active_margin_m,
                settings.search_margin_m,
            ),
            due: Vec::new(),
            entering: Vec::new(),
            statistics: CullStatistics::default(),
        }
    }

    /// Forgets the candidates (kept statistics): the next update rebuilds them, as after the
    /// compliant surface changed shape.
    pub(crate) fn reset(&mut self) {
        let statistics = self.statistics;
        *self = Self::new(&ElasticFoundationSettings {
            search_margin_m: self.search_margin_m,
            active_margin_m: self.active_margin_m,
            min_facing_cos: self.min_facing_cos,
            ..ElasticFoundationSettings::default()
        });
        self.statistics = statistics;
    }

    /// Candidates at the last rebuild.
    pub(crate) fn candidate_count(&self) -> usize {
        self.candidates.len()
    }

    /// The active elements, ascending.
    pub(crate) fn active(&self) -> &[u32] {
        &self.active
    }

    /// The work done so far.
    pub(crate) fn statistics(&self) -> CullStatistics {
        self.statistics
    }

    /// Counts one evaluation of `evaluated` active elements, `loaded` of them loaded.
    pub(crate) fn count_evaluation(&mut self, loaded: usize) {
        self.statistics.evaluations += 1;
        self.statistics.evaluated += self.active.len();
        self.statistics.loaded += loaded;
    }

    /// Brings the set up to date at the relative pose `relative` of the rigid body in the
    /// compliant one, whose grid coordinates are `grid` (`x = A·p + b` for a rigid-body point
    /// `p`: [`HeightField::coordinates_map`]).
    pub(crate) fn update(
        &mut self,
        elements: &SurfaceElements,
        surface: &HeightField,
        relative: &Isometry3<f64>,
        grid: (&Matrix3<f64>, &Vector3<f64>),
    ) {
        let whole = (&elements.centre, elements.radius_m);
        let stale = self.culled_at.as_ref().is_none_or(|at| {
            moved_between(relative, at, whole)
                >= RECULL_FRACTION * self.search_margin_m.min(MAX_RECULL_MARGIN_M)
        });
        if stale {
            self.rebuild(elements, surface, grid);
            self.culled_at = Some(*relative);
        } else if let Some(previous) = &self.previous {
            let sphere = (&self.candidate_sphere.0, self.candidate_sphere.1);
            let moved = moved_between(relative, previous, sphere);
            self.recheck(moved, elements, surface, grid);
        }
        self.previous = Some(*relative);
    }

    /// Tests every element: the candidates, the active ones among them, the others scheduled.
    fn rebuild(
        &mut self,
        elements: &SurfaceElements,
        surface: &HeightField,
        (a, b): (&Matrix3<f64>, &Vector3<f64>),
    ) {
        self.statistics.candidate_rebuilds += 1;
        self.candidates.clear();
        self.active.clear();
        self.schedule.clear();
        for cluster in &elements.clusters {
            // A cluster wholly beside the grid or above the surface's highest point beneath it
            // holds no candidate.
            let c = a * cluster.centre.coords + b;
            let r = cluster.radius_m;
            let Some(top) = surface.max_height_over(c.x - r..=c.x + r, c.y - r..=c.y + r) else {
                continue;
            };
            // No element higher than this can be within the margin: the surface under the
            // cluster rises nowhere above `top`.
            let ceiling = top + self.search_margin_m;
            if c.z - r > ceiling {
                continue;
            }
            self.statistics.candidate_tests += cluster.range.len();
            for (i, e) in elements.elements[cluster.range.clone()]
                .iter()
                .enumerate()
                .map(|(k, e)| (k + cluster.range.start, e))
            {
                let x = a * e.position.coords + b;
                if x.z > ceiling {
                    continue;
                }
                let Some(s) = surface.grid_sample(x.x, x.y) else {
                    continue;
                };
                let gap = s.height_m - x.z;
                if !(gap > -self.search_margin_m) {
                    continue;
                }
                let n = s.normal();
                let ne = a * e.normal;
                if gap * n.z > -self.search_margin_m && ne.dot(&n) <= -self.min_facing_cos {
                    self.candidates.push(i as u32);
                    let c = (x.z - s.height_m) * n.z - straddle_span(&s, n.z, &ne, e.radius_m);
                    if let Some(i) = self.classify(i as u32, Some(c)) {
                        self.active.push(i);
                    }
                }
            }
        }
        self.candidate_sphere = bounding_sphere(elements, &self.candidates);
    }

    /// `Some(element)` if an element of this clearance is active; otherwise schedules it.
    fn classify(&mut self, element: u32, clearance: Option<f64>) -> Option<u32> {
        let a = self.active_margin_m;
        match clearance {
            Some(c) if c <= a => Some(element),
            Some(c) => {
                self.schedule.schedule(element, RECHECK_FRACTION * c);
                None
            }
            // Off the grid: look again soon.
            None => {
                self.schedule.schedule(element, 0.5 * a);
                None
            }
        }
    }

    /// Adds a motion of `moved` (m) and tests the candidates that have fallen due.
    fn recheck(
        &mut self,
        moved: f64,
        elements: &SurfaceElements,
        surface: &HeightField,
        (a, b): (&Matrix3<f64>, &Vector3<f64>),
    ) {
        let mut due = std::mem::take(&mut self.due);
        self.schedule.advance(moved, &mut due);
        self.statistics.rechecks += due.len();
        for &i in &due {
            let e = &elements.elements[i as usize];
            let x = a * e.position.coords + b;
            let s = surface.grid_sample(x.x, x.y);
            if let Some(i) = self.classify(i, clearance(&x, &(a * e.normal), e.radius_m, s)) {
                self.entering.push(i);
            }
        }
        due.clear();
        self.due = due;
        if !self.entering.is_empty() {
            self.entering.sort_unstable();
            self.active = merge(&self.active, &self.entering);
            self.entering.clear();
        }
    }

    /// Takes the active elements `leaving` (ascending, with their clearances; `None` off the
    /// grid) out of the active set and schedules them. The caller found them while evaluating.
    pub(crate) fn retire(&mut self, leaving: &[(u32, Option<f64>)]) {
        if leaving.is_empty() {
            return;
        }
        let mut gone = leaving.iter().map(|l| l.0).peekable();
        self.active.retain(|&i| {
            if gone.peek() == Some(&i) {
                gone.next();
                false
            } else {
                true
            }
        });
        for &(i, c) in leaving {
            // Farther than the margin, so `classify` schedules it.
            let _ = self.classify(i, c);
        }
    }

    /// Whether an active element of this clearance should leave the active set.
    #[inline]
    pub(crate) fn leaves(&self, clearance: Option<f64>) -> bool {
        clearance.is_none_or(|c| c > RETIRE_MARGINS * self.active_margin_m)
    }
}

/// The union of two ascending lists without common elements, ascending.
fn merge(a: &[u32], b: &[u32]) -> Vec<u32> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        if a[i] < b[j] {
            out.push(a[i]);
            i += 1;
        } else {
            out.push(b[j]);
            j += 1;
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    out
}
