//! [`LigamentError`]: why a ligament description cannot be used.

/// A ligament table that cannot become a [`crate::LigamentModel`]. Each names the bundle or
/// wrap surface and says how to fix it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LigamentError {
    /// A bundle's path has fewer than two points.
    #[error(
        "ligament bundle `{bundle}` has {points} path point(s): give at least two (origin and insertion)"
    )]
    TooFewPoints {
        /// The bundle.
        bundle: String,
        /// How many it has.
        points: usize,
    },
    /// A number is missing, negative, NaN or infinite.
    #[error("ligament bundle or wrap `{item}`: `{key}` = {value} is not allowed: {fix}")]
    BadValue {
        /// The bundle or wrap surface.
        item: String,
        /// The key.
        key: &'static str,
        /// The value given.
        value: f64,
        /// What would be accepted.
        fix: &'static str,
    },
    /// Both or neither of `slack_length` and `reference_strain`.
    #[error(
        "ligament bundle `{bundle}`: give exactly one of `slack_length` (file units) and `reference_strain` (at the seated pose)"
    )]
    SlackLength {
        /// The bundle.
        bundle: String,
    },
    /// A bundle names a wrap surface that no `[[ligaments.wrap]]` defines.
    #[error(
        "ligament bundle `{bundle}` wraps over `{wrap}`, which no [[ligaments.wrap]] defines (defined: {known})"
    )]
    UnknownWrap {
        /// The bundle.
        bundle: String,
        /// The missing name.
        wrap: String,
        /// The names there are.
        known: String,
    },
    /// Two bundles or two wrap surfaces share a name.
    #[error("two ligament {kind} are named `{name}`: names must be unique")]
    DuplicateName {
        /// "bundles" or "wrap surfaces".
        kind: &'static str,
        /// The name.
        name: String,
    },
}
