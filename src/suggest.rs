//! "Did you mean" suggestions: the known name nearest to a misspelt one, by Levenshtein
//! distance (`strsim`). Study keys, profiles and paths use [`nearest`]; unit symbols keep
//! their own rule in `units` (case-insensitive distance first, every tie listed, at most 2 edits).

/// The candidate closest to `word` by Levenshtein distance (first one on ties), if that distance
/// is at most `max(2, len(word) / 3)`; otherwise a suggestion would be noise.
pub fn nearest<'a>(candidates: impl IntoIterator<Item = &'a str>, word: &str) -> Option<&'a str> {
    let limit = 2.max(word.chars().count() / 3);
    let mut best: Option<(usize, &'a str)> = None;
    for c in candidates {
        let d = strsim::levenshtein(c, word);
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// " (did you mean `x`?)" for the [`nearest`] candidate, or nothing.
pub fn hint<'a>(candidates: impl IntoIterator<Item = &'a str>, word: &str) -> String {
    nearest(candidates, word)
        .map(|c| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_respects_threshold() {
        let c = ["loading.sigma_v", "loading.sigma_h", "fracture.zeta"];
        assert_eq!(nearest(c, "loading.sigma_vv"), Some("loading.sigma_v"));
        assert_eq!(nearest(c, "fracture.zetta"), Some("fracture.zeta"));
        assert_eq!(nearest(c, "zeta"), None);
        assert_eq!(nearest(["ab"], "xy"), Some("ab"));
        assert_eq!(nearest(["abc"], "xyz"), None);
        assert_eq!(nearest([], "a"), None);
        assert_eq!(hint(c, "fracture.zetta"), " (did you mean `fracture.zeta`?)");
        assert_eq!(hint(c, "zeta"), "");
    }
}
