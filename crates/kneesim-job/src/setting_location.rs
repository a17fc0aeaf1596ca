//! [`SettingLocation`]: where a setting of a `[squat]` error is in the user's manifest (line
//! and column), so the message points into the file the user wrote.

use std::path::{Path, PathBuf};

/// The manifest holding a prosthesis's `[squat]` table: the `.toml` given, or the sidecar
/// beside the `.stl` given.
pub(crate) fn manifest_of(source: &Path) -> Option<PathBuf> {
    let is_toml = source
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    let candidate = if is_toml {
        source.to_path_buf()
    } else {
        source.with_extension("toml")
    };
    candidate.is_file().then_some(candidate)
}

/// A position in a text file (1-based line and column).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SettingLocation {
    /// Line (1-based).
    pub line: usize,
    /// Column (1-based, in characters).
    pub column: usize,
}

impl std::fmt::Display for SettingLocation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}, column {}", self.line, self.column)
    }
}

impl SettingLocation {
    /// The key a serde error message is about, as a dotted path below the `[squat]` table:
    /// toml's "in `solver`" (the table, or the key itself for a wrong value), then the
    /// unknown field or variant's name.
    pub fn key_path(message: &str) -> Vec<String> {
        let mut path: Vec<String> = message
            .lines()
            .find_map(|l| l.trim().strip_prefix("in `"))
            .and_then(|rest| rest.split_once('`'))
            .map(|(p, _)| p.split('.').map(str::to_string).collect())
            .unwrap_or_default();
        if let Some((_, rest)) = message.split_once("unknown field `")
            && let Some((name, _)) = rest.split_once('`')
        {
            path.push(name.to_string());
        }
        path
    }

    /// Where the dotted `path` (from the document's root) is in the TOML `text`: the deepest
    /// key of it that the text has (a table header or a key), or `None` if not even the first.
    pub fn find(text: &str, path: &[String]) -> Option<Self> {
        let doc = toml::de::DeTable::parse(text).ok()?;
        let mut table = doc.get_ref();
        let mut found = None;
        for key in path {
            let Some((k, v)) = table.get_key_value(key.as_str()) else {
                break;
            };
            found = Some(k.span().start);
            match v.get_ref() {
                toml::de::DeValue::Table(t) => table = t,
                _ => break,
            }
        }
        let at = found?;
        let before = &text[..at];
        let line = 1 + before.matches('\n').count();
        let column = 1 + before.rsplit('\n').next().map_or(0, |l| l.chars().count());
        Some(Self { line, column })
    }
}
