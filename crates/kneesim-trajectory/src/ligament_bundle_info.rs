//! [`LigamentBundleInfo`]: what a trajectory records of each ligament bundle, and its groups.

use serde::{Deserialize, Serialize};

use crate::ForceElementState;

/// A recorded ligament bundle's identity and slack length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LigamentBundleInfo {
    /// Bundle name (`"PCLal"`).
    pub name: String,
    /// Structure it belongs to (`"PCL"`); forces are summed per group in reports.
    pub group: String,
    /// Slack length (m).
    pub slack_length_m: f64,
    /// Linear stiffness (N per unit strain).
    pub linear_stiffness_n: f64,
}

impl LigamentBundleInfo {
    /// The groups of `bundles` in order of first appearance, with the indices of their bundles.
    pub fn groups(bundles: &[LigamentBundleInfo]) -> Vec<(String, Vec<usize>)> {
        let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
        for (i, b) in bundles.iter().enumerate() {
            match groups.iter_mut().find(|(g, _)| *g == b.group) {
                Some((_, v)) => v.push(i),
                None => groups.push((b.group.clone(), vec![i])),
            }
        }
        groups
    }

    /// Each group's total tension (N) over the bundle `states` (in the bundles' order).
    pub fn group_forces_n(
        groups: &[(String, Vec<usize>)],
        states: &[ForceElementState],
    ) -> Vec<f64> {
        groups
            .iter()
            .map(|(_, bundles)| {
                bundles
                    .iter()
                    .filter_map(|&i| states.get(i))
                    .map(|b| b.force_n)
                    .sum()
            })
            .collect()
    }

    /// The CSV column of a group's total tension: the group in lower case, other characters
    /// than letters and digits as `_`, with `_n` (`PCL` → `pcl_n`).
    pub fn column(group: &str) -> String {
        let name: String = group
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() {
                    c.to_ascii_lowercase()
                } else {
                    '_'
                }
            })
            .collect();
        format!("{name}_n")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    fn bundle(name: &str, group: &str) -> LigamentBundleInfo {
        LigamentBundleInfo {
            name: name.into(),
            group: group.into(),
            slack_length_m: 0.03,
            linear_stiffness_n: 1000.0,
        }
    }

    fn pulling(force_n: f64) -> ForceElementState {
        ForceElementState {
            from: Point3::origin(),
            to: Point3::new(0.0, -0.031, 0.0),
            length_m: 0.031,
            rate_m_s: 0.0,
            rest_length_m: 0.03,
            force_n,
        }
    }

    #[test]
    fn bundles_are_summed_per_group_in_order_of_first_appearance() {
        let bundles = [
            bundle("PCLal", "PCL"),
            bundle("MCLd1", "MCL-deep"),
            bundle("PCLpm", "PCL"),
        ];
        let groups = LigamentBundleInfo::groups(&bundles);
        assert_eq!(
            groups,
            [
                ("PCL".to_string(), vec![0, 2]),
                ("MCL-deep".to_string(), vec![1])
            ]
        );
        let states = [pulling(120.0), pulling(7.5), pulling(30.0)];
        assert_eq!(
            LigamentBundleInfo::group_forces_n(&groups, &states),
            [150.0, 7.5]
        );
        let columns: Vec<_> = groups
            .iter()
            .map(|(g, _)| LigamentBundleInfo::column(g))
            .collect();
        assert_eq!(columns, ["pcl_n", "mcl_deep_n"]);
    }
}
