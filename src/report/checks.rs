//! Declarative trend checks on the summary table of a parameter study (one row per case), so that a study
//! file can state the physics it expects ("the first peak steps with σ0", "the fracture gets shorter") and
//! every run verifies it.
//!
//! The summary must hold a column `case` (case id). `status` ("ok" for successful cases) and `label`
//! are optional: without `status` every case counts as ok, without `label` cases are addressed by id only.
//! Time-series checks read per-case frames (keyed by case id) with a time column `t_s`.
//!
//! Selection, common to all kinds: `cases: [..]` (case ids or labels) and `where: {column: value}`
//! (equality; numbers compare numerically, so `where: {kn: 480}` matches `480.0` and `"480"`).
//! Cases whose status is not `ok` are excluded from every check (and named in its result). A check
//! never passes vacuously: fewer than 2 usable cases (1 for `bounds`/`equals`) is a failing result.
//! Rows whose needed values are null/NaN are skipped and named, they do not count as usable.
//!
//! Errors ([`CheckError`]) are reserved for malformed configurations: unknown columns or cases,
//! non-numeric columns used as numbers, bad expressions, contradictory bounds. A violated trend is a
//! failing [`CheckResult`].

use std::collections::{BTreeMap, HashMap};
use std::fmt;

use polars::prelude::*;
use serde::Deserialize;

use crate::report::table::{cells, fmt_num, strings, text_table, Cell};

/// The `checks:` section of a study file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChecksConfig {
    pub checks: Vec<Check>,
}

/// A scalar from the YAML (`where` values and `equals` targets).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Scalar {
    Bool(bool),
    Num(f64),
    Str(String),
}

impl fmt::Display for Scalar {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Scalar::Bool(b) => write!(f, "{b}"),
            Scalar::Num(x) => write!(f, "{}", fmt_num(*x)),
            Scalar::Str(s) => write!(f, "{s}"),
        }
    }
}

/// Direction of a strict monotonic trend.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    Increasing,
    Decreasing,
}

/// One declarative check, tagged by `kind` in the YAML. Every kind also takes the optional selection
/// keys `cases` and `where` (see the module docs).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Check {
    /// Sorted by `x`, the slope Δy/Δx between every pair of consecutive cases lies in
    /// `expected ± tolerance` (inclusive). Two cases with the same `x` fail (the slope is undefined).
    Slope {
        name: String,
        x: String,
        y: String,
        expected: f64,
        tolerance: f64,
        #[serde(default)]
        cases: Option<Vec<String>>,
        #[serde(default, rename = "where")]
        filter: BTreeMap<String, Scalar>,
    },
    /// Sorted by `x`, `y` is strictly increasing/decreasing between consecutive cases (equal `x` fails).
    Monotonic {
        name: String,
        x: String,
        y: String,
        direction: Direction,
        #[serde(default)]
        cases: Option<Vec<String>>,
        #[serde(default, rename = "where")]
        filter: BTreeMap<String, Scalar>,
    },
    /// Per case, the arithmetic expression `expr` (column names, numbers, `+ - * /`, unary minus,
    /// parentheses; names that are not identifiers go in backticks) lies in `[min, max]`; at least one
    /// bound is required. One result per case.
    Bounds {
        name: String,
        expr: String,
        #[serde(default)]
        min: Option<f64>,
        #[serde(default)]
        max: Option<f64>,
        #[serde(default)]
        cases: Option<Vec<String>>,
        #[serde(default, rename = "where")]
        filter: BTreeMap<String, Scalar>,
    },
    /// Per case, `column` equals `value`. One result per case.
    Equals {
        name: String,
        column: String,
        value: Scalar,
        #[serde(default)]
        cases: Option<Vec<String>>,
        #[serde(default, rename = "where")]
        filter: BTreeMap<String, Scalar>,
    },
    /// Time series `series` of case `higher` is `>=` that of case `lower` (minus `tolerance`, default 0)
    /// at every time of `higher` in `[from, to]` (default: all) that lies within the time range of `lower`;
    /// `lower` is interpolated linearly onto those times. `higher`/`lower` are case ids or labels and
    /// must each match exactly one selected case. At least 2 common times are required.
    ///
    /// With `monotone: true` the series must be non-decreasing (as the largest d and the
    /// fracture length are, the phase field being irreversible) and nothing is interpolated:
    /// between two samples such a series is only known to lie between their values, so the
    /// check compares `higher` with the last sample of `lower` at or before each of its
    /// times, and `lower` with the first sample of `higher` at or after each of its times.
    /// It fails where the samples prove `higher` below `lower`, not where a straight line
    /// drawn across an onset in one case happens to pass the other.
    Ordering {
        name: String,
        series: String,
        higher: String,
        lower: String,
        #[serde(default)]
        from: Option<f64>,
        #[serde(default)]
        to: Option<f64>,
        #[serde(default)]
        tolerance: f64,
        #[serde(default)]
        monotone: bool,
        #[serde(default)]
        cases: Option<Vec<String>>,
        #[serde(default, rename = "where")]
        filter: BTreeMap<String, Scalar>,
    },
}

impl Check {
    /// The check's name.
    pub fn name(&self) -> &str {
        match self {
            Check::Slope { name, .. }
            | Check::Monotonic { name, .. }
            | Check::Bounds { name, .. }
            | Check::Equals { name, .. }
            | Check::Ordering { name, .. } => name,
        }
    }

    fn selection(&self) -> (Option<&[String]>, &BTreeMap<String, Scalar>) {
        match self {
            Check::Slope { cases, filter, .. }
            | Check::Monotonic { cases, filter, .. }
            | Check::Bounds { cases, filter, .. }
            | Check::Equals { cases, filter, .. }
            | Check::Ordering { cases, filter, .. } => (cases.as_deref(), filter),
        }
    }
}

/// Outcome of one check (or, for per-case kinds, of one case of a check).
#[derive(Debug, Clone, PartialEq)]
pub struct CheckResult {
    /// Check name.
    pub check: String,
    /// Case ids the result is based on (comma separated), `-` if none.
    pub cases: String,
    /// What was observed, plus the reason of a failure.
    pub value: String,
    /// What was required.
    pub expected: String,
    pub pass: bool,
}

/// A malformed check configuration (never a violated trend).
#[derive(Debug, Clone, PartialEq)]
pub enum CheckError {
    /// A column named by a check does not exist (in the summary, or in a case's time series).
    UnknownColumn {
        check: String,
        column: String,
        table: String,
        available: Vec<String>,
    },
    /// A column used as a number holds non-numeric values.
    NotNumeric {
        check: String,
        column: String,
        example: String,
    },
    /// A case id/label in `cases`, `higher` or `lower` matches no (selected) case.
    UnknownCase { check: String, case: String },
    /// A label in `higher`/`lower` matches several cases.
    AmbiguousCase {
        check: String,
        case: String,
        matches: Vec<String>,
    },
    /// The expression of a `bounds` check does not parse.
    Expr {
        check: String,
        expr: String,
        message: String,
    },
    /// Contradictory or missing parameters (no bounds, min > max, negative tolerance, ...).
    Invalid { check: String, message: String },
    /// The summary itself is unusable (e.g. no `case` column).
    Summary(String),
}

