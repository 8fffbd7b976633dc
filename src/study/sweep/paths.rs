//! Dotted key paths into YAML trees (`loading.sigma_v`, `layers[2].k`): parsing and
//! formatting, reading and replacing values, listing every path, and the names a swept path
//! gets in summary columns and case ids.

use serde_yaml::{Mapping, Value};
use std::fmt;

use super::ids::sanitize_name;

/// Error from [`get_path`]-style addressing used by [`set_path`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PathError {
    /// The path is not of the form `key(.key|[index])*`.
    Syntax { path: String, reason: String },
    /// The path is well formed but does not exist; `existing` is its longest existing prefix.
    Missing { path: String, existing: String },
}

impl fmt::Display for PathError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PathError::Syntax { path, reason } => write!(f, "invalid path `{path}`: {reason}"),
            PathError::Missing { path, existing } if existing.is_empty() => {
                write!(f, "path `{path}` does not exist (not even its first segment)")
            }
            PathError::Missing { path, existing } => {
                write!(
                    f,
                    "path `{path}` does not exist (longest existing prefix: `{existing}`)"
                )
            }
        }
    }
}

impl std::error::Error for PathError {}

/// One segment of a dotted path: a mapping key or a sequence index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum Seg {
    Key(String),
    Index(usize),
}

/// Splits `a.b[2].c` into segments.
pub(super) fn parse_path(path: &str) -> Result<Vec<Seg>, String> {
    if path.is_empty() {
        return Err("empty path".into());
    }
    let mut segs = Vec::new();
    let mut chars = path.chars().peekable();
    loop {
        let mut key = String::new();
        while let Some(&c) = chars.peek() {
            match c {
                '.' | '[' => break,
                ']' => return Err("`]` without `[`".into()),
                _ => key.push(c),
            }
            chars.next();
        }
        if !key.is_empty() {
            segs.push(Seg::Key(key));
        } else if !(segs.is_empty() && chars.peek() == Some(&'[')) {
            return Err("empty key segment".into());
        }
        while chars.peek() == Some(&'[') {
            chars.next();
            let mut digits = String::new();
            loop {
                match chars.next() {
                    Some(']') => break,
                    Some(c) => digits.push(c),
                    None => return Err("`[` without `]`".into()),
                }
            }
            let index = digits
                .parse::<usize>()
                .map_err(|_| format!("index `{digits}` is not a non-negative integer"))?;
            segs.push(Seg::Index(index));
        }
        match chars.next() {
            None => return Ok(segs),
            Some('.') => {}
            Some(c) => return Err(format!("unexpected `{c}` after `]`")),
        }
    }
}

fn format_path(segs: &[Seg]) -> String {
    let mut out = String::new();
    for s in segs {
        match s {
            Seg::Key(k) if out.is_empty() => out.push_str(k),
            Seg::Key(k) => {
                out.push('.');
                out.push_str(k);
            }
            Seg::Index(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

/// The text a scalar mapping key is addressed by (`None` for keys no path can name).
fn key_text(k: &Value) -> Option<String> {
    match k {
        Value::String(s) => Some(s.clone()),
        Value::Number(n) => Some(n.to_string()),
        Value::Bool(b) => Some(b.to_string()),
        _ => None,
    }
}

/// The key of `m` that segment `k` names: a string key, else a number or bool key with that text.
fn find_key<'m>(m: &'m Mapping, k: &str) -> Option<&'m Value> {
    m.keys()
        .find(|key| key.as_str() == Some(k))
        .or_else(|| m.keys().find(|key| key_text(key).as_deref() == Some(k)))
}

fn child<'a>(v: &'a Value, seg: &Seg) -> Option<&'a Value> {
    match (v, seg) {
        (Value::Tagged(t), _) => child(&t.value, seg),
        (Value::Mapping(m), Seg::Key(k)) => m.get(find_key(m, k)?),
        (Value::Sequence(s), Seg::Index(i)) => s.get(*i),
        _ => None,
    }
}

fn child_mut<'a>(v: &'a mut Value, seg: &Seg) -> Option<&'a mut Value> {
    match (v, seg) {
        (Value::Tagged(t), _) => child_mut(&mut t.value, seg),
        (Value::Mapping(m), Seg::Key(k)) => {
            let key = find_key(m, k)?.clone();
            m.get_mut(key)
        }
        (Value::Sequence(s), Seg::Index(i)) => s.get_mut(*i),
        _ => None,
    }
}

