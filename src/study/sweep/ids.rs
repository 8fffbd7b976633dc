//! Case ids: the plain text of swept values, sanitising to filesystem-safe names, and
//! shortening over-long ids with a stable hash.

use serde_yaml::Value;

/// Longest id kept verbatim; longer ids are shortened and suffixed with a hash of the full id
/// (file names are limited to 255 bytes on common filesystems).
pub const MAX_ID_LEN: usize = 200;

/// Plain text of a value, as used in ids.
pub(super) fn text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Number(n) => n.to_string(),
        Value::Bool(b) => b.to_string(),
        Value::Null => "null".into(),
        Value::Tagged(t) => format!("{}{}", t.tag, text(&t.value)),
        _ => serde_yaml::to_string(v).unwrap_or_default().trim().replace('\n', " "),
    }
}

/// Keeps ASCII letters, digits and `._+-`; drops whitespace and `^` (so `m^2` reads `m2`);
/// other characters become one `-`.
pub(super) fn sanitize(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        let m = match c {
            c if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '+' | '-') => c,
            'µ' | 'μ' => 'u',
            c if c.is_whitespace() || c == '^' => continue,
            _ => '-',
        };
        if !(m == '-' && out.ends_with('-')) {
            out.push(m);
        }
    }
    out
}

/// A sanitised name that cannot be hidden (`.x`), look like an option (`-x`) or end in `-`.
pub(super) fn sanitize_name(s: &str) -> String {
    sanitize(s)
        .trim_start_matches(['.', '-'])
        .trim_end_matches('-')
        .to_owned()
}

/// The 64-bit FNV-1a hash of `bytes`: stable across runs and platforms (for shortened ids
/// and the study hash of a results folder's provenance; not for resisting forgery).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The id of a case from its pieces (label, `key=value`), `base` if there are none; a
/// piece repeated (keys of one column swept together) appears once.
pub(super) fn make_id(pieces: &[String]) -> String {
    let mut kept: Vec<&str> = Vec::new();
    for p in pieces.iter().filter(|p| !p.is_empty()) {
        if !kept.contains(&p.as_str()) {
            kept.push(p);
        }
    }
    let id = kept.join("_");
    if id.is_empty() {
        "base".into()
    } else if id.len() > MAX_ID_LEN {
        // All characters are ASCII, so any byte index is a char boundary.
        format!("{}-{:016x}", &id[..MAX_ID_LEN - 17], fnv1a(id.as_bytes()))
    } else {
        id
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{expand_err, ids, ok};
    use super::*;

    #[test]
    fn ids_unique_and_filesystem_safe() {
        let cases = ok(r#"
sweep:
  cases:
    - { label: "../a b/\"q\"'", set: { time.end: "1 s" } }
    - { label: "µ-case" }
  grid:
    loading.k_n: ["0 GPa/m", "-60 GPa/m", "a\\b:c*?"]
    mesh.layers[1]: [2, {x: 1}]
"#);
        assert_eq!(cases.len(), 12);
        let mut seen = std::collections::HashSet::new();
        for c in &cases {
            assert!(seen.insert(c.id.clone()), "duplicate {}", c.id);
            assert!(
                !c.id.is_empty() && !c.id.starts_with(['.', '-']) && c.id.len() <= MAX_ID_LEN,
                "{}",
                c.id
            );
            assert!(
                c.id.chars()
                    .all(|ch| ch.is_ascii_alphanumeric() || "._+-=".contains(ch)),
                "unsafe id {}",
                c.id
            );
        }
        assert_eq!(cases[0].id, "ab-q_k_n=0GPa-m_layers-1=2");
        assert_eq!(cases[2].id, "ab-q_k_n=-60GPa-m_layers-1=2");
        assert_eq!(cases[6].id, "u-case_k_n=0GPa-m_layers-1=2");
    }

    #[test]
    fn colliding_ids_rejected() {
        let m = expand_err("sweep:\n  grid: { time.end: [\"1 s\", \"1s\"] }\n");
        assert!(
            m.contains("end=1s") && m.contains("\"1 s\"") && m.contains("\"1s\""),
            "{m}"
        );
    }

    #[test]
    fn long_ids_are_shortened_stably() {
        let long = "x".repeat(300);
        let sweep = format!("sweep:\n  cases:\n    - {{ label: {long}1 }}\n    - {{ label: {long}2 }}\n");
        let a = ok(&sweep);
        assert!(a.iter().all(|c| c.id.len() <= MAX_ID_LEN));
        assert_ne!(a[0].id, a[1].id);
        assert_eq!(ids(&a), ids(&ok(&sweep)));
    }
}