impl fmt::Display for CheckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CheckError::UnknownColumn {
                check,
                column,
                table,
                available,
            } => write!(
                f,
                "check '{check}': unknown column '{column}' in {table}; available columns: {}",
                available.join(", ")
            ),
            CheckError::NotNumeric { check, column, example } => {
                write!(
                    f,
                    "check '{check}': column '{column}' is not numeric (value '{example}')"
                )
            }
            CheckError::UnknownCase { check, case } => {
                write!(f, "check '{check}': no selected case has id or label '{case}'")
            }
            CheckError::AmbiguousCase { check, case, matches } => {
                write!(
                    f,
                    "check '{check}': '{case}' matches several cases: {}",
                    matches.join(", ")
                )
            }
            CheckError::Expr { check, expr, message } => {
                write!(f, "check '{check}': bad expression '{expr}': {message}")
            }
            CheckError::Invalid { check, message } => write!(f, "check '{check}': {message}"),
            CheckError::Summary(m) => write!(f, "summary table: {m}"),
        }
    }
}

impl std::error::Error for CheckError {}

/// Evaluates all checks, in order. Bounds/equals give one result per usable case (or one failing result
/// if there is none); the other kinds give one result each.
pub fn evaluate(
    checks: &[Check],
    summary: &DataFrame,
    series: &HashMap<String, DataFrame>,
) -> Result<Vec<CheckResult>, CheckError> {
    let s = Summary::new(summary)?;
    let mut out = Vec::new();
    for c in checks {
        out.extend(evaluate_one(c, &s, series)?);
    }
    Ok(out)
}

/// The results as a DataFrame with columns `check`, `cases`, `value`, `expected` (strings) and `pass` (bool).
pub fn results_frame(r: &[CheckResult]) -> DataFrame {
    let col = |f: fn(&CheckResult) -> &str| r.iter().map(|x| f(x).to_string()).collect::<Vec<_>>();
    df!(
        "check" => col(|x| &x.check),
        "cases" => col(|x| &x.cases),
        "value" => col(|x| &x.value),
        "expected" => col(|x| &x.expected),
        "pass" => r.iter().map(|x| x.pass).collect::<Vec<_>>(),
    )
    .expect("columns have equal length")
}

/// Aligned plain-text table of the results followed by a `passed/total` line (counting result rows). Long case lists are
/// shortened (the full list is in [`results_frame`]).
pub fn print_table(r: &[CheckResult]) -> String {
    const MAX_CASES: usize = 40;
    let rows: Vec<Vec<String>> = r
        .iter()
        .map(|x| {
            let cases = if x.cases.chars().count() > MAX_CASES {
                x.cases.chars().take(MAX_CASES - 1).collect::<String>() + "…"
            } else {
                x.cases.clone()
            };
            let pass = if x.pass { "PASS" } else { "FAIL" };
            vec![
                x.check.clone(),
                cases,
                x.value.clone(),
                x.expected.clone(),
                pass.to_string(),
            ]
        })
        .collect();
    let mut s = text_table(&["check", "cases", "value", "expected", "pass"], &rows);
    let passed = r.iter().filter(|x| x.pass).count();
    s += &format!("{passed}/{} passed\n", r.len());
    s
}

// ---------------------------------------------------------------------------------------------------------
// summary access and selection

struct Summary<'a> {
    df: &'a DataFrame,
    case: Vec<String>,
    label: Vec<String>,
    ok: Vec<bool>,
}

impl<'a> Summary<'a> {
    fn new(df: &'a DataFrame) -> Result<Self, CheckError> {
        let perr = |e: PolarsError| CheckError::Summary(e.to_string());
        let names = df.get_column_names_str();
        if !names.contains(&"case") {
            return Err(CheckError::Summary(format!(
                "no 'case' column; available columns: {}",
                names.join(", ")
            )));
        }
        let get = |n: &str| -> Result<Option<Vec<String>>, CheckError> {
            match df.column(n) {
                Ok(c) => Ok(Some(strings(c).map_err(perr)?)),
                Err(_) => Ok(None),
            }
        };
        let case = get("case")?.unwrap_or_default();
        let label = get("label")?.unwrap_or_else(|| vec![String::new(); case.len()]);
        let ok = match get("status")? {
            Some(s) => s.iter().map(|s| s.trim() == "ok").collect(),
            None => vec![true; case.len()],
        };
        Ok(Summary { df, case, label, ok })
    }

    fn column(&self, check: &str, name: &str) -> Result<&Column, CheckError> {
        self.df
            .column(name)
            .map_err(|_| unknown_column(check, name, "the summary", self.df))
    }

    fn numeric(&self, check: &str, name: &str) -> Result<Vec<Option<f64>>, CheckError> {
        numeric_column(check, name, self.column(check, name)?)
    }

    fn cells(&self, check: &str, name: &str) -> Result<Vec<Cell>, CheckError> {
        cells(self.column(check, name)?).map_err(|e| CheckError::Summary(e.to_string()))
    }

    /// Rows matching `r` by case id or (non-empty) label.
    fn matching(&self, r: &str, among: &[usize]) -> Vec<usize> {
        among
            .iter()
            .copied()
            .filter(|&i| self.case[i] == r || (!self.label[i].is_empty() && self.label[i] == r))
            .collect()
    }

