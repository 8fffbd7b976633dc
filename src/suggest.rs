//! "Did you mean" suggestions: the known name nearest to a misspelt one.

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The candidate closest to `word` by Levenshtein distance (first one on ties), if that distance
/// is at most `max(2, len(word) / 3)`; otherwise a suggestion would be noise.
pub fn nearest<'a>(candidates: impl IntoIterator<Item = &'a str>, word: &str) -> Option<&'a str> {
    let limit = 2.max(word.chars().count() / 3);
    let mut best: Option<(usize, &'a str)> = None;
    for c in candidates {
        let d = levenshtein(c, word);
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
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
    }
}
