//! The study file's sweep section and its expansion: parsing (`name`, `base`, `profiles`,
//! `sweep`), the base-independent checks of a sweep, profiles and overrides applied to the
//! base, the case matrix cases × grid × zip, and the errors naming the offending study key.

use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::Deserialize;
use serde_yaml::{Mapping, Value};
use std::collections::{BTreeMap, HashMap};
use std::fmt;
use std::marker::PhantomData;

use super::ids::{make_id, sanitize, sanitize_name, text};
use super::paths::{all_paths, column_key, get_path, last_segment, parse_path, set_path, Seg};
use crate::suggest::nearest;

/// Upper bound on the number of expanded cases, so a runaway grid fails fast instead of
/// exhausting memory.
pub const MAX_CASES: usize = 100_000;

/// A parsed study file.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    pub name: String,
    /// One complete case; every override must address a path that exists here.
    pub base: Value,
    pub sweep: Sweep,
    /// Named override sets (dotted path → value), applied to the base before the sweep.
    pub profiles: BTreeMap<String, BTreeMap<String, Value>>,
    /// All other top-level keys (description, metrics, checks, ...), untouched and in file order.
    pub rest: Mapping,
}

/// The varying part of a study. Empty parts are absent: with all three empty the study is the
/// base alone.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Sweep {
    /// Explicit labelled override sets (outermost loop).
    pub cases: Vec<CaseOverride>,
    /// Cartesian product over paths, in file order; the last path varies fastest.
    pub grid: Vec<(String, Vec<Value>)>,
    /// Lists varied together (row `i` takes element `i` of each list); all of the same length.
    pub zip: Vec<(String, Vec<Value>)>,
}

/// One entry of `sweep.cases`.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseOverride {
    pub label: String,
    /// Dotted path → value, in file order.
    pub set: Vec<(String, Value)>,
}

/// One concrete case produced by [`expand`].
#[derive(Debug, Clone, PartialEq)]
pub struct ExpandedCase {
    /// Unique, stable, filesystem-safe name (label, then `key=value` pieces, joined by `_`).
    pub id: String,
    pub label: Option<String>,
    /// The sweep overrides of this case (case set, then grid, then zip), for summary columns.
    /// Profile overrides are common to all cases and not listed.
    pub parameters: Vec<(String, Value)>,
    /// The base with the profile and this case's overrides applied.
    pub config: Value,
}

/// An error in a study file; `Display` starts with the file name.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepError {
    pub file: String,
    /// Boxed to keep `Result<_, SweepError>` small.
    pub kind: Box<SweepErrorKind>,
}

/// What went wrong. `key` fields are key paths in the study file, e.g. `sweep.grid.fracture.zetta`.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepErrorKind {
    /// YAML syntax or structure error (unknown or missing field, wrong type) from serde_yaml.
    Parse {
        message: String,
        line: Option<usize>,
        column: Option<usize>,
    },
    /// A key that is not a valid dotted path.
    BadPath { key: String, reason: String },
    /// An override of a path that the base does not have.
    UnknownPath {
        key: String,
        path: String,
        entry: String,
        value: Value,
        suggestion: Option<String>,
    },
    /// `sweep.zip` lists of different lengths, in file order.
    ZipLength { lengths: Vec<(String, usize)> },
    /// A grid or zip list without values.
    EmptyList { key: String },
    /// A case label that is empty or has no filesystem-safe character.
    BadLabel { key: String, label: String },
    /// Two cases with the same label.
    DuplicateLabel { key: String, label: String, first: String },
    /// Two overrides of the same (or nested) path from different sweep parts or in one set.
    Conflict { first: String, second: String },
    /// `expand` asked for a profile the study does not define.
    UnknownProfile { name: String, available: Vec<String> },
    /// Two cases whose ids coincide after sanitising.
    DuplicateId { id: String, first: String, second: String },
    /// The sweep expands to more than [`MAX_CASES`] cases (`count` is `None` on overflow).
    TooManyCases { count: Option<usize> },
    /// Two swept keys would share one summary column (see [`column_key`]).
    SameColumn {
        first: String,
        second: String,
        column: String,
    },
}

impl SweepError {
    fn new(file: &str, kind: SweepErrorKind) -> Self {
        SweepError {
            file: file.to_owned(),
            kind: Box::new(kind),
        }
    }
}