    fn ids(&self, rows: &[usize]) -> String {
        if rows.is_empty() {
            return "-".into();
        }
        rows.iter()
            .map(|&i| self.case[i].as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

fn unknown_column(check: &str, column: &str, table: &str, df: &DataFrame) -> CheckError {
    CheckError::UnknownColumn {
        check: check.to_string(),
        column: column.to_string(),
        table: table.to_string(),
        available: df.get_column_names_str().iter().map(|s| s.to_string()).collect(),
    }
}

/// Numbers of a column: numeric types cast to f64, strings parsed (a non-empty unparsable value is an
/// error, so a text column is never silently read as "all missing"), all-null columns give nulls.
fn numeric_column(check: &str, name: &str, col: &Column) -> Result<Vec<Option<f64>>, CheckError> {
    let not_numeric = |example: String| CheckError::NotNumeric {
        check: check.into(),
        column: name.into(),
        example,
    };
    if col.dtype() == &DataType::Null {
        return Ok(vec![None; col.len()]);
    }
    let cs = cells(col).map_err(|e| CheckError::Summary(e.to_string()))?;
    let is_text = !col.dtype().is_primitive_numeric();
    cs.into_iter()
        .map(|c| match c {
            Cell::Null => Ok(None),
            Cell::Num(x) => Ok(Some(x)),
            Cell::Str(s) if is_text && col.dtype() == &DataType::String => {
                let t = s.trim();
                if t.is_empty() {
                    Ok(None)
                } else {
                    t.parse::<f64>().map(Some).map_err(|_| not_numeric(s))
                }
            }
            Cell::Str(s) => Err(not_numeric(s)),
        })
        .collect()
}

fn approx_eq(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// Equality of a table cell and a YAML scalar; numbers compare numerically (1e-9 relative), also
/// against text that parses as a number; booleans match `true`/`false` (any case) or 1/0.
fn cell_matches(cell: &Cell, want: &Scalar) -> bool {
    let parse = |s: &str| s.trim().parse::<f64>().ok();
    match (cell, want) {
        (Cell::Null, _) => false,
        (Cell::Num(x), Scalar::Num(y)) => approx_eq(*x, *y),
        (Cell::Num(x), Scalar::Str(s)) => parse(s).is_some_and(|y| approx_eq(*x, y)),
        (Cell::Num(x), Scalar::Bool(b)) => *x == if *b { 1.0 } else { 0.0 },
        (Cell::Str(s), Scalar::Str(w)) => s == w,
        (Cell::Str(s), Scalar::Num(y)) => parse(s).is_some_and(|x| approx_eq(x, *y)),
        (Cell::Str(s), Scalar::Bool(b)) => s.trim().eq_ignore_ascii_case(if *b { "true" } else { "false" }),
    }
}

/// Rows selected by `cases`/`where`, split into usable (status ok) and excluded (failed) ones.
struct Selection {
    usable: Vec<usize>,
    failed: Vec<usize>,
}

fn select(s: &Summary, check: &Check) -> Result<Selection, CheckError> {
    let name = check.name();
    let (cases, filter) = check.selection();
    let n = s.case.len();
    let mut keep = vec![true; n];
    if let Some(list) = cases {
        let all: Vec<usize> = (0..n).collect();
        keep = vec![false; n];
        for r in list {
            let hits = s.matching(r, &all);
            if hits.is_empty() {
                return Err(CheckError::UnknownCase {
                    check: name.into(),
                    case: r.clone(),
                });
            }
            for i in hits {
                keep[i] = true;
            }
        }
    }
    for (col, want) in filter {
        let cs = s.cells(name, col)?;
        for (k, c) in keep.iter_mut().zip(&cs) {
            *k &= cell_matches(c, want);
        }
    }
    let rows = (0..n).filter(|&i| keep[i]);
    let (usable, failed) = rows.partition(|&i| s.ok[i]);
    Ok(Selection { usable, failed })
}

/// Trailing note naming excluded failed cases and other skipped rows.
fn note(s: &Summary, failed: &[usize], skipped: Option<(&str, &[usize])>) -> String {
    let mut parts = Vec::new();
    if !failed.is_empty() {
        parts.push(format!("excluded failed: {}", s.ids(failed)));
    }
    if let Some((why, rows)) = skipped.filter(|(_, r)| !r.is_empty()) {
        parts.push(format!("skipped, {why}: {}", s.ids(rows)));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!(" ({})", parts.join("; "))
    }
}

fn too_few(check: &str, s: &Summary, used: &[usize], need: usize, expected: String, note: String) -> CheckResult {
    let n = used.len();
    let what = if n == 1 { "case" } else { "cases" };
    CheckResult {
        check: check.into(),
        cases: s.ids(used),
        value: format!("only {n} usable {what}, needs at least {need}{note}"),
        expected,
        pass: false,
    }
}

fn list(v: impl IntoIterator<Item = f64>) -> String {
    let v: Vec<f64> = v.into_iter().collect();
    const MAX: usize = 8;
    if v.len() <= MAX {
        v.iter().map(|&x| fmt_num(x)).collect::<Vec<_>>().join(", ")
    } else {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        format!("{} values in [{}, {}]", v.len(), fmt_num(lo), fmt_num(hi))
    }
}

// ---------------------------------------------------------------------------------------------------------
// evaluation

fn evaluate_one(
    check: &Check,
    s: &Summary,
    series: &HashMap<String, DataFrame>,
) -> Result<Vec<CheckResult>, CheckError> {
    let name = check.name();
    let sel = select(s, check)?;
    let invalid = |message: String| CheckError::Invalid {
        check: name.into(),
        message,
    };
    match check {
        Check::Slope {
            x,
            y,
            expected,
            tolerance,
            ..
        } => {
            if tolerance.is_nan() || *tolerance < 0.0 || !expected.is_finite() {
                return Err(invalid(format!(
                    "needs finite expected and tolerance >= 0, got {expected} ± {tolerance}"
                )));
            }
            let exp = format!("slope d{y}/d{x} = {} ± {}", fmt_num(*expected), fmt_num(*tolerance));
            let slack = 1e-12 * (1.0 + expected.abs());
            let r = trend(
                s,
                name,
                (x, y),
                &sel,
                exp,
                |pts| {
                    let k = pts
                        .windows(2)
                        .filter(|w| w[1].0 != w[0].0)
                        .map(|w| (w[1].1 - w[0].1) / (w[1].0 - w[0].0));
                    format!("slopes {}", list(k))
                },
                |(x0, y0), (x1, y1)| {
                    let k = (y1 - y0) / (x1 - x0);
                    let within = (k - expected).abs() <= tolerance + slack;
                    (!within).then(|| format!("slope {}", fmt_num(k)))
                },
            )?;
            Ok(vec![r])
        }
        Check::Monotonic { x, y, direction, .. } => {
            let word = match direction {
                Direction::Increasing => "increasing",
                Direction::Decreasing => "decreasing",
            };
            let exp = format!("{y} strictly {word} in {x}");
            let r = trend(
                s,
                name,
                (x, y),
                &sel,
                exp,
                |pts| format!("{y}: {}", list(pts.iter().map(|p| p.1))),
                |(_, y0), (_, y1)| {
                    let ok = match direction {
                        Direction::Increasing => y1 > y0,
                        Direction::Decreasing => y1 < y0,
                    };
                    (!ok).then(|| format!("not {word} ({} → {})", fmt_num(y0), fmt_num(y1)))
                },
            )?;
            Ok(vec![r])
        }
        Check::Bounds { expr, min, max, .. } => {
            let exp = match (min, max) {
                (Some(a), Some(b)) if a > b => {
                    return Err(invalid(format!("min {} > max {}", fmt_num(*a), fmt_num(*b))));
                }
                (Some(a), Some(b)) => format!("{expr} in [{}, {}]", fmt_num(*a), fmt_num(*b)),
                (Some(a), None) => format!("{expr} ≥ {}", fmt_num(*a)),
                (None, Some(b)) => format!("{expr} ≤ {}", fmt_num(*b)),
                (None, None) => return Err(invalid("bounds check needs min and/or max".into())),
            };
            let e = parse_expr(expr).map_err(|message| CheckError::Expr {
                check: name.into(),
                expr: expr.clone(),
                message,
            })?;
            let mut cols: Vec<(&str, Vec<Option<f64>>)> = Vec::new();
            for c in e.columns() {
                if !cols.iter().any(|(n, _)| *n == c) {
                    cols.push((c, s.numeric(name, c)?));
                }
            }
            if sel.usable.is_empty() {
                return Ok(vec![too_few(name, s, &[], 1, exp, note(s, &sel.failed, None))]);
            }
            let value_of = |c: &str, i: usize| cols.iter().find(|(n, _)| *n == c).and_then(|(_, v)| v[i]);
            Ok(sel
                .usable
                .iter()
                .map(|&i| {
                    let (value, pass) = match e.eval(&|c| value_of(c, i)) {
                        Some(v) => (fmt_num(v), min.is_none_or(|a| v >= a) && max.is_none_or(|b| v <= b)),
                        None => {
                            let missing: Vec<&str> =
                                cols.iter().filter(|(_, v)| v[i].is_none()).map(|(n, _)| *n).collect();
                            (format!("missing {}", missing.join(", ")), false)
                        }
                    };
                    CheckResult {
                        check: name.into(),
                        cases: s.case[i].clone(),
                        value,
                        expected: exp.clone(),
                        pass,
                    }
                })
                .collect())
        }
        Check::Equals { column, value, .. } => {
            let exp = format!("{column} = {value}");
            let cs = s.cells(name, column)?;
            if sel.usable.is_empty() {
                return Ok(vec![too_few(name, s, &[], 1, exp, note(s, &sel.failed, None))]);
            }
            Ok(sel
                .usable
                .iter()
                .map(|&i| CheckResult {
                    check: name.into(),
                    cases: s.case[i].clone(),
                    value: cs[i].to_string(),
                    expected: exp.clone(),
                    pass: cell_matches(&cs[i], value),
                })
                .collect())
        }
        Check::Ordering {
            series: col,
            higher,
            lower,
            from,
            to,
            tolerance,
            monotone,
            ..
        } => {
            if tolerance.is_nan() || *tolerance < 0.0 {
                return Err(invalid(format!("tolerance must be >= 0, got {tolerance}")));
            }
            let (lo, hi) = (from.unwrap_or(f64::NEG_INFINITY), to.unwrap_or(f64::INFINITY));
            if lo > hi {
                return Err(invalid(format!("from {} > to {}", fmt_num(lo), fmt_num(hi))));
            }
            let window = match (from, to) {
                (None, None) => String::new(),
                _ => format!(" for t in [{}, {}]", fmt_num(lo), fmt_num(hi)),
            };
            let tol = if *tolerance > 0.0 {
                format!(" - {}", fmt_num(*tolerance))
            } else {
                String::new()
            };
            let exp = format!("{col}({higher}) ≥ {col}({lower}){tol}{window}");
            let selected: Vec<usize> = {
                let mut v = [sel.usable.clone(), sel.failed.clone()].concat();
                v.sort_unstable();
                v
            };
            let resolve = |r: &str| -> Result<usize, CheckError> {
                let hits = s.matching(r, &selected);
                match hits.len() {
                    0 => Err(CheckError::UnknownCase {
                        check: name.into(),
                        case: r.into(),
                    }),
                    1 => Ok(hits[0]),
                    _ => Err(CheckError::AmbiguousCase {
                        check: name.into(),
                        case: r.into(),
                        matches: hits.iter().map(|&i| s.case[i].clone()).collect(),
                    }),
                }
            };
            let (ih, il) = (resolve(higher)?, resolve(lower)?);
            let fail = |value: String| {
                Ok(vec![CheckResult {
                    check: name.into(),
                    cases: s.ids(&[ih, il]),
                    value,
                    expected: exp.clone(),
                    pass: false,
                }])
            };
            let bad: Vec<usize> = [ih, il].into_iter().filter(|&i| !s.ok[i]).collect();
            if !bad.is_empty() {
                return fail(format!("no usable pair: case {} failed", s.ids(&bad)));
            }
            let mut curves = Vec::new();
            for i in [ih, il] {
                let Some(df) = series.get(&s.case[i]) else {
                    return fail(format!("no time series for case {}", s.case[i]));
                };
                curves.push(time_series(name, &s.case[i], df, col)?);
            }
            let (ch, cl) = (&curves[0], &curves[1]);
            if *monotone {
                for (i, c) in [ih, il].into_iter().zip([ch, cl]) {
                    if let Some(t) = first_decrease(c) {
                        return fail(format!(
                            "{col} of case {} decreases at t = {}: not monotone",
                            s.case[i],
                            fmt_num(t)
                        ));
                    }
                }
            }
            // (t, higher, lower) at the compared times.
            let mut pairs: Vec<(f64, f64, f64)> = Vec::new();
            let in_window = |t: f64| t >= lo && t <= hi;
            if *monotone {
                for &(t, yh) in ch.iter().filter(|p| in_window(p.0)) {
                    if let Some((yl, _)) = bracket(cl, t) {
                        pairs.push((t, yh, yl));
                    }
                }
                for &(t, yl) in cl.iter().filter(|p| in_window(p.0)) {
                    if let Some((_, yh)) = bracket(ch, t) {
                        pairs.push((t, yh, yl));
                    }
                }
                pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
                pairs.dedup_by(|a, b| a.0 == b.0);
            } else {
                for &(t, yh) in ch.iter().filter(|p| in_window(p.0)) {
                    if let Some(yl) = interp(cl, t) {
                        pairs.push((t, yh, yl));
                    }
                }
            }
            let n = pairs.len();
            let mut worst: Option<(f64, f64)> = None; // (higher - lower, t)
            let mut first_violation = None;
            for &(t, yh, yl) in &pairs {
                let d = yh - yl;
                if worst.is_none_or(|w| d < w.0) {
                    worst = Some((d, t));
                }
                if d < -tolerance && first_violation.is_none() {
                    first_violation = Some(t);
                }
            }
            let Some((d, t)) = worst.filter(|_| n >= 2) else {
                return fail(format!("only {n} common times{window}, needs at least 2"));
            };
            let mut value = format!("min difference {} at t = {} over {n} times", fmt_num(d), fmt_num(t));
            if let Some(t0) = first_violation {
                value += &format!("; violated from t = {}", fmt_num(t0));
            }
            Ok(vec![CheckResult {
                check: name.into(),
                cases: s.ids(&[ih, il]),
                value,
                expected: exp,
                pass: first_violation.is_none(),
            }])
        }
    }
}

/// Shared evaluation of the x-y trend kinds. Usable rows are sorted by `x`; rows without a finite `x`
/// are not part of the sweep (skipped, named in the note); rows with `x` but no finite `y` fail the check
/// (a metric that could not be extracted must not be hidden). `step` judges each consecutive pair
/// `(x0, y0) → (x1, y1)` (with `x1 > x0`; equal `x` always fails) and returns a violation message.
fn trend(
    s: &Summary,
    name: &str,
    (x, y): (&str, &str),
    sel: &Selection,
    expected: String,
    describe: impl Fn(&[(f64, f64, usize)]) -> String,
    step: impl Fn((f64, f64), (f64, f64)) -> Option<String>,
) -> Result<CheckResult, CheckError> {
    let (xs, ys) = (s.numeric(name, x)?, s.numeric(name, y)?);
    let finite = |v: Option<f64>| v.filter(|v| v.is_finite());
    let (mut pts, mut no_x, mut no_y) = (Vec::new(), Vec::new(), Vec::new());
    for &i in &sel.usable {
        match (finite(xs[i]), finite(ys[i])) {
            (None, _) => no_x.push(i),
            (Some(_), None) => no_y.push(i),
            (Some(a), Some(b)) => pts.push((a, b, i)),
        }
    }
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let why = format!("no {x}");
    let note = note(s, &sel.failed, Some((&why, &no_x)));
    let mut used: Vec<usize> = pts.iter().map(|p| p.2).collect();
    used.extend(&no_y);
    if used.len() < 2 {
        return Ok(too_few(name, s, &used, 2, expected, note));
    }
    let mut violation = (!no_y.is_empty()).then(|| format!("no {y} for {}", s.ids(&no_y)));
    for w in pts.windows(2) {
        let ((x0, y0, i0), (x1, y1, i1)) = (w[0], w[1]);
        let pair = format!("{} → {}", s.case[i0], s.case[i1]);
        if x1 == x0 {
            violation.get_or_insert(format!("{pair} have equal {x} = {}", fmt_num(x0)));
        } else if let Some(m) = step((x0, y0), (x1, y1)) {
            violation.get_or_insert(format!("{m} at {pair}"));
        }
    }
    let mut value = describe(&pts);
    if let Some(v) = &violation {
        value += &format!("; violated: {v}");
    }
    Ok(CheckResult {
        check: name.into(),
        cases: s.ids(&used),
        value: value + &note,
        expected,
        pass: violation.is_none(),
    })
}

/// (t, value) samples of `col` in a case's time series, finite ones only, sorted by time.
fn time_series(check: &str, case: &str, df: &DataFrame, col: &str) -> Result<Vec<(f64, f64)>, CheckError> {
    let table = format!("the time series of case '{case}'");
    let get = |c: &str| df.column(c).map_err(|_| unknown_column(check, c, &table, df));
    let t = numeric_column(check, "t_s", get("t_s")?)?;
    let v = numeric_column(check, col, get(col)?)?;
    let mut out: Vec<(f64, f64)> = t
        .into_iter()
        .zip(v)
        .filter_map(|(t, v)| Some((t?, v?)))
        .filter(|(t, v)| t.is_finite() && v.is_finite())
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(out)
}

/// Values of a time-sorted curve at its last sample at or before `t` and its first at or
/// after `t` (equal at a sample); `None` outside its time range.
fn bracket(c: &[(f64, f64)], t: f64) -> Option<(f64, f64)> {
    let k = c.partition_point(|p| p.0 < t);
    if k < c.len() && c[k].0 == t {
        return Some((c[k].1, c[k].1));
    }
    if k == 0 || k == c.len() {
        return None;
    }
    Some((c[k - 1].1, c[k].1))
}

/// First time at which a time-sorted curve falls, by more than round-off (1e-12 of its
/// largest magnitude), below its preceding sample.
fn first_decrease(c: &[(f64, f64)]) -> Option<f64> {
    let scale = c.iter().fold(0.0f64, |m, p| m.max(p.1.abs()));
    c.windows(2).find(|w| w[1].1 < w[0].1 - 1e-12 * scale).map(|w| w[1].0)
}

/// Linear interpolation in a time-sorted curve; `None` outside its time range (no extrapolation).
fn interp(c: &[(f64, f64)], t: f64) -> Option<f64> {
    let k = c.partition_point(|p| p.0 < t);
    if k < c.len() && c[k].0 == t {
        return Some(c[k].1);
    }
    if k == 0 || k == c.len() {
        return None;
    }
    let ((t0, y0), (t1, y1)) = (c[k - 1], c[k]);
    Some(y0 + (y1 - y0) * (t - t0) / (t1 - t0))
}

// ---------------------------------------------------------------------------------------------------------
// expressions: expr := term (('+'|'-') term)*; term := unary (('*'|'/') unary)*;
//              unary := ('-'|'+') unary | primary; primary := number | name | '`'name'`' | '(' expr ')'

#[derive(Debug, Clone, PartialEq)]
enum Expr {
    Num(f64),
    Col(String),
    Neg(Box<Expr>),
    Bin(Box<Expr>, char, Box<Expr>),
}

impl Expr {
    fn columns(&self) -> Vec<&str> {
        match self {
            Expr::Num(_) => vec![],
            Expr::Col(c) => vec![c.as_str()],
            Expr::Neg(e) => e.columns(),
            Expr::Bin(a, _, b) => [a.columns(), b.columns()].concat(),
        }
    }

    /// Value for one row; `None` if a column value is missing. Division by zero gives ±inf/NaN, which
    /// fails any bound.
    fn eval(&self, col: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
        Some(match self {
            Expr::Num(x) => *x,
            Expr::Col(c) => col(c)?,
            Expr::Neg(e) => -e.eval(col)?,
            Expr::Bin(a, op, b) => {
                let (a, b) = (a.eval(col)?, b.eval(col)?);
                match op {
                    '+' => a + b,
                    '-' => a - b,
                    '*' => a * b,
                    _ => a / b,
                }
            }
        })
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Op(char),
}

fn tokenize(s: &str) -> Result<Vec<(Tok, usize)>, String> {
    let c: Vec<char> = s.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        let start = i;
        let ch = c[i];
        if ch.is_whitespace() {
            i += 1;
        } else if ch.is_ascii_digit() || (ch == '.' && c.get(i + 1).is_some_and(|d| d.is_ascii_digit())) {
            while i < c.len() && (c[i].is_ascii_digit() || c[i] == '.') {
                i += 1;
            }
            if i < c.len() && (c[i] == 'e' || c[i] == 'E') {
                let j = if matches!(c.get(i + 1), Some('+' | '-')) {
                    i + 2
                } else {
                    i + 1
                };
                if c.get(j).is_some_and(|d| d.is_ascii_digit()) {
                    i = j;
                    while i < c.len() && c[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let text: String = c[start..i].iter().collect();
            let x = text
                .parse::<f64>()
                .map_err(|_| format!("bad number '{text}' at position {start}"))?;
            out.push((Tok::Num(x), start));
        } else if ch.is_alphabetic() || ch == '_' {
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_' || c[i] == '.') {
                i += 1;
            }
            out.push((Tok::Name(c[start..i].iter().collect()), start));
        } else if ch == '`' {
            let end = c[i + 1..]
                .iter()
                .position(|&d| d == '`')
                .ok_or(format!("unclosed '`' at position {start}"))?;
            out.push((Tok::Name(c[i + 1..i + 1 + end].iter().collect()), start));
            i += end + 2;
        } else if "+-*/()".contains(ch) {
            out.push((Tok::Op(ch), start));
            i += 1;
        } else {
            return Err(format!("unexpected character '{ch}' at position {start}"));
        }
    }
    Ok(out)
}

struct Parser {
    toks: Vec<(Tok, usize)>,
    pos: usize,
    len: usize,
}

impl Parser {
    fn peek_op(&self) -> Option<char> {
        match self.toks.get(self.pos) {
            Some((Tok::Op(c), _)) => Some(*c),
            _ => None,
        }
    }

    fn here(&self) -> String {
        match self.toks.get(self.pos) {
            Some((_, p)) => format!("position {p}"),
            None => format!("end (position {})", self.len),
        }
    }

    fn expr(&mut self) -> Result<Expr, String> {
        let mut e = self.term()?;
        while let Some(op @ ('+' | '-')) = self.peek_op() {
            self.pos += 1;
            e = Expr::Bin(Box::new(e), op, Box::new(self.term()?));
        }
        Ok(e)
    }

    fn term(&mut self) -> Result<Expr, String> {
        let mut e = self.unary()?;
        while let Some(op @ ('*' | '/')) = self.peek_op() {
            self.pos += 1;
            e = Expr::Bin(Box::new(e), op, Box::new(self.unary()?));
        }
        Ok(e)
    }

    fn unary(&mut self) -> Result<Expr, String> {
        match self.peek_op() {
            Some('-') => {
                self.pos += 1;
                Ok(Expr::Neg(Box::new(self.unary()?)))
            }
            Some('+') => {
                self.pos += 1;
                self.unary()
            }
            _ => self.primary(),
        }
    }

    fn primary(&mut self) -> Result<Expr, String> {
        let at = self.here();
        let tok = self.toks.get(self.pos).map(|t| t.0.clone());
        self.pos += 1;
        match tok {
            Some(Tok::Num(x)) => Ok(Expr::Num(x)),
            Some(Tok::Name(n)) => Ok(Expr::Col(n)),
            Some(Tok::Op('(')) => {
                let e = self.expr()?;
                if self.peek_op() != Some(')') {
                    return Err(format!("expected ')' at {}", self.here()));
                }
                self.pos += 1;
                Ok(e)
            }
            Some(Tok::Op(c)) => Err(format!("expected a number, column or '(' at {at}, found '{c}'")),
            None => Err(format!("expected a number, column or '(' at {at}")),
        }
    }
}

fn parse_expr(s: &str) -> Result<Expr, String> {
    let toks = tokenize(s)?;
    if toks.is_empty() {
        return Err("empty expression".into());
    }
    let mut p = Parser {
        toks,
        pos: 0,
        len: s.chars().count(),
    };
    let e = p.expr()?;
    if p.pos < p.toks.len() {
        return Err(format!("unexpected token at {}", p.here()));
    }
    Ok(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE: &str = r#"
checks:
  - { name: "peak steps with sigma0", kind: slope, x: sigma0_mpa, y: peak1_mpa, expected: 1.0, tolerance: 0.15 }
  - { name: "length falls with sigma0", kind: monotonic, x: sigma0_mpa, y: fracture_length_mm, direction: decreasing }
  - { name: "first peak just above total stress", kind: bounds, expr: "peak1_mpa - (1 + sigma0_mpa)", min: 0.0, max: 1.0 }
  - { name: "(7,5) turns vertical", kind: equals, column: orientation, value: vertical, cases: ["7-5"] }
  - { name: "stiffer boundary keeps pA higher", kind: ordering, series: pw_A_mpa, higher: "kn=480", lower: "kn=0", from: 5000, to: 20000 }
"#;

    fn config() -> Vec<Check> {
        serde_yaml::from_str::<ChecksConfig>(EXAMPLE).unwrap().checks
    }

    fn one(yaml: &str) -> Check {
        serde_yaml::from_str(yaml).unwrap()
    }

    /// A summary consistent with every check of the example (plus one failed case with garbage values).
    fn good_summary() -> DataFrame {
        df!(
            "case" => ["s1", "s2", "s3", "7-5", "k480", "k0", "bad"],
            "label" => ["", "", "", "", "kn=480", "kn=0", ""],
            "status" => ["ok", "ok", "ok", "ok", "ok", "ok", "failed"],
            "sigma0_mpa" => [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 4.5],
            "peak1_mpa" => [2.5, 3.45, 4.6, 5.6, 6.7, 7.8, 99.0],
            "fracture_length_mm" => [30.0, 20.0, 12.0, 8.0, 5.0, 3.0, 50.0],
            "orientation" => ["horizontal", "horizontal", "horizontal", "vertical", "horizontal", "horizontal", ""],
        )
        .unwrap()
    }

    fn with(col: &str, v: [f64; 7]) -> DataFrame {
        let mut df = good_summary();
        df.replace(col, Series::new(col.into(), v)).unwrap();
        df
    }

    fn series(shift_low: f64) -> HashMap<String, DataFrame> {
        let t: Vec<f64> = (0..=30).map(|i| i as f64 * 1000.0).collect();
        // k480 is sampled every 1000 s, k0 every 1500 s (forces interpolation)
        let tl: Vec<f64> = (0..=20).map(|i| i as f64 * 1500.0).collect();
        let hi: Vec<f64> = t.iter().map(|t| 2.0 + t / 10000.0).collect();
        let lo: Vec<f64> = tl.iter().map(|t| 1.5 + t / 10000.0 + shift_low).collect();
        HashMap::from([
            ("k480".to_string(), df!("t_s" => t, "pw_A_mpa" => hi).unwrap()),
            ("k0".to_string(), df!("t_s" => tl, "pw_A_mpa" => lo).unwrap()),
        ])
    }

    fn run(checks: &[Check], df: &DataFrame, ts: &HashMap<String, DataFrame>) -> Vec<CheckResult> {
        evaluate(checks, df, ts).unwrap()
    }

    fn all_pass(r: &[CheckResult]) -> bool {
        r.iter().all(|x| x.pass)
    }

    #[test]
    fn yaml_example_parses() {
        let c = config();
        assert_eq!(c.len(), 5);
        assert_eq!(
            c[0],
            Check::Slope {
                name: "peak steps with sigma0".into(),
                x: "sigma0_mpa".into(),
                y: "peak1_mpa".into(),
                expected: 1.0,
                tolerance: 0.15,
                cases: None,
                filter: BTreeMap::new(),
            }
        );
        assert!(matches!(
            &c[1],
            Check::Monotonic {
                direction: Direction::Decreasing,
                ..
            }
        ));
        assert!(matches!(
            &c[2],
            Check::Bounds {
                min: Some(0.0),
                max: Some(1.0),
                ..
            }
        ));
        assert!(
            matches!(&c[3], Check::Equals { value: Scalar::Str(v), cases: Some(cs), .. } if v == "vertical" && cs == &["7-5"])
        );
        assert!(
            matches!(&c[4], Check::Ordering { from: Some(f), to: Some(t), tolerance, .. }
            if *f == 5000.0 && *t == 20000.0 && *tolerance == 0.0)
        );
        let w = one("{ name: w, kind: equals, column: c, value: 3, where: { kn: 480, mesh: fine, on: true } }");
        let Check::Equals { filter, value, .. } = w else {
            panic!()
        };
        assert_eq!(value, Scalar::Num(3.0));
        assert_eq!(filter["kn"], Scalar::Num(480.0));
        assert_eq!(filter["mesh"], Scalar::Str("fine".into()));
        assert_eq!(filter["on"], Scalar::Bool(true));
    }

    #[test]
    fn unknown_keys_are_rejected() {
        let typo = "{ name: a, kind: slope, x: a, y: b, expected: 1, tolerence: 0.1 }";
        let e = serde_yaml::from_str::<Check>(typo).unwrap_err().to_string();
        assert!(e.contains("tolerence"), "{e}");
        assert!(serde_yaml::from_str::<Check>("{ name: a, kind: slope_fit, x: a, y: b }").is_err());
        assert!(serde_yaml::from_str::<Check>("{ name: a, kind: monotonic, x: a, y: b, direction: up }").is_err());
        assert!(serde_yaml::from_str::<ChecksConfig>("checks: []\nextra: 1\n").is_err());
    }

    #[test]
    fn example_passes_on_consistent_summary() {
        let r = run(&config(), &good_summary(), &series(0.0));
        assert!(all_pass(&r), "{}", print_table(&r));
        // bounds and equals report per case; failed case "bad" is excluded everywhere
        assert_eq!(r.len(), 10);
        assert_eq!(r.iter().filter(|x| x.check.starts_with("first peak")).count(), 6);
        assert!(r.iter().all(|x| !x.cases.contains("bad")));
        assert!(r[0].value.contains("excluded failed: bad"), "{}", r[0].value);
        assert_eq!(r[0].cases, "s1, s2, s3, 7-5, k480, k0");
        assert_eq!(r[0].value, "slopes 0.95, 1.15, 1, 1.1, 1.1 (excluded failed: bad)");
    }

    #[test]
    fn slope_fails_when_one_step_is_off() {
        let c = &config()[..1];
        let df = with("peak1_mpa", [2.5, 3.45, 3.9, 5.6, 6.7, 7.8, 99.0]);
        let r = run(c, &df, &HashMap::new());
        assert!(!r[0].pass);
        assert!(r[0].value.contains("slope 0.45 at s2 → s3"), "{}", r[0].value);
        // duplicate x: slope undefined -> fail
        let df = with("sigma0_mpa", [1.0, 2.0, 2.0, 4.0, 5.0, 6.0, 4.5]);
        let r = run(c, &df, &HashMap::new());
        assert!(!r[0].pass && r[0].value.contains("equal sigma0_mpa"), "{}", r[0].value);
    }

    #[test]
    fn monotonic_passes_and_fails() {
        let c = &config()[1..2];
        let df = good_summary();
        assert!(all_pass(&run(c, &df, &HashMap::new())));
        let inc = one("{ name: up, kind: monotonic, x: sigma0_mpa, y: fracture_length_mm, direction: increasing }");
        let r = run(&[inc], &df, &HashMap::new());
        assert!(
            !r[0].pass && r[0].value.contains("not increasing (30 → 20) at s1 → s2"),
            "{}",
            r[0].value
        );
        // strict: a flat step violates
        let flat = with("fracture_length_mm", [30.0, 20.0, 20.0, 8.0, 5.0, 3.0, 50.0]);
        assert!(!run(c, &flat, &HashMap::new())[0].pass);
        // rows are sorted by x, not taken in table order
        let shuffled = df!(
            "case" => ["b", "a", "c"], "status" => ["ok"; 3],
            "x" => [2.0, 1.0, 3.0], "y" => [5.0, 6.0, 4.0],
        )
        .unwrap();
        let dec = one("{ name: d, kind: monotonic, x: x, y: y, direction: decreasing }");
        let r = run(&[dec], &shuffled, &HashMap::new());
        assert!(r[0].pass && r[0].cases == "a, b, c", "{r:?}");
    }

    #[test]
    fn bounds_passes_and_fails_per_case() {
        let c = &config()[2..3];
        let df = with("peak1_mpa", [1.9, 3.45, 5.2, 5.6, 6.7, 7.8, 99.0]);
        let r = run(c, &df, &HashMap::new());
        let pass: Vec<(&str, bool)> = r.iter().map(|x| (x.cases.as_str(), x.pass)).collect();
        let ok = |c| (c, true);
        assert_eq!(
            pass,
            vec![("s1", false), ok("s2"), ("s3", false), ok("7-5"), ok("k480"), ok("k0")]
        );
        assert_eq!(r[0].value, "-0.1");
        assert_eq!(r[0].expected, "peak1_mpa - (1 + sigma0_mpa) in [0, 1]");
        // only min given; a case without value is a failing row, not silently dropped
        let df = df!("case" => ["a", "b"], "p" => [Some(1.0), None], "q" => [1.0, 1.0]).unwrap();
        let b = one("{ name: b, kind: bounds, expr: p * q, min: 0 }");
        let r = run(&[b], &df, &HashMap::new());
        assert_eq!(r.len(), 2);
        assert!(r[0].pass && !r[1].pass && r[1].value == "missing p", "{r:?}");
        assert_eq!(r[0].expected, "p * q ≥ 0");
    }

    #[test]
    fn equals_passes_and_fails() {
        let c = &config()[3..4];
        assert!(all_pass(&run(c, &good_summary(), &HashMap::new())));
        let all = one("{ name: e, kind: equals, column: orientation, value: horizontal, where: { sigma0_mpa: 2 } }");
        let r = run(&[all], &good_summary(), &HashMap::new());
        assert_eq!((r.len(), r[0].cases.as_str(), r[0].pass), (1, "s2", true));
        let wrong = one("{ name: e, kind: equals, column: orientation, value: vertical, cases: [s1] }");
        let r = run(&[wrong], &good_summary(), &HashMap::new());
        assert!(!r[0].pass && r[0].value == "horizontal");
        // numeric equality against a numeric column
        let num = one("{ name: n, kind: equals, column: sigma0_mpa, value: 3, cases: [s3] }");
        assert!(run(&[num], &good_summary(), &HashMap::new())[0].pass);
    }

    #[test]
    fn ordering_passes_and_fails() {
        let c = &config()[4..5];
        let r = run(c, &good_summary(), &series(0.0));
        assert!(r[0].pass, "{r:?}");
        assert_eq!(r[0].cases, "k480, k0");
        assert!(r[0].value.contains("over 16 times"), "{}", r[0].value); // 5000..=20000 step 1000
                                                                         // lower curve lifted above the higher one
        let r = run(c, &good_summary(), &series(0.6));
        assert!(
            !r[0].pass && r[0].value.contains("violated from t = 5000"),
            "{}",
            r[0].value
        );
        // window outside the common range -> vacuous -> fail
        let late = one("{ name: o, kind: ordering, series: pw_A_mpa, higher: k480, lower: k0, from: 40000 }");
        let r = run(&[late], &good_summary(), &series(0.0));
        assert!(
            !r[0].pass && r[0].value.contains("only 0 common times"),
            "{}",
            r[0].value
        );
        // missing time series -> fail
        let r = run(c, &good_summary(), &HashMap::new());
        assert!(!r[0].pass && r[0].value.contains("no time series for case k480"));
        // unknown series column -> error naming the columns
        let bad = one("{ name: o, kind: ordering, series: pw_B_mpa, higher: k480, lower: k0 }");
        let e = evaluate(&[bad], &good_summary(), &series(0.0)).unwrap_err().to_string();
        assert!(e.contains("'pw_B_mpa'") && e.contains("t_s, pw_A_mpa"), "{e}");
    }

    /// The (5,7) ζ onsets: higher (ζ = 1) is still 0 at 188 and 198 s and 0.33 at 205 s;
    /// lower (ζ = 0.1) is sampled at 163 s (0) and 213 s (0.016).
    fn onsets(lower: &[(f64, f64)]) -> HashMap<String, DataFrame> {
        let (th, yh) = ([150.0, 188.0, 198.0, 205.0, 300.0], [0.0, 0.0, 0.0, 0.33, 0.9]);
        let (tl, yl): (Vec<f64>, Vec<f64>) = lower.iter().copied().unzip();
        HashMap::from([
            ("k480".to_string(), df!("t_s" => th, "max_d" => yh).unwrap()),
            ("k0".to_string(), df!("t_s" => tl, "max_d" => yl).unwrap()),
        ])
    }

    #[test]
    fn a_monotone_ordering_fails_only_where_the_samples_prove_it() {
        let linear = one("{ name: o, kind: ordering, series: max_d, higher: k480, lower: k0 }");
        let monotone = one("{ name: o, kind: ordering, series: max_d, higher: k480, lower: k0, monotone: true }");
        let outcome = |check: &Check, lower: &[(f64, f64)]| {
            let r = run(std::slice::from_ref(check), &good_summary(), &onsets(lower));
            (r[0].pass, r[0].value.clone())
        };
        let fails_with = |check: &Check, lower: &[(f64, f64)], message: &str| {
            let (pass, value) = outcome(check, lower);
            assert!(!pass && value.contains(message), "{value}");
        };
        let zeta = [(163.0, 0.0), (213.0, 0.016), (300.0, 0.5)];
        fails_with(&linear, &zeta, "violated from t = 188");
        let (pass, value) = outcome(&monotone, &zeta);
        assert!(pass, "{value}");
        // 0.2 sampled at 190 s proves the lower case ahead at 198 s (and at 190 s itself).
        fails_with(
            &monotone,
            &[(163.0, 0.0), (190.0, 0.2), (300.0, 0.5)],
            "violated from t = 190",
        );
        fails_with(
            &monotone,
            &[(163.0, 0.0), (213.0, 0.016), (300.0, 0.01)],
            "decreases at t = 300",
        );
    }

    #[test]
    fn interpolation_is_linear_without_extrapolation() {
        let c = [(0.0, 0.0), (2.0, 4.0), (3.0, 4.0)];
        assert_eq!(interp(&c, 1.0), Some(2.0));
        assert_eq!(interp(&c, 2.0), Some(4.0));
        assert_eq!(interp(&c, 3.0), Some(4.0));
        assert_eq!(interp(&c, 3.5), None);
        assert_eq!(interp(&c, -0.1), None);
    }

    #[test]
    fn trends_never_pass_vacuously() {
        let df = good_summary();
        let none: HashMap<String, DataFrame> = HashMap::new();
        // one usable case left: s3 ok, "bad" failed
        let slope =
            one("{ name: s, kind: slope, x: sigma0_mpa, y: peak1_mpa, expected: 1, tolerance: 1, cases: [s3, bad] }");
        let r = run(&[slope], &df, &none);
        assert!(!r[0].pass, "{r:?}");
        assert!(
            r[0].value.contains("only 1 usable case, needs at least 2"),
            "{}",
            r[0].value
        );
        assert!(r[0].value.contains("excluded failed: bad"), "{}", r[0].value);
        // where matches nothing
        let mono = one(
            "{ name: m, kind: monotonic, x: sigma0_mpa, y: peak1_mpa, direction: increasing, where: { orientation: diagonal } }",
        );
        let r = run(&[mono], &df, &none);
        assert!(!r[0].pass && r[0].value.contains("only 0 usable cases"), "{r:?}");
        // a row without x is not part of the sweep: it does not count (and is named)
        let gaps = df!(
            "case" => ["a", "b", "c"],
            "x" => [Some(1.0), Some(2.0), None],
            "y" => [Some(1.0), None, Some(5.0)],
        )
        .unwrap();
        let mono = one("{ name: m, kind: monotonic, x: x, y: y, direction: increasing, cases: [a, c] }");
        let r = run(&[mono], &gaps, &none);
        assert!(!r[0].pass && r[0].value.contains("only 1 usable case"), "{r:?}");
        assert!(r[0].value.contains("skipped, no x: c"), "{r:?}");
        // a row with x but without y (metric not extracted) fails the trend
        let mono = one("{ name: m, kind: monotonic, x: x, y: y, direction: increasing }");
        let r = run(&[mono], &gaps, &none);
        assert!(!r[0].pass && r[0].value.contains("violated: no y for b"), "{r:?}");
        let bounds = one("{ name: b, kind: bounds, expr: peak1_mpa, max: 100, cases: [bad] }");
        let r = run(&[bounds], &df, &none);
        assert_eq!(r.len(), 1);
        assert!(
            !r[0].pass && r[0].cases == "-" && r[0].value.contains("needs at least 1"),
            "{r:?}"
        );
        let eq = one("{ name: e, kind: equals, column: orientation, value: x, where: { status: failed } }");
        assert!(!run(&[eq], &df, &none)[0].pass);
        // ordering with a failed side
        let ord = one("{ name: o, kind: ordering, series: pw_A_mpa, higher: k480, lower: bad }");
        let r = run(&[ord], &df, &series(0.0));
        assert!(!r[0].pass && r[0].value.contains("case bad failed"), "{r:?}");
    }

    #[test]
    fn config_errors() {
        let df = good_summary();
        let none = HashMap::new();
        let err = |y: &str| evaluate(&[one(y)], &df, &none).unwrap_err();
        let e = err("{ name: b, kind: bounds, expr: peak1_mpa - sigma0, min: 0 }");
        assert_eq!(
            e.to_string(),
            "check 'b': unknown column 'sigma0' in the summary; available columns: case, label, status, \
             sigma0_mpa, peak1_mpa, fracture_length_mm, orientation"
        );
        assert!(
            matches!(err("{ name: s, kind: slope, x: sigma, y: peak1_mpa, expected: 1, tolerance: 0 }"),
            CheckError::UnknownColumn { column, .. } if column == "sigma")
        );
        assert!(
            matches!(err("{ name: e, kind: equals, column: c, value: 1, where: { nope: 1 } }"),
            CheckError::UnknownColumn { column, .. } if column == "nope")
        );
        assert!(
            matches!(err("{ name: e, kind: equals, column: orientation, value: 1, cases: [s9] }"),
            CheckError::UnknownCase { case, .. } if case == "s9")
        );
        assert!(matches!(err("{ name: b, kind: bounds, expr: orientation, min: 0 }"),
            CheckError::NotNumeric { column, .. } if column == "orientation"));
        assert!(matches!(
            err("{ name: b, kind: bounds, expr: peak1_mpa }"),
            CheckError::Invalid { .. }
        ));
        assert!(matches!(
            err("{ name: b, kind: bounds, expr: peak1_mpa, min: 2, max: 1 }"),
            CheckError::Invalid { .. }
        ));
        assert!(matches!(
            err("{ name: b, kind: bounds, expr: 'peak1_mpa +', min: 0 }"),
            CheckError::Expr { .. }
        ));
        let amb = df!("case" => ["a", "b"], "label" => ["same", "same"], "status" => ["ok", "ok"]).unwrap();
        let o = one("{ name: o, kind: ordering, series: p, higher: same, lower: a }");
        assert!(matches!(
            evaluate(&[o], &amb, &none).unwrap_err(),
            CheckError::AmbiguousCase { .. }
        ));
        let no_case = df!("id" => ["a"]).unwrap();
        assert!(matches!(
            evaluate(&[], &no_case, &none).unwrap_err(),
            CheckError::Summary(_)
        ));
    }

    #[test]
    fn expression_parsing_and_precedence() {
        let ev = |s: &str| {
            let e = parse_expr(s).unwrap();
            e.eval(&|c| match c {
                "a" => Some(2.0),
                "b_1" => Some(3.0),
                "x.y" => Some(10.0),
                "odd name" => Some(7.0),
                _ => None,
            })
        };
        assert_eq!(ev("1 + 2 * 3"), Some(7.0));
        assert_eq!(ev("(1 + 2) * 3"), Some(9.0));
        assert_eq!(ev("10 - 4 - 3"), Some(3.0));
        assert_eq!(ev("8 / 4 / 2"), Some(1.0));
        assert_eq!(ev("-2 * -3"), Some(6.0));
        assert_eq!(ev("-(1 + 2)"), Some(-3.0));
        assert_eq!(ev("--a"), Some(2.0));
        assert_eq!(ev("a - -b_1"), Some(5.0));
        assert_eq!(ev("a*b_1 - x.y/a"), Some(1.0));
        assert_eq!(ev("1.5e1 + .5 + 2E-1"), Some(15.7));
        assert_eq!(ev("`odd name` + 1"), Some(8.0));
        assert_eq!(ev("a + missing"), None);
        assert!(ev("1 / 0").unwrap().is_infinite());
        assert_eq!(parse_expr("a + b_1 * a").unwrap().columns(), vec!["a", "b_1", "a"]);
        for bad in ["", "1 +", "(1 + 2", "1 2", "a $ b", "* 3", "`open", "1 + ()"] {
            assert!(parse_expr(bad).is_err(), "{bad:?} should not parse");
        }
        assert_eq!(parse_expr("(1 + 2").unwrap_err(), "expected ')' at end (position 6)");
        assert_eq!(
            parse_expr("a $ b").unwrap_err(),
            "unexpected character '$' at position 2"
        );
    }

    #[test]
    fn numeric_strings_and_null_columns() {
        // a CSV-read table may type an all-empty metric as String/Null: numbers parse, empties are missing
        let df = df!(
            "case" => ["a", "b", "c"],
            "x" => [Some("1"), Some("2"), Some("")],
            "y" => ["3.0", " 2 ", "1"],
            "z" => [None::<f64>, None, None],
        )
        .unwrap();
        let m = one("{ name: m, kind: monotonic, x: x, y: y, direction: decreasing }");
        let r = run(&[m], &df, &HashMap::new());
        assert!(r[0].pass && r[0].value.contains("skipped, no x: c"), "{r:?}");
        let z = one("{ name: z, kind: bounds, expr: z, min: 0 }");
        let r = run(&[z], &df, &HashMap::new());
        assert!(r.iter().all(|x| !x.pass && x.value == "missing z"), "{r:?}");
    }

    #[test]
    fn frame_and_table() {
        let r = run(&config(), &good_summary(), &series(0.6));
        let f = results_frame(&r);
        assert_eq!(
            f.get_column_names_str(),
            ["check", "cases", "value", "expected", "pass"]
        );
        assert_eq!(f.height(), r.len());
        assert_eq!(f.column("pass").unwrap().dtype(), &DataType::Boolean);
        let t = print_table(&r);
        let lines: Vec<&str> = t.lines().collect();
        assert!(lines[0].starts_with("check") && lines[1].starts_with("-----"));
        // columns aligned: "cases" header and every row's case list start at the same character column
        let col = lines[0].find("cases").unwrap();
        for l in &lines[2..lines.len() - 1] {
            assert_eq!(l.chars().nth(col - 1), Some(' '), "{l}");
            assert_ne!(l.chars().nth(col), Some(' '), "{l}");
        }
        assert!(
            t.contains("FAIL") && t.ends_with(&format!("{}/{} passed\n", r.len() - 1, r.len())),
            "{t}"
        );
    }
}
