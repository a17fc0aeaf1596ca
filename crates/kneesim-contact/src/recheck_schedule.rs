//! [`RecheckSchedule`]: elements waiting to be tested again, keyed by how far the bodies must
//! move before the element could reach the surface.

/// A timetable of elements, keyed not by time but by the relative motion of the two bodies:
/// an element found `c` clear of where it matters is due again once the bodies could have
/// moved `c` relative to each other. The caller adds up an upper bound on that motion at every
/// evaluation ([`advance`](Self::advance)) and receives the elements that have fallen due.
/// Buckets of `bucket_m` of motion on a ring; an element is released up to two buckets early,
/// never late.
#[derive(Debug, Clone)]
pub(crate) struct RecheckSchedule {
    /// `1 / bucket width` (1/m).
    per_bucket: f64,
    /// Longest delay (m).
    horizon_m: f64,
    ring: Vec<Vec<u32>>,
    /// Released at the next advance whatever the motion: due within the current bucket.
    next: Vec<u32>,
    /// Motion bound summed since the schedule was made (m).
    travelled_m: f64,
    /// The first bucket not yet released.
    first_pending: u64,
}

impl RecheckSchedule {
    /// A schedule of buckets `bucket_m` wide (m) for delays up to at least `horizon_m` (m; the
    /// ring is rounded up to a power of two); longer delays are cut to that (released early).
    pub(crate) fn new(bucket_m: f64, horizon_m: f64) -> Self {
        // A power of two, so that a bucket's slot is a mask of its number.
        let buckets = ((horizon_m / bucket_m).ceil().max(1.0) as usize + 2).next_power_of_two();
        Self {
            per_bucket: 1.0 / bucket_m,
            horizon_m: (buckets - 2) as f64 * bucket_m,
            ring: vec![Vec::new(); buckets],
            next: Vec::new(),
            travelled_m: 0.0,
            first_pending: 0,
        }
    }

    /// Forgets every scheduled element.
    pub(crate) fn clear(&mut self) {
        for b in &mut self.ring {
            b.clear();
        }
        self.next.clear();
    }

    /// Elements waiting.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.next.len() + self.ring.iter().map(Vec::len).sum::<usize>()
    }

    /// Schedules `element` to be released once the bodies may have moved `after_m` more (m).
    #[inline]
    pub(crate) fn schedule(&mut self, element: u32, after_m: f64) {
        let due = self.travelled_m + after_m.clamp(0.0, self.horizon_m);
        // The bucket before the one holding `due`: released when the motion reaches its start,
        // at least one bucket before `due`.
        // Through i64: one truncating conversion (`due` is never negative).
        let bucket = ((due * self.per_bucket) as i64 as u64).saturating_sub(1);
        if bucket < self.first_pending {
            self.next.push(element);
        } else {
            let slot = (bucket as usize) & (self.ring.len() - 1);
            self.ring[slot].push(element);
        }
    }

    /// Adds `moved_m` (m) to the motion and moves the elements now due into `due`.
    pub(crate) fn advance(&mut self, moved_m: f64, due: &mut Vec<u32>) {
        self.travelled_m += moved_m.max(0.0);
        due.append(&mut self.next);
        let reached = (self.travelled_m * self.per_bucket) as u64;
        let len = self.ring.len() as u64;
        // More than a ring's worth at once: everything is due.
        let last = reached.min(self.first_pending + len - 1);
        while self.first_pending <= last {
            let slot = (self.first_pending % len) as usize;
            due.append(&mut self.ring[slot]);
            self.first_pending += 1;
        }
        if reached >= self.first_pending {
            self.first_pending = reached + 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elements_are_released_before_they_fall_due_and_not_much_before() {
        // 126 + 2 buckets: a power of two, so the horizon is 1.26 mm.
        let mut s = RecheckSchedule::new(1e-5, 1.26e-3);
        let delays = [0.0, 3e-6, 2.5e-5, 1.07e-4, 4.4e-4, 9e-4, 5e-3];
        for (i, d) in delays.iter().enumerate() {
            s.schedule(i as u32, *d);
        }
        assert_eq!(s.len(), delays.len());
        let mut released_at = vec![f64::NAN; delays.len()];
        let mut travelled = 0.0;
        let mut due = Vec::new();
        for _ in 0..500 {
            s.advance(3e-6, &mut due);
            travelled += 3e-6;
            for e in due.drain(..) {
                released_at[e as usize] = travelled;
            }
        }
        assert_eq!(s.len(), 0);
        for (d, at) in delays.iter().zip(&released_at) {
            // Never late (the first advance releases what is due within a bucket), at most two
            // buckets and one advance early; the 5 mm delay is cut to the horizon.
            let d = d.min(1.26e-3);
            assert!(*at <= d.max(3e-6) + 1e-12, "delay {d}: released at {at}");
            assert!(
                *at >= d - 2e-5 - 3e-6 - 1e-12,
                "delay {d}: released at {at}"
            );
        }
    }

    #[test]
    fn a_large_motion_releases_everything_at_once() {
        let mut s = RecheckSchedule::new(1e-5, 1e-3);
        for i in 0..50 {
            s.schedule(i, i as f64 * 2e-5);
        }
        let mut due = Vec::new();
        s.advance(1.0, &mut due);
        due.sort_unstable();
        assert_eq!(due, (0..50).collect::<Vec<_>>());
        // And it keeps working from there.
        s.schedule(7, 5e-5);
        s.advance(1e-5, &mut due);
        assert_eq!(due.len(), 50);
        s.advance(5e-5, &mut due);
        assert_eq!(due.len(), 51);
    }
}