impl fmt::Display for SweepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = &self.file;
        match &*self.kind {
            SweepErrorKind::Parse {
                message,
                line: Some(l),
                column: Some(c),
            } => {
                write!(f, "{file}:{l}:{c}: {message}")
            }
            SweepErrorKind::Parse { message, .. } => write!(f, "{file}: {message}"),
            SweepErrorKind::BadPath { key, reason } => write!(f, "{file}: {key}: invalid path: {reason}"),
            SweepErrorKind::UnknownPath {
                key,
                path,
                entry,
                value,
                suggestion,
            } => {
                write!(
                    f,
                    "{file}: {key}: {entry} sets `{path}` = {}, but the base has no `{path}`",
                    show(value)
                )?;
                match suggestion {
                    Some(s) => write!(f, "; did you mean `{s}`?"),
                    None => write!(f, " (no similar path)"),
                }
            }
            SweepErrorKind::ZipLength { lengths } => {
                let list: Vec<String> = lengths.iter().map(|(k, n)| format!("`{k}` has {n}")).collect();
                write!(
                    f,
                    "{file}: sweep.zip: lists must have the same length, but {}",
                    list.join(", ")
                )
            }
            SweepErrorKind::EmptyList { key } => write!(f, "{file}: {key}: empty list (give at least one value)"),
            SweepErrorKind::BadLabel { key, label } => {
                write!(
                    f,
                    "{file}: {key}: label {label:?} has no letter, digit, `.`, `_`, `+` or `-`"
                )
            }
            SweepErrorKind::DuplicateLabel { key, label, first } => {
                write!(
                    f,
                    "{file}: {key}: duplicate case label {label:?} (already used by {first})"
                )
            }
            SweepErrorKind::Conflict { first, second } => write!(
                f,
                "{file}: {second}: overrides the same path as {first}; set each path in one place only"
            ),
            SweepErrorKind::UnknownProfile { name, available } if available.is_empty() => {
                write!(
                    f,
                    "{file}: profiles: unknown profile `{name}` (the study defines no profiles)"
                )
            }
            SweepErrorKind::UnknownProfile { name, available } => write!(
                f,
                "{file}: profiles: unknown profile `{name}`; available: {}",
                available.join(", ")
            ),
            SweepErrorKind::DuplicateId { id, first, second } => write!(
                f,
                "{file}: sweep: {first} and {second} both get id `{id}`; give them distinct labels or values"
            ),
            SweepErrorKind::SameColumn { first, second, column } => write!(
                f,
                "{file}: sweep: keys `{first}` and `{second}` would both be the summary column `{column}`; \
                 sweep only one of them"
            ),
            SweepErrorKind::TooManyCases { count } => {
                let n = count.map_or_else(|| "an overflowing number of".to_owned(), |n| n.to_string());
                write!(
                    f,
                    "{file}: sweep: expands to {n} cases, more than the limit of {MAX_CASES}"
                )
            }
        }
    }
}

impl std::error::Error for SweepError {}

/// A mapping read in file order (serde's maps would sort or lose it).
struct Ordered<T>(Vec<(String, T)>);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Ordered<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = Ordered<T>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a mapping of dotted paths")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let mut out = Vec::new();
                while let Some(entry) = map.next_entry::<String, T>()? {
                    out.push(entry);
                }
                Ok(Ordered(out))
            }
        }
        d.deserialize_map(V(PhantomData))
    }
}

