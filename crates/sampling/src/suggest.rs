//! "Did you mean …?" for unknown names: the known name nearest in edit
//! distance. Every list of names in nyquist uses it (samplers here; filters,
//! integrators, shapes, materials, textures, lights, cameras, parameters and
//! directives in the other crates), so that all suggest alike.

/// The candidate nearest to `word` in optimal-string-alignment distance
/// (edits and swaps of neighbours, ignoring case; `word` itself is skipped), if it is near enough to be
/// a likely misspelling: at most one edit per three characters (at least
/// one), or one of the two (of three characters or more) starts the other.
/// Ties go to the earlier candidate.
///
/// ```
/// use nyquist_sampling::suggest::nearest;
/// let samplers = ["random", "stratified", "hammersley"];
/// assert_eq!(nearest("hamersley", samplers), Some("hammersley"));
/// assert_eq!(nearest("strat", samplers), Some("stratified"));
/// assert_eq!(nearest("teapot", samplers), None);
/// ```
pub fn nearest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let w = word.to_lowercase();
    let limit = (w.chars().count() / 3).max(1);
    let mut best: Option<(usize, &'a str)> = None;
    for c in candidates {
        if c == word {
            continue;
        }
        let lc = c.to_lowercase();
        let d = strsim::osa_distance(&w, &lc);
        // Or one is the start of the other ("strat" → stratified, "spotlight" → spot).
        let prefix = |a: &str, b: &str| b.chars().count() >= 3 && a.starts_with(b);
        let near = d <= limit || prefix(&lc, &w) || prefix(&w, &lc);
        if near && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// `"; did you mean \"NAME\"?"` for the [`nearest`] candidate, or an empty
/// string: ready to append to an "unknown …" message.
pub fn did_you_mean<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    match nearest(word, candidates) {
        Some(c) => format!("; did you mean \"{c}\"?"),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions_are_near_misspellings_only() {
        let names = ["maxdepth", "strategy", "Kd", "Ks", "radius"];
        assert_eq!(nearest("maxdepht", names), Some("maxdepth"));
        // pbrt names are case-sensitive: another case is a misspelling.
        assert_eq!(nearest("MAXDEPTH", ["maxdepth"]), Some("maxdepth"));
        assert_eq!(nearest("Kx", names), Some("Kd"));
        assert_eq!(nearest("radiu", names), Some("radius"));
        assert_eq!(nearest("zzz", names), None);
        assert_eq!(nearest("strat", names), Some("strategy"));
        assert_eq!(nearest("radiuses", names), Some("radius"));
        assert_eq!(nearest("ra", names), None);
        assert_eq!(nearest("anything", []), None);
        assert_eq!(
            did_you_mean("stratgy", names),
            "; did you mean \"strategy\"?"
        );
        assert_eq!(did_you_mean("colour", names), "");
    }
}