/// The value at a dotted path (`a.b`, `a.b[2]`), or `None` if it is missing or malformed.
pub fn get_path<'a>(v: &'a Value, path: &str) -> Option<&'a Value> {
    parse_path(path).ok()?.iter().try_fold(v, child)
}

/// Replaces the value at an existing dotted path; a missing path is an error, never created.
pub fn set_path(v: &mut Value, path: &str, new: Value) -> Result<(), PathError> {
    let segs = parse_path(path).map_err(|reason| PathError::Syntax {
        path: path.to_owned(),
        reason,
    })?;
    let mut cur = v;
    for (i, seg) in segs.iter().enumerate() {
        cur = match child_mut(cur, seg) {
            Some(next) => next,
            None => {
                return Err(PathError::Missing {
                    path: path.to_owned(),
                    existing: format_path(&segs[..i]),
                });
            }
        };
    }
    *cur = new;
    Ok(())
}

/// Every addressable path in `v` (mappings, sequences and leaves, depth first, in file order),
/// used as candidates for "did you mean" suggestions.
pub fn all_paths(v: &Value) -> Vec<String> {
    fn walk(v: &Value, prefix: &str, out: &mut Vec<String>) {
        match v {
            Value::Tagged(t) => walk(&t.value, prefix, out),
            Value::Mapping(m) => {
                for (k, child) in m {
                    let Some(k) = key_text(k) else { continue };
                    let p = if prefix.is_empty() { k } else { format!("{prefix}.{k}") };
                    out.push(p.clone());
                    walk(child, &p, out);
                }
            }
            Value::Sequence(s) => {
                for (i, child) in s.iter().enumerate() {
                    let p = format!("{prefix}[{i}]");
                    out.push(p.clone());
                    walk(child, &p, out);
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(v, "", &mut out);
    out
}

/// Summary-column name of a swept key, before its unit: the last key, after the indexed
/// segments of the path rendered as name and index (`initial.sigma_v` → `sigma_v`,
/// `mesh.y[1].length` → `y1_length`).
pub fn column_key(path: &str) -> String {
    let segments: Vec<&str> = path.split('.').collect();
    let (last, parents) = segments.split_last().expect("split yields at least one piece");
    let mut pieces: Vec<String> = parents
        .iter()
        .filter(|s| s.contains('['))
        .map(|s| s.chars().filter(|c| !matches!(c, '[' | ']')).collect())
        .collect();
    pieces.push(last.replace(['[', ']'], "_"));
    pieces.join("_")
}

/// Name of the last path segment for ids: `fracture.zeta` → `zeta`, `layers[2]` → `layers-2`.
pub(super) fn last_segment(path: &str) -> String {
    let last = path.rsplit('.').next().unwrap_or(path);
    let name = sanitize_name(last);
    if name.is_empty() {
        sanitize_name(path)
    } else {
        name
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{s, study, y};
    use super::*;

    #[test]
    fn get_and_set_paths() {
        let mut v = y("a: { b: [10, { c: x }] }\n1: one\n");
        assert_eq!(get_path(&v, "a.b[0]"), Some(&y("10")));
        assert_eq!(get_path(&v, "a.b[1].c"), Some(&s("x")));
        assert_eq!(get_path(&v, "1"), Some(&s("one")));
        assert_eq!(get_path(&v, "a.b[2]"), None);
        assert_eq!(get_path(&v, "a.b.c"), None);
        assert_eq!(get_path(&v, "a..b"), None);
        set_path(&mut v, "a.b[1].c", s("y")).unwrap();
        assert_eq!(get_path(&v, "a.b[1].c"), Some(&s("y")));
        assert_eq!(
            set_path(&mut v, "a.b[1].d", s("z")),
            Err(PathError::Missing {
                path: "a.b[1].d".into(),
                existing: "a.b[1]".into()
            })
        );
        for bad in ["", "a.", ".a", "a[x]", "a[1", "a]", "a[0]b"] {
            assert!(
                matches!(set_path(&mut v, bad, Value::Null), Err(PathError::Syntax { .. })),
                "{bad:?}"
            );
        }
        let e = study("sweep:\n  grid: { \"mesh.layers[x]\": [1] }\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("sweep.grid.mesh.layers[x]") && e.contains("invalid path"),
            "{e}"
        );
    }

    #[test]
    fn all_paths_lists_mappings_sequences_and_leaves() {
        let v = y("a: { b: [10, { c: x }] }\nd: 1\n");
        assert_eq!(all_paths(&v), ["a", "a.b", "a.b[0]", "a.b[1]", "a.b[1].c", "d"]);
    }
}
