//! [`CullStatistics`]: how much culling work an [`ArticularContact`](crate::ArticularContact)
//! has done.

/// How much work an [`ArticularContact`](crate::ArticularContact) has done since it was built:
/// what its culling costs and what it leaves to evaluate (counts, summed over evaluations).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CullStatistics {
    /// Evaluations.
    pub evaluations: usize,
    /// Rebuilds of the candidate set.
    pub candidate_rebuilds: usize,
    /// Elements tested one by one by those rebuilds (those of the clusters of the rigid surface
    /// that could reach the compliant one).
    pub candidate_tests: usize,
    /// Candidates tested again because the bodies could have moved them within the active
    /// margin since their last test.
    pub rechecks: usize,
    /// Active elements evaluated.
    pub evaluated: usize,
    /// Elements found loaded.
    pub loaded: usize,
}

impl std::ops::AddAssign for CullStatistics {
    fn add_assign(&mut self, o: Self) {
        self.evaluations += o.evaluations;
        self.candidate_rebuilds += o.candidate_rebuilds;
        self.candidate_tests += o.candidate_tests;
        self.rechecks += o.rechecks;
        self.evaluated += o.evaluated;
        self.loaded += o.loaded;
    }
}