#[derive(Deserialize)]
struct RawStudy {
    #[serde(deserialize_with = "scalar_string")]
    name: String,
    base: Mapping,
    #[serde(default)]
    sweep: Option<RawSweep>,
    #[serde(default)]
    profiles: Option<BTreeMap<String, BTreeMap<String, Value>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    #[serde(default, deserialize_with = "non_empty_cases")]
    cases: Vec<RawCase>,
    #[serde(default)]
    grid: Option<Ordered<Vec<Value>>>,
    #[serde(default)]
    zip: Option<Ordered<Vec<Value>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCase {
    #[serde(deserialize_with = "scalar_string")]
    label: String,
    #[serde(default)]
    set: Option<Ordered<Value>>,
}

/// Accepts any scalar (`label: 3` is as good as `label: "3"`).
fn scalar_string<'de, D: Deserializer<'de>>(d: D) -> Result<String, D::Error> {
    match Value::deserialize(d)? {
        v @ (Value::String(_) | Value::Number(_) | Value::Bool(_)) => Ok(text(&v)),
        _ => Err(de::Error::custom("expected a string")),
    }
}

/// `cases: []` is rejected rather than silently meaning "the base only".
fn non_empty_cases<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<RawCase>, D::Error> {
    match Option::<Vec<RawCase>>::deserialize(d)? {
        Some(v) if v.is_empty() => Err(de::Error::custom("`cases` is an empty list; remove it or add a case")),
        v => Ok(v.unwrap_or_default()),
    }
}

fn parse_error(file: &str, e: serde_yaml::Error) -> SweepError {
    let loc = e.location();
    let mut message = e.to_string();
    if let Some(l) = &loc {
        // The location goes in front, as `file:line:column:`; drop serde_yaml's own copy.
        let suffix = format!(" at line {} column {}", l.line(), l.column());
        if let Some(stripped) = message.strip_suffix(&suffix) {
            message = stripped.to_owned();
        }
    }
    SweepError::new(
        file,
        SweepErrorKind::Parse {
            message,
            line: loc.as_ref().map(|l| l.line()),
            column: loc.as_ref().map(|l| l.column()),
        },
    )
}

/// Parses a study file. `name` and `base` (a mapping) are required; unknown keys inside `sweep`
/// and its case entries are rejected; other top-level keys go to [`Study::rest`]. Syntax and
/// structure errors carry serde_yaml's line and column; the base-independent sweep checks
/// (labels, empty lists, zip lengths, conflicts) run here too.
pub fn parse_study(file: &str, text: &str) -> Result<Study, SweepError> {
    // First as a plain tree: reports syntax errors and duplicate keys, and yields `rest`.
    let tree: Value = serde_yaml::from_str(text).map_err(|e| parse_error(file, e))?;
    let raw: RawStudy = serde_yaml::from_str(text).map_err(|e| parse_error(file, e))?;
    let rest = match tree {
        Value::Mapping(m) => m
            .into_iter()
            .filter(|(k, _)| !matches!(k.as_str(), Some("name" | "base" | "sweep" | "profiles")))
            .collect(),
        _ => Mapping::new(),
    };
    let sweep = raw.sweep.map_or_else(Sweep::default, |s| Sweep {
        cases: s
            .cases
            .into_iter()
            .map(|c| CaseOverride {
                label: c.label,
                set: c.set.map_or_else(Vec::new, |o| o.0),
            })
            .collect(),
        grid: s.grid.map_or_else(Vec::new, |o| o.0),
        zip: s.zip.map_or_else(Vec::new, |o| o.0),
    });
    let study = Study {
        name: raw.name,
        base: Value::Mapping(raw.base),
        sweep,
        profiles: raw.profiles.unwrap_or_default(),
        rest,
    };
    check_sweep(&study.sweep, file)?;
    Ok(study)
}

/// A value as shown in messages (strings quoted, so `"3 MPa"` and `3` differ).
fn show(v: &Value) -> String {
    match v {
        Value::String(s) => format!("{s:?}"),
        _ => text(v),
    }
}

/// Which part of the sweep an override belongs to; overrides from different cases never conflict.
#[derive(Clone, Copy, PartialEq)]
enum Part {
    Case(usize),
    Grid,
    Zip,
}

/// Reports the first pair of overrides whose paths are equal or nested (one a prefix of the
/// other), since then the result would depend on the order of application.
fn check_overlaps(file: &str, entries: &[(Part, String, Vec<Seg>)]) -> Result<(), SweepError> {
    for (i, (pa, ka, sa)) in entries.iter().enumerate() {
        for (pb, kb, sb) in &entries[i + 1..] {
            let different_cases = matches!((pa, pb), (Part::Case(a), Part::Case(b)) if a != b);
            let n = sa.len().min(sb.len());
            if !different_cases && sa[..n] == sb[..n] {
                return Err(SweepError::new(
                    file,
                    SweepErrorKind::Conflict {
                        first: ka.clone(),
                        second: kb.clone(),
                    },
                ));
            }
        }
    }
    Ok(())
}

fn segs_of(file: &str, key: &str, path: &str) -> Result<Vec<Seg>, SweepError> {
    parse_path(path).map_err(|reason| {
        SweepError::new(
            file,
            SweepErrorKind::BadPath {
                key: key.to_owned(),
                reason,
            },
        )
    })
}

fn case_key(i: usize) -> String {
    format!("sweep.cases[{i}]")
}

/// Base-independent checks of a sweep: path syntax, labels, empty lists, zip lengths, conflicts.
fn check_sweep(sweep: &Sweep, file: &str) -> Result<(), SweepError> {
    let err = |kind| Err(SweepError::new(file, kind));
    let mut entries = Vec::new();
    let mut labels: HashMap<&str, usize> = HashMap::new();
    for (i, case) in sweep.cases.iter().enumerate() {
        let key = format!("{}.label", case_key(i));
        if sanitize_name(&case.label).is_empty() {
            return err(SweepErrorKind::BadLabel {
                key,
                label: case.label.clone(),
            });
        }
        if let Some(&first) = labels.get(case.label.as_str()) {
            return err(SweepErrorKind::DuplicateLabel {
                key,
                label: case.label.clone(),
                first: case_key(first),
            });
        }
        labels.insert(&case.label, i);
        for (path, _) in &case.set {
            let key = format!("{}.set.{path}", case_key(i));
            entries.push((Part::Case(i), key.clone(), segs_of(file, &key, path)?));
        }
    }
    for (part, name, lists) in [(Part::Grid, "grid", &sweep.grid), (Part::Zip, "zip", &sweep.zip)] {
        for (path, values) in lists {
            let key = format!("sweep.{name}.{path}");
            entries.push((part, key.clone(), segs_of(file, &key, path)?));
            if values.is_empty() {
                return err(SweepErrorKind::EmptyList { key });
            }
        }
    }
    if sweep.zip.iter().any(|(_, v)| v.len() != sweep.zip[0].1.len()) {
        let lengths = sweep.zip.iter().map(|(k, v)| (k.clone(), v.len())).collect();
        return err(SweepErrorKind::ZipLength { lengths });
    }
    check_overlaps(file, &entries)
}

/// The error for an override of a path missing from `config`, with the nearest existing path.
fn unknown_path(config: &Value, file: &str, key: &str, entry: &str, path: &str, value: &Value) -> SweepError {
    let candidates = all_paths(config);
    let kind = SweepErrorKind::UnknownPath {
        key: key.to_owned(),
        path: path.to_owned(),
        entry: entry.to_owned(),
        value: value.clone(),
        suggestion: nearest(candidates.iter().map(String::as_str), path).map(str::to_owned),
    };
    SweepError::new(file, kind)
}

/// Checks that the override `path` (from study key `key`, described as `entry`) exists in `config`.
fn require(config: &Value, file: &str, key: &str, entry: &str, path: &str, value: &Value) -> Result<(), SweepError> {
    segs_of(file, key, path)?;
    match get_path(config, path) {
        Some(_) => Ok(()),
        None => Err(unknown_path(config, file, key, entry, path, value)),
    }
}

/// Sets `path` in `config` after [`require`]-ing it.
fn apply(config: &mut Value, file: &str, key: &str, entry: &str, path: &str, value: &Value) -> Result<(), SweepError> {
    require(config, file, key, entry, path, value)?;
    set_path(config, path, value.clone()).map_err(|_| unknown_path(config, file, key, entry, path, value))
}

/// Applies the overrides of profile `name` (which the study defines) to `base`: each must
/// address an existing path, and no two may overlap.
fn apply_profile(
    base: &mut Value,
    file: &str,
    name: &str,
    overrides: &BTreeMap<String, Value>,
) -> Result<(), SweepError> {
    let entry = format!("profile `{name}`");
    let mut entries = Vec::new();
    for path in overrides.keys() {
        let key = format!("profiles.{name}.{path}");
        entries.push((Part::Grid, key.clone(), segs_of(file, &key, path)?));
    }
    check_overlaps(file, &entries)?;
    for (path, value) in overrides {
        apply(base, file, &format!("profiles.{name}.{path}"), &entry, path, value)?;
    }
    Ok(())
}

/// Expands a study into concrete cases: the base, with `profile` applied (if any), then every
/// combination cases × grid × zip rows (cases outermost, last grid key fastest, zip rows
/// innermost). All overrides must address existing paths; ids are checked to be unique.
/// Every profile's overrides are checked, not only those of `profile`, so that a typo in
/// one is found when the study loads, whichever profile is run.
pub fn expand(study: &Study, file: &str, profile: Option<&str>) -> Result<Vec<ExpandedCase>, SweepError> {
    for (name, overrides) in &study.profiles {
        apply_profile(&mut study.base.clone(), file, name, overrides)?;
    }
    let mut base = study.base.clone();
    if let Some(name) = profile {
        let Some(overrides) = study.profiles.get(name) else {
            let available = study.profiles.keys().cloned().collect();
            return Err(SweepError::new(
                file,
                SweepErrorKind::UnknownProfile {
                    name: name.to_owned(),
                    available,
                },
            ));
        };
        apply_profile(&mut base, file, name, overrides)?;
    }

    let sweep = &study.sweep;
    check_sweep(sweep, file)?;
    for (i, case) in sweep.cases.iter().enumerate() {
        let entry = format!("case `{}`", case.label);
        for (path, value) in &case.set {
            require(&base, file, &format!("{}.set.{path}", case_key(i)), &entry, path, value)?;
        }
    }
    for (name, lists) in [("grid", &sweep.grid), ("zip", &sweep.zip)] {
        for (path, values) in lists {
            require(&base, file, &format!("sweep.{name}.{path}"), name, path, &values[0])?;
        }
    }

    let grid_count = sweep.grid.iter().try_fold(1usize, |n, (_, v)| n.checked_mul(v.len()));
    let zip_rows = sweep.zip.first().map_or(1, |(_, v)| v.len());
    let total = grid_count
        .and_then(|g| g.checked_mul(zip_rows))
        .and_then(|n| n.checked_mul(sweep.cases.len().max(1)));
    if total.is_none_or(|n| n > MAX_CASES) {
        return Err(SweepError::new(file, SweepErrorKind::TooManyCases { count: total }));
    }
    let grid_count = grid_count.unwrap_or(0);

    let cases: Vec<Option<&CaseOverride>> = if sweep.cases.is_empty() {
        vec![None]
    } else {
        sweep.cases.iter().map(Some).collect()
    };
    let mut out = Vec::new();
    let mut seen: HashMap<String, usize> = HashMap::new();
    for case in cases {
        for g in 0..grid_count {
            // Mixed-radix digits of `g`, last grid key least significant (fastest).
            let mut rem = g;
            let mut picks = vec![0; sweep.grid.len()];
            for (k, (_, values)) in sweep.grid.iter().enumerate().rev() {
                picks[k] = rem % values.len();
                rem /= values.len();
            }
            for row in 0..zip_rows {
                let mut parameters = Vec::new();
                let mut pieces = Vec::new();
                if let Some(c) = case {
                    parameters.extend(c.set.iter().cloned());
                    pieces.push(sanitize_name(&c.label));
                }
                let grid = sweep.grid.iter().zip(&picks).map(|((p, v), &i)| (p, &v[i]));
                let zip = sweep.zip.iter().map(|(p, v)| (p, &v[row]));
                for (path, value) in grid.chain(zip) {
                    parameters.push((path.clone(), value.clone()));
                    pieces.push(format!("{}={}", last_segment(path), sanitize(&text(value))));
                }
                // Paths were checked above and do not overlap, so this cannot fail in practice.
                let mut config = base.clone();
                for (path, value) in &parameters {
                    apply(&mut config, file, &format!("sweep.{path}"), "sweep", path, value)?;
                }
                let id = make_id(&pieces);
                if let Some(&first) = seen.get(&id) {
                    let describe = |c: &ExpandedCase| match &c.label {
                        Some(l) => format!("case `{l}` ({})", describe_params(&c.parameters)),
                        None => format!("case ({})", describe_params(&c.parameters)),
                    };
                    let this = ExpandedCase {
                        id: id.clone(),
                        label: case.map(|c| c.label.clone()),
                        parameters,
                        config,
                    };
                    let kind = SweepErrorKind::DuplicateId {
                        id,
                        first: describe(&out[first]),
                        second: describe(&this),
                    };
                    return Err(SweepError::new(file, kind));
                }
                seen.insert(id.clone(), out.len());
                out.push(ExpandedCase {
                    id,
                    label: case.map(|c| c.label.clone()),
                    parameters,
                    config,
                });
            }
        }
    }
    // Keys sharing a column are accepted only when every case gives them the same value
    // (one spring stiffness swept on three sides): the column is then unambiguous.
    let same_everywhere = |a: &str, b: &str| {
        out.iter().all(|c| {
            let value = |p: &str| c.parameters.iter().find(|(q, _)| q == p).map(|(_, v)| v);
            value(a) == value(b)
        })
    };
    let mut columns: BTreeMap<String, &str> = BTreeMap::new();
    for (path, _) in out.iter().flat_map(|c| &c.parameters) {
        let column = column_key(path);
        match columns.get(&column) {
            Some(&first) if first != path && !same_everywhere(first, path) => {
                let kind = SweepErrorKind::SameColumn {
                    first: first.to_owned(),
                    second: path.clone(),
                    column,
                };
                return Err(SweepError::new(file, kind));
            }
            _ => {
                columns.insert(column, path);
            }
        }
    }
    Ok(out)
}

fn describe_params(params: &[(String, Value)]) -> String {
    if params.is_empty() {
        return "no overrides".into();
    }
    params
        .iter()
        .map(|(p, v)| format!("{p}={}", show(v)))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use serde_yaml::Value;

    use super::super::fixtures::{expand_err, ids, ok, parse_err, s, study, y, BASE, FILE};
    use super::*;

    #[test]
    fn no_sweep_is_single_base_case() {
        for extra in ["", "sweep:\n", "sweep: {}\n", "sweep: { grid: {}, zip: {} }\n"] {
            let cases = ok(extra);
            assert_eq!(ids(&cases), ["base"], "{extra:?}");
            assert_eq!(cases[0].label, None);
            assert!(cases[0].parameters.is_empty());
            assert_eq!(cases[0].config, study("").unwrap().base);
        }
    }

    #[test]
    fn grid_two_by_three_last_key_fastest() {
        let cases = ok(
            "sweep:\n  grid:\n    fracture.zeta: [1.0, 0.1]\n    loading.sigma_v: [\"3 MPa\", \"5 MPa\", \"7 MPa\"]\n",
        );
        assert_eq!(cases.len(), 6);
        assert_eq!(
            ids(&cases),
            [
                "zeta=1.0_sigma_v=3MPa",
                "zeta=1.0_sigma_v=5MPa",
                "zeta=1.0_sigma_v=7MPa",
                "zeta=0.1_sigma_v=3MPa",
                "zeta=0.1_sigma_v=5MPa",
                "zeta=0.1_sigma_v=7MPa",
            ]
        );
        let c = &cases[5];
        assert_eq!(
            c.parameters,
            vec![
                ("fracture.zeta".into(), y("0.1")),
                ("loading.sigma_v".into(), s("7 MPa"))
            ]
        );
        assert_eq!(get_path(&c.config, "fracture.zeta"), Some(&y("0.1")));
        assert_eq!(get_path(&c.config, "loading.sigma_v"), Some(&s("7 MPa")));
        assert_eq!(get_path(&c.config, "loading.sigma_h"), Some(&s("5 MPa")));
    }

    #[test]
    fn grid_keeps_file_order_not_sorted() {
        let cases = ok("sweep:\n  grid:\n    time.end: [\"1 s\", \"2 s\"]\n    fracture.zeta: [1.0]\n");
        assert_eq!(ids(&cases), ["end=1s_zeta=1.0", "end=2s_zeta=1.0"]);
    }

    #[test]
    fn zip_pairs_rows() {
        let cases = ok("sweep:\n  zip:\n    loading.k_n: [\"0 GPa/m\", \"60 GPa/m\"]\n    fracture.zeta: [1.0, 0.1]\n");
        assert_eq!(ids(&cases), ["k_n=0GPa-m_zeta=1.0", "k_n=60GPa-m_zeta=0.1"]);
        assert_eq!(get_path(&cases[1].config, "loading.k_n"), Some(&s("60 GPa/m")));
        assert_eq!(get_path(&cases[1].config, "fracture.zeta"), Some(&y("0.1")));
    }

    #[test]
    fn cases_times_grid_times_zip() {
        let cases = ok(r#"
sweep:
  cases:
    - { label: "3-5", set: { loading.sigma_v: "3 MPa", loading.sigma_h: "5 MPa" } }
    - { label: "7-5", set: { loading.sigma_v: "7 MPa", loading.sigma_h: "5 MPa" } }
  grid:
    fracture.zeta: [1.0, 0.1]
  zip:
    loading.k_n: ["0 GPa/m", "60 GPa/m"]
    time.end: ["1 s", "2 s"]
"#);
        assert_eq!(
            ids(&cases),
            [
                "3-5_zeta=1.0_k_n=0GPa-m_end=1s",
                "3-5_zeta=1.0_k_n=60GPa-m_end=2s",
                "3-5_zeta=0.1_k_n=0GPa-m_end=1s",
                "3-5_zeta=0.1_k_n=60GPa-m_end=2s",
                "7-5_zeta=1.0_k_n=0GPa-m_end=1s",
                "7-5_zeta=1.0_k_n=60GPa-m_end=2s",
                "7-5_zeta=0.1_k_n=0GPa-m_end=1s",
                "7-5_zeta=0.1_k_n=60GPa-m_end=2s",
            ]
        );
        let c = &cases[6];
        assert_eq!(c.label.as_deref(), Some("7-5"));
        let names: Vec<&str> = c.parameters.iter().map(|(p, _)| p.as_str()).collect();
        assert_eq!(
            names,
            [
                "loading.sigma_v",
                "loading.sigma_h",
                "fracture.zeta",
                "loading.k_n",
                "time.end"
            ]
        );
        assert_eq!(get_path(&c.config, "loading.sigma_v"), Some(&s("7 MPa")));
        assert_eq!(get_path(&c.config, "loading.k_n"), Some(&s("0 GPa/m")));
    }

    #[test]
    fn cases_times_grid_example_id() {
        let cases = ok(r#"
sweep:
  cases:
    - { label: "3-5", set: { loading.sigma_v: "3 MPa" } }
    - { label: reference }
  grid: { fracture.zeta: [1.0, 0.1] }
"#);
        assert_eq!(
            ids(&cases),
            [
                "3-5_zeta=1.0",
                "3-5_zeta=0.1",
                "reference_zeta=1.0",
                "reference_zeta=0.1"
            ]
        );
        assert_eq!(get_path(&cases[2].config, "loading.sigma_v"), Some(&s("5 MPa")));
    }

    #[test]
    fn labelled_cases_alone_use_label_as_id() {
        let cases = ok("sweep:\n  cases:\n    - { label: 3, set: { time.end: \"1 s\" } }\n    - { label: \"a b\" }\n");
        assert_eq!(ids(&cases), ["3", "ab"]);
    }

    #[test]
    fn profile_applied_before_sweep() {
        let text = format!(
            "{BASE}sweep:\n  grid: {{ fracture.zeta: [1.0, 0.1], mesh.fine_size: [\"0.5 mm\"] }}\nprofiles:\n  ci: {{ mesh.fine_size: \"1 mm\", time.end: \"1000 s\" }}\n"
        );
        let st = parse_study(FILE, &text).unwrap();
        let plain = expand(&st, FILE, None).unwrap();
        let ci = expand(&st, FILE, Some("ci")).unwrap();
        assert_eq!(ids(&plain), ids(&ci));
        for c in &ci {
            assert_eq!(get_path(&c.config, "time.end"), Some(&s("1000 s")));
            // The sweep overrides the profile for the paths it varies.
            assert_eq!(get_path(&c.config, "mesh.fine_size"), Some(&s("0.5 mm")));
            assert_eq!(get_path(&c.config, "mesh.layers"), get_path(&st.base, "mesh.layers"));
            assert_eq!(get_path(&c.config, "loading"), get_path(&st.base, "loading"));
        }
        assert_eq!(get_path(&plain[0].config, "time.end"), Some(&s("4000 s")));
        // Profile values are not sweep parameters.
        assert!(ci[0].parameters.iter().all(|(p, _)| p != "time.end"));
        // Only the addressed leaf changed.
        let mut expected = plain[1].config.clone();
        set_path(&mut expected, "time.end", s("1000 s")).unwrap();
        assert_eq!(ci[1].config, expected);
    }

    #[test]
    fn unknown_profile_lists_available() {
        let text = format!("{BASE}profiles:\n  ci: {{ time.end: \"1 s\" }}\n  full: {{}}\n");
        let st = parse_study(FILE, &text).unwrap();
        let e = expand(&st, FILE, Some("cj")).unwrap_err().to_string();
        assert!(
            e.contains("study.yaml") && e.contains("`cj`") && e.contains("available: ci, full"),
            "{e}"
        );
        let e = expand(&study("").unwrap(), FILE, Some("ci")).unwrap_err().to_string();
        assert!(e.contains("defines no profiles"), "{e}");
    }

    /// A typo in a profile is found whichever profile is run, and without one.
    #[test]
    fn every_profile_is_checked_at_load() {
        let text = format!("{BASE}profiles:\n  ci: {{ time.end: \"1 s\" }}\n  full: {{ mesh.fine_sise: \"1 mm\" }}\n");
        let study = parse_study(FILE, &text).unwrap();
        for profile in [None, Some("ci"), Some("full")] {
            let e = expand(&study, FILE, profile).unwrap_err().to_string();
            assert!(
                e.contains("profiles.full.mesh.fine_sise") && e.contains("did you mean `mesh.fine_size`?"),
                "{profile:?}: {e}"
            );
        }
        let fixed = text.replace("fine_sise", "fine_size");
        assert!(expand(&parse_study(FILE, &fixed).unwrap(), FILE, Some("ci")).is_ok());
    }

    #[test]
    fn profile_typo_suggests() {
        let text = format!("{BASE}profiles:\n  ci: {{ mesh.fine_sise: \"1 mm\" }}\n");
        let e = expand(&parse_study(FILE, &text).unwrap(), FILE, Some("ci"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("profiles.ci.mesh.fine_sise"), "{e}");
        assert!(
            e.contains("profile `ci`") && e.contains("did you mean `mesh.fine_size`?"),
            "{e}"
        );
    }

    #[test]
    fn case_typo_names_path_entry_value_and_suggestion() {
        let e = expand_err("sweep:\n  cases:\n    - { label: \"3-5\", set: { loading.sigma_vv: \"3 MPa\" } }\n");
        assert!(e.starts_with("study.yaml: sweep.cases[0].set.loading.sigma_vv:"), "{e}");
        assert!(e.contains("case `3-5`") && e.contains("\"3 MPa\""), "{e}");
        assert!(e.contains("did you mean `loading.sigma_v`?"), "{e}");
    }

    #[test]
    fn grid_and_zip_typos_suggest() {
        let e = expand_err("sweep:\n  grid: { fracture.zetta: [1.0] }\n");
        assert!(
            e.contains("sweep.grid.fracture.zetta") && e.contains("did you mean `fracture.zeta`?"),
            "{e}"
        );
        let e = expand_err("sweep:\n  zip: { loading.k_nn: [\"1 GPa/m\"] }\n");
        assert!(
            e.contains("sweep.zip.loading.k_nn") && e.contains("did you mean `loading.k_n`?"),
            "{e}"
        );
        let e = expand_err("sweep:\n  zip: { label_hint: [a] }\n");
        assert!(
            e.contains("sweep.zip.label_hint") && e.contains("no similar path"),
            "{e}"
        );
        let e = expand_err("sweep:\n  grid: { \"mesh.layers[3]\": [1] }\n");
        assert!(
            e.contains("sweep.grid.mesh.layers[3]") && e.contains("did you mean `mesh.layers["),
            "{e}"
        );
    }

    #[test]
    fn typed_error_fields() {
        let st = study("sweep:\n  grid: { fracture.zetta: [2] }\n").unwrap();
        let e = expand(&st, FILE, None).unwrap_err();
        assert_eq!(e.file, FILE);
        match *e.kind {
            SweepErrorKind::UnknownPath {
                key,
                path,
                suggestion,
                value,
                ..
            } => {
                assert_eq!(key, "sweep.grid.fracture.zetta");
                assert_eq!(path, "fracture.zetta");
                assert_eq!(suggestion.as_deref(), Some("fracture.zeta"));
                assert_eq!(value, y("2"));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn zip_length_mismatch_names_keys_and_lengths() {
        let e = study("sweep:\n  zip:\n    loading.k_n: [a, b]\n    fracture.zeta: [1, 2, 3]\n").unwrap_err();
        assert_eq!(
            *e.kind,
            SweepErrorKind::ZipLength {
                lengths: vec![("loading.k_n".into(), 2), ("fracture.zeta".into(), 3)]
            }
        );
        let m = e.to_string();
        assert!(m.contains("sweep.zip") && m.contains("`loading.k_n` has 2") && m.contains("`fracture.zeta` has 3"));
    }

    #[test]
    fn empty_lists_rejected() {
        let m = study("sweep:\n  grid: { fracture.zeta: [] }\n")
            .unwrap_err()
            .to_string();
        assert!(
            m.contains("sweep.grid.fracture.zeta") && m.contains("empty list"),
            "{m}"
        );
        let m = study("sweep:\n  zip: { fracture.zeta: [] }\n").unwrap_err().to_string();
        assert!(m.contains("sweep.zip.fracture.zeta") && m.contains("empty list"), "{m}");
        let e = study("sweep:\n  cases: []\n").unwrap_err();
        assert!(matches!(*e.kind, SweepErrorKind::Parse { line: Some(_), .. }), "{e:?}");
        assert!(e.to_string().contains("empty list"), "{e}");
    }

    #[test]
    fn duplicate_label_rejected() {
        let m = study("sweep:\n  cases:\n    - { label: a }\n    - { label: b }\n    - { label: a }\n")
            .unwrap_err()
            .to_string();
        assert!(
            m.contains("sweep.cases[2].label") && m.contains("\"a\"") && m.contains("sweep.cases[0]"),
            "{m}"
        );
        let m = study("sweep:\n  cases:\n    - { label: \"//\" }\n")
            .unwrap_err()
            .to_string();
        assert!(m.contains("sweep.cases[0].label"), "{m}");
    }

    #[test]
    fn same_path_in_two_parts_names_both() {
        let m =
            study("sweep:\n  cases:\n    - { label: a, set: { fracture.zeta: 2 } }\n  grid: { fracture.zeta: [1] }\n")
                .unwrap_err()
                .to_string();
        assert!(
            m.contains("sweep.cases[0].set.fracture.zeta") && m.contains("sweep.grid.fracture.zeta"),
            "{m}"
        );
        let m = study("sweep:\n  grid: { time.end: [\"1 s\"] }\n  zip: { time.end: [\"2 s\"] }\n")
            .unwrap_err()
            .to_string();
        assert!(
            m.contains("sweep.grid.time.end") && m.contains("sweep.zip.time.end"),
            "{m}"
        );
        // Nested paths overlap too: the result would depend on the order of application.
        let m = study("sweep:\n  grid: { loading: [{}] }\n  zip: { loading.k_n: [a] }\n")
            .unwrap_err()
            .to_string();
        assert!(
            m.contains("sweep.grid.loading") && m.contains("sweep.zip.loading.k_n"),
            "{m}"
        );
        // Different cases may of course set the same path.
        assert_eq!(
            ok("sweep:\n  cases:\n    - { label: a, set: { time.end: \"1 s\" } }\n    - { label: b, set: { time.end: \"2 s\" } }\n")
                .len(),
            2
        );
    }

    #[test]
    fn parse_errors_carry_line_and_column() {
        let e = parse_err("name: x\nbase:\n  a: [1, 2\n");
        match &*e.kind {
            SweepErrorKind::Parse {
                line: Some(l),
                column: Some(_),
                ..
            } => assert!(*l >= 3, "{e}"),
            other => panic!("{other:?}"),
        }
        assert!(e.to_string().starts_with("study.yaml:"), "{e}");

        let e = parse_err("name: x\nbase: {a: 1}\nsweep:\n  grids: {}\n");
        let m = e.to_string();
        assert!(m.starts_with("study.yaml:4:3:") && m.contains("grids"), "{m}");

        let e = parse_err("name: x\nbase: {a: 1}\nsweep:\n  cases:\n    - { label: a, sett: {} }\n");
        let m = e.to_string();
        assert!(
            m.starts_with("study.yaml:5:") && m.contains("sweep.cases[0]") && m.contains("sett"),
            "{m}"
        );

        let m = parse_err("name: x\nbase: {a: 1, a: 2}\n").to_string();
        assert!(m.starts_with("study.yaml:2:") && m.contains("duplicate"), "{m}");

        let m = parse_err("name: x\nbase: {a: 1}\nsweep:\n  grid: { a: 3 }\n").to_string();
        assert!(m.starts_with("study.yaml:4:") && m.contains("sweep.grid.a"), "{m}");

        let e = parse_err("base: {a: 1}\n");
        assert!(
            matches!(
                *e.kind,
                SweepErrorKind::Parse {
                    line: Some(1),
                    column: Some(1),
                    ..
                }
            ),
            "{e:?}"
        );
        assert!(e.to_string().contains("missing field `name`"), "{e}");
        assert!(parse_err("name: x\n").to_string().contains("missing field `base`"));
        assert!(parse_err("name: x\nbase: 3\n").to_string().contains("base"));
    }

    #[test]
    fn rest_keeps_other_top_level_keys_in_order() {
        let text = format!("{BASE}metrics: [a]\nchecks: {{ c: 1 }}\nsweep: {{}}\n");
        let st = parse_study(FILE, &text).unwrap();
        let keys: Vec<&str> = st.rest.keys().filter_map(Value::as_str).collect();
        assert_eq!(keys, ["description", "metrics", "checks"]);
        assert_eq!(st.name, "water_anisotropic_rfc");
    }

    #[test]
    fn swept_keys_sharing_a_column_are_rejected_unless_equal_and_indexed_ones_are_told_apart() {
        let base = "base:\n  left: { flow: 1 }\n  right: { flow: 2 }\n  y: [{ length: 1 }, { length: 2 }]\n";
        let sweep =
            "sweep:\n  cases:\n    - { label: a, set: { left.flow: 3 } }\n    - { label: b, set: { right.flow: 4 } }\n";
        let st = parse_study(FILE, &format!("name: c\n{base}{sweep}")).unwrap();
        let e = expand(&st, FILE, None).unwrap_err().to_string();
        assert!(
            e.contains("`left.flow`") && e.contains("`right.flow`") && e.contains("`flow`"),
            "{e}"
        );
        // The same values on both keys in every case: one column, accepted.
        let sweep = "sweep:\n  zip:\n    left.flow: [3, 4]\n    right.flow: [3, 4]\n";
        let st = parse_study(FILE, &format!("name: c\n{base}{sweep}")).unwrap();
        let cases = expand(&st, FILE, None).unwrap();
        assert_eq!(
            cases.iter().map(|c| c.id.as_str()).collect::<Vec<_>>(),
            ["flow=3", "flow=4"]
        );
        let sweep = "sweep:\n  zip:\n    left.flow: [3, 4]\n    right.flow: [3, 5]\n";
        let st = parse_study(FILE, &format!("name: c\n{base}{sweep}")).unwrap();
        assert!(expand(&st, FILE, None).is_err());
        let sweep = "sweep:\n  cases:\n    - { label: a, set: { \"y[0].length\": 3, \"y[1].length\": 4 } }\n";
        let st = parse_study(FILE, &format!("name: c\n{base}{sweep}")).unwrap();
        assert_eq!(expand(&st, FILE, None).unwrap().len(), 1);
        assert_eq!(column_key("y[0].length"), "y0_length");
        assert_eq!(column_key("mesh.y[1].length"), "y1_length");
        assert_eq!(column_key("initial.sigma_v"), "sigma_v");
    }

    #[test]
    fn too_many_cases_rejected() {
        let keys: String = (0..17).map(|i| format!("    k{i}: [1, 2]\n")).collect();
        let base: String = (0..17).map(|i| format!("  k{i}: 0\n")).collect();
        let st = parse_study(FILE, &format!("name: big\nbase:\n{base}sweep:\n  grid:\n{keys}")).unwrap();
        let e = expand(&st, FILE, None).unwrap_err();
        assert_eq!(*e.kind, SweepErrorKind::TooManyCases { count: Some(1 << 17) });
    }
}
