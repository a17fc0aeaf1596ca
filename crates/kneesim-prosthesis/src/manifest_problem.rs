//! [`ManifestProblem`]: what kind of mistake a manifest that does not parse contains.

use std::fmt;

/// The kind of a manifest parse error, so callers (and tests) can tell a misspelt key from a
/// wrong type or broken TOML without reading the message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ManifestProblem {
    /// Not valid TOML (unclosed quote, bad table header, duplicate key, …).
    Syntax,
    /// A key the manifest format does not have (usually a typo).
    UnknownKey,
    /// A value of the wrong type (a number where a path is expected, …) or an unknown
    /// variant (`units = "inch"`).
    WrongType,
    /// A required key of a table is missing (e.g. `patella` under `[components]`).
    MissingKey,
    /// The file is not UTF-8 text (TOML must be; e.g. a name saved in Latin-1).
    NotUtf8,
}

impl ManifestProblem {
    /// Classifies a TOML/serde error message by the wording of `serde::de::Error`'s standard
    /// constructors (`unknown field`, `invalid type`, `missing field`, …); anything else is a
    /// syntax error of the TOML parser.
    pub fn classify(message: &str) -> Self {
        if message.contains("unknown field") {
            ManifestProblem::UnknownKey
        } else if message.contains("invalid type")
            || message.contains("unknown variant")
            || message.contains("invalid value")
            || message.contains("invalid length")
        {
            ManifestProblem::WrongType
        } else if message.contains("missing field") {
            ManifestProblem::MissingKey
        } else {
            ManifestProblem::Syntax
        }
    }

    /// How to fix this kind of problem.
    pub fn fix(self) -> &'static str {
        match self {
            ManifestProblem::Syntax => {
                "fix the TOML syntax at the marked line (strings need quotes, tables `[name]`)"
            }
            ManifestProblem::UnknownKey => {
                "remove or correct the misspelt key; the valid keys are listed in the message and in the README"
            }
            ManifestProblem::WrongType => {
                "give the value the type shown (paths and names are quoted strings, numbers are bare, units are \"mm\" or \"m\")"
            }
            ManifestProblem::MissingKey => "add the missing key",
            ManifestProblem::NotUtf8 => {
                "save the manifest as UTF-8 (names with accents are the usual cause)"
            }
        }
    }
}

impl fmt::Display for ManifestProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ManifestProblem::Syntax => "TOML syntax error",
            ManifestProblem::UnknownKey => "unknown key",
            ManifestProblem::WrongType => "wrong value type",
            ManifestProblem::MissingKey => "missing key",
            ManifestProblem::NotUtf8 => "not UTF-8",
        })
    }
}
