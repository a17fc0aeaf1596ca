//! [`Shard`]: which runs of a plan one process computes (`--shard i/n`).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::BatchError;

/// Shard `index` of `count` (1-based, `1 ≤ index ≤ count`): the runs whose plan index `k`
/// (0-based) satisfies `k mod count = index − 1`. The shards of one plan are disjoint and
/// together hold every run exactly once; `1/1` (the default) is the whole plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard (1-based).
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Default for Shard {
    fn default() -> Self {
        Self { index: 1, count: 1 }
    }
}

impl Shard {
    /// Shard `index` of `count`; errors unless `1 ≤ index ≤ count`.
    pub fn new(index: usize, count: usize) -> Result<Self, BatchError> {
        if index >= 1 && index <= count {
            Ok(Self { index, count })
        } else {
            Err(BatchError::Shard(format!("{index}/{count}")))
        }
    }

    /// Whether the run with plan index `run_index` (0-based) belongs to this shard.
    pub fn contains(&self, run_index: usize) -> bool {
        run_index % self.count == self.index - 1
    }

    /// Whether this is the whole plan (`1/1`).
    pub fn is_whole(&self) -> bool {
        self.count == 1
    }
}

impl FromStr for Shard {
    type Err = BatchError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || BatchError::Shard(s.to_string());
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let i = i.trim().parse().map_err(|_| bad())?;
        let n = n.trim().parse().map_err(|_| bad())?;
        Shard::new(i, n).map_err(|_| bad())
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_runs() {
        for n in 1..=5 {
            let shards: Vec<Shard> = (1..=n).map(|i| Shard::new(i, n).unwrap()).collect();
            for k in 0..23 {
                assert_eq!(shards.iter().filter(|s| s.contains(k)).count(), 1);
            }
        }
    }

    #[test]
    fn parses_and_refuses() {
        assert_eq!(
            "2/4".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 4 }
        );
        assert_eq!(Shard::default().to_string(), "1/1");
        for bad in ["0/4", "5/4", "2", "a/b", "1/0", "-1/2"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
