//! Helpers for messages about settings files: the nearest valid name for a mistyped key
//! ([`nearest_name`], [`with_key_suggestion`]) and long values cut short ([`elide`]).
//!
//! Generic (no kneesim type): every crate that reads a TOML table through serde uses them, so
//! `[squat.solver] dt = 0.01`, a manifest key or a study's sweep key all get
//! "did you mean `dt_s`?".

/// The longest message (characters) an input error quotes whole; longer ones are cut by
/// [`elide`]. Enough for any real key path and value, short of a pasted array.
pub const MAX_MESSAGE_CHARS: usize = 2_000;

/// Jaro–Winkler similarity above which a valid name counts as what was meant (clap uses the
/// same measure and threshold for its "did you mean").
const SIMILARITY_MIN: f64 = 0.7;

/// The candidate most similar to `given` (Jaro–Winkler, ties to the first), if any is similar
/// enough to be what was meant: `dt` → `dt_s`, `max_penetration` → `max_penetration_m`.
///
/// ```
/// let names = ["dt_s", "solver_iterations", "max_penetration_m"];
/// assert_eq!(kneesim_io::nearest_name("dt", names), Some("dt_s"));
/// assert_eq!(kneesim_io::nearest_name("zzzz", names), None);
/// ```
pub fn nearest_name<'a>(
    given: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let mut best: Option<(&str, f64)> = None;
    for c in candidates {
        let s = strsim::jaro_winkler(given, c);
        if s >= SIMILARITY_MIN && best.is_none_or(|(_, b)| s > b) {
            best = Some((c, s));
        }
    }
    best.map(|(c, _)| c)
}

/// The names serde lists after "expected" in an unknown-field or unknown-variant message
/// (`` expected one of `a`, `b` ``, `` expected `a` or `b` ``, `` expected `a` ``).
fn expected_names(message: &str) -> Vec<&str> {
    let Some(pos) = message.find("expected") else {
        return Vec::new();
    };
    // Up to the end of the line: serde's list is on one line; toml adds "in `path`" below.
    let rest = &message[pos..];
    let rest = rest.split('\n').next().unwrap_or(rest);
    rest.split('`').skip(1).step_by(2).collect()
}

/// `message` with "; did you mean `name`?" after serde's line when it is an unknown-field
/// or unknown-variant error and one of the expected names is close to the unknown one;
/// otherwise `message` unchanged. Also elided ([`elide`]).
///
/// ```
/// let m = "unknown field `dt`, expected `dt_s` or `solver_iterations`\nin `solver`\n";
/// let s = kneesim_io::with_key_suggestion(m);
/// assert!(s.contains("did you mean `dt_s`?"), "{s}");
/// assert!(s.contains("in `solver`"), "{s}");
/// ```
pub fn with_key_suggestion(message: &str) -> String {
    let message = elide(message, MAX_MESSAGE_CHARS);
    let unknown = ["unknown field `", "unknown variant `"]
        .iter()
        .find_map(|p| message.split_once(p).map(|(_, rest)| rest))
        .and_then(|rest| rest.split_once('`').map(|(name, _)| name));
    let Some(unknown) = unknown else {
        return message;
    };
    let Some(near) = nearest_name(unknown, expected_names(&message)) else {
        return message;
    };
    let hint = format!("; did you mean `{near}`?");
    match message.find("expected") {
        Some(pos) => {
            let end = message[pos..].find('\n').map_or(message.len(), |e| pos + e);
            format!("{}{hint}{}", &message[..end], &message[end..])
        }
        None => format!("{message}{hint}"),
    }
}

/// `text` cut to at most `max_chars` characters: its start, then
/// "… (N more characters)". Messages that quote a value (a 3-million-element array) stay
/// readable.
///
/// ```
/// let long = "x".repeat(10_000);
/// let short = kneesim_io::elide(&long, 100);
/// assert!(short.chars().count() < 140 && short.contains("9900 more characters"));
/// assert_eq!(kneesim_io::elide("short", 100), "short");
/// ```
pub fn elide(text: &str, max_chars: usize) -> String {
    let count = text.chars().count();
    if count <= max_chars {
        return text.to_string();
    }
    let head: String = text.chars().take(max_chars).collect();
    format!("{head}… ({} more characters)", count - max_chars)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_for_fields_and_variants_and_not_for_strangers() {
        let f = "unknown field `max_penetration`, expected one of `max_penetration_m`, `max_kinetic_to_work`, `patella_dislocation_m`";
        assert!(with_key_suggestion(f).ends_with("did you mean `max_penetration_m`?"));
        let v = "unknown variant `controled`, expected `controlled` or `load-driven`";
        assert!(with_key_suggestion(v).contains("did you mean `controlled`?"));
        let none = "unknown field `qqqq`, expected `dt_s` or `solver_iterations`";
        assert_eq!(with_key_suggestion(none), none);
        let other = "invalid type: string \"a\", expected f64";
        assert_eq!(with_key_suggestion(other), other);
        let one = "unknown field `final_flexion`, expected `final_flexion_deg`";
        assert!(with_key_suggestion(one).contains("did you mean `final_flexion_deg`?"));
    }
}
