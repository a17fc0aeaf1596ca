//! [`error_chain`]: an error and its causes on one line, each cause once.

/// `outer: inner: …` — the error's message followed by each cause in its
/// [`source`](std::error::Error::source) chain that the text so far does not already quote.
///
/// ```
/// let io = std::io::Error::new(std::io::ErrorKind::NotFound, "no such file");
/// #[derive(Debug)]
/// struct Load(std::io::Error);
/// impl std::fmt::Display for Load {
///     fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
///         write!(f, "loading knee.stl")
///     }
/// }
/// impl std::error::Error for Load {
///     fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
///         Some(&self.0)
///     }
/// }
/// assert_eq!(kneesim_io::error_chain(&Load(io)), "loading knee.stl: no such file");
/// ```
pub fn error_chain(e: &dyn std::error::Error) -> String {
    let mut out = e.to_string();
    let mut next = e.source();
    while let Some(cause) = next {
        let text = cause.to_string();
        if !out.contains(&text) {
            out.push_str(": ");
            out.push_str(&text);
        }
        next = cause.source();
    }
    out
}
