//! Comparison of two summary tables (e.g. a fresh study run against a stored reference), to detect
//! regressions case by case and column by column.
//!
//! Rows are matched on the `case` column (any type, compared as text; if a side has duplicate ids, its
//! first row is used). Every column other than `case` present in both tables is compared; columns present
//! on one side only are ignored. Cell rules:
//! * numbers (integer or float columns; text that parses as a number when the other side is numeric):
//!   relative difference `|a − b| / max(|a|, |b|, f64::MIN_POSITIVE)`, a difference when `> rtol`.
//!   There is no absolute tolerance: `0` against `1e-30` is a relative difference of 1.
//! * equal values (including `inf == inf`) and two NaNs are equal (`rel = 0`); NaN against a number,
//!   or an infinity against anything else, is a difference with `rel = inf`.
//! * text (and booleans): exact equality, a mismatch has `rel = inf`.
//! * both null: equal; one null: a difference with `rel = inf`.

use std::collections::HashMap;
use std::fmt;

use polars::prelude::*;

use crate::report::table::{cells, strings, text_table, Cell};

/// One differing cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Difference {
    pub case: String,
    pub column: String,
    /// Value in `a` as text (`null` if missing).
    pub a: String,
    /// Value in `b` as text (`null` if missing).
    pub b: String,
    /// Relative difference; `inf` for non-numeric mismatches (text, null vs value, NaN vs number).
    pub rel: f64,
}

/// Result of [`compare`]: the cells beyond `rtol` (in case order of `a`, then column order of `a`) and
/// the case ids present on one side only.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CompareReport {
    pub rows: Vec<Difference>,
    pub only_a: Vec<String>,
    pub only_b: Vec<String>,
}

impl CompareReport {
    /// True when no cell differs beyond the tolerance and both tables hold the same cases.
    pub fn within(&self) -> bool {
        self.rows.is_empty() && self.only_a.is_empty() && self.only_b.is_empty()
    }
}

impl fmt::Display for CompareReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.within() {
            return writeln!(f, "no differences");
        }
        if !self.rows.is_empty() {
            let rows: Vec<Vec<String>> = self
                .rows
                .iter()
                .map(|d| {
                    let rel = if d.rel.is_finite() {
                        format!("{:.3e}", d.rel)
                    } else {
                        "inf".into()
                    };
                    vec![d.case.clone(), d.column.clone(), d.a.clone(), d.b.clone(), rel]
                })
                .collect();
            write!(f, "{}", text_table(&["case", "column", "a", "b", "rel"], &rows))?;
        }
        if !self.only_a.is_empty() {
            writeln!(f, "only in a: {}", self.only_a.join(", "))?;
        }
        if !self.only_b.is_empty() {
            writeln!(f, "only in b: {}", self.only_b.join(", "))?;
        }
        Ok(())
    }
}

/// Compares the summary tables `a` and `b` cell by cell (see the module docs for the rules). A table
/// without a `case` column cannot be matched; this is reported as a difference in column `case` (case `*`).
pub fn compare(a: &DataFrame, b: &DataFrame, rtol: f64) -> CompareReport {
    let mut report = CompareReport::default();
    let ids = |df: &DataFrame| df.column("case").ok().and_then(|c| strings(c).ok());
    let (Some(ca), Some(cb)) = (ids(a), ids(b)) else {
        let has = |df: &DataFrame| {
            if df.column("case").is_ok() {
                "present"
            } else {
                "missing"
            }
        };
        report.rows.push(Difference {
            case: "*".into(),
            column: "case".into(),
            a: has(a).into(),
            b: has(b).into(),
            rel: f64::INFINITY,
        });
        return report;
    };
    let mut index_b: HashMap<&str, usize> = HashMap::new();
    for (i, c) in cb.iter().enumerate().rev() {
        index_b.insert(c, i);
    }
    let mut seen_a: HashMap<&str, usize> = HashMap::new();
    for (i, c) in ca.iter().enumerate() {
        seen_a.entry(c).or_insert(i);
    }
    let pairs: Vec<(usize, usize)> = ca
        .iter()
        .enumerate()
        .filter(|(i, c)| seen_a[c.as_str()] == *i)
        .filter_map(|(i, c)| index_b.get(c.as_str()).map(|&j| (i, j)))
        .collect();
    report.only_a = dedup(ca.iter().filter(|c| !index_b.contains_key(c.as_str())));
    report.only_b = dedup(cb.iter().filter(|c| !seen_a.contains_key(c.as_str())));

    let mut columns = Vec::new();
    for col_a in a.get_columns() {
        let name = col_a.name().as_str();
        if name == "case" {
            continue;
        }
        let Ok(col_b) = b.column(name) else { continue };
        match (cells(col_a), cells(col_b)) {
            (Ok(va), Ok(vb)) => columns.push((name, va, vb)),
            _ => report.rows.push(Difference {
                case: "*".into(),
                column: name.into(),
                a: col_a.dtype().to_string(),
                b: col_b.dtype().to_string(),
                rel: f64::INFINITY,
            }),
        }
    }
    for &(i, j) in &pairs {
        for (name, va, vb) in &columns {
            let rel = cell_rel(&va[i], &vb[j]);
            if rel > rtol || rtol.is_nan() {
                report.rows.push(Difference {
                    case: ca[i].clone(),
                    column: name.to_string(),
                    a: va[i].to_string(),
                    b: vb[j].to_string(),
                    rel,
                });
            }
        }
    }
    report
}

fn dedup<'a>(it: impl Iterator<Item = &'a String>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for s in it {
        if !out.contains(s) {
            out.push(s.clone());
        }
    }
    out
}

/// Relative difference of two cells (0 = equal, inf = incomparable or non-numeric mismatch).
fn cell_rel(a: &Cell, b: &Cell) -> f64 {
    let num = |s: &str| s.trim().parse::<f64>().ok();
    match (a, b) {
        (Cell::Null, Cell::Null) => 0.0,
        (Cell::Null, _) | (_, Cell::Null) => f64::INFINITY,
        (Cell::Num(x), Cell::Num(y)) => rel_diff(*x, *y),
        (Cell::Num(x), Cell::Str(s)) | (Cell::Str(s), Cell::Num(x)) => {
            num(s).map_or(f64::INFINITY, |y| rel_diff(*x, y))
        }
        (Cell::Str(s), Cell::Str(t)) => {
            if s == t {
                0.0
            } else {
                f64::INFINITY
            }
        }
    }
}

fn rel_diff(a: f64, b: f64) -> f64 {
    if a == b || (a.is_nan() && b.is_nan()) {
        0.0
    } else if !a.is_finite() || !b.is_finite() {
        f64::INFINITY
    } else {
        (a - b).abs() / a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base() -> DataFrame {
        df!(
            "case" => ["a", "b", "c"],
            "label" => ["x", "", "z"],
            "status" => ["ok", "ok", "failed"],
            "sigma0_mpa" => [1i64, 2, 3],
            "peak1_mpa" => [Some(2.0), Some(3.0), None],
            "ratio" => [f64::NAN, 0.0, 1.0],
        )
        .unwrap()
    }

    fn set(df: &DataFrame, col: &str, s: Series) -> DataFrame {
        let mut d = df.clone();
        d.replace(col, s).unwrap();
        d
    }

    #[test]
    fn identical_frames_are_within() {
        let r = compare(&base(), &base(), 0.0);
        assert!(r.within(), "{r}");
        assert_eq!(r.to_string(), "no differences\n");
        // row order does not matter, and ints vs floats compare numerically
        let shuffled = df!(
            "case" => ["c", "a", "b"],
            "label" => ["z", "x", ""],
            "status" => ["failed", "ok", "ok"],
            "sigma0_mpa" => [3.0, 1.0, 2.0],
            "peak1_mpa" => [None, Some(2.0), Some(3.0)],
            "ratio" => [1.0, f64::NAN, 0.0],
            "extra" => [1, 2, 3],
        )
        .unwrap();
        assert!(compare(&base(), &shuffled, 0.0).within());
    }

    #[test]
    fn perturbed_value_beyond_rtol() {
        let b = set(
            &base(),
            "peak1_mpa",
            Series::new("peak1_mpa".into(), [Some(2.0), Some(3.003), None]),
        );
        assert!(compare(&base(), &b, 1e-3).within(), "rel 1e-3 is within rtol 1e-3");
        let r = compare(&base(), &b, 1e-4);
        assert!(!r.within());
        assert_eq!(r.rows.len(), 1);
        let d = &r.rows[0];
        assert_eq!(
            (d.case.as_str(), d.column.as_str(), d.a.as_str(), d.b.as_str()),
            ("b", "peak1_mpa", "3", "3.003")
        );
        assert!((d.rel - 0.003 / 3.003).abs() < 1e-12);
        let text = r.to_string();
        assert!(text.starts_with("case  column     a  b      rel\n"), "{text}");
        assert!(text.contains("b     peak1_mpa  3  3.003  9.990e-4"), "{text}");
    }

    #[test]
    fn nulls_and_nans() {
        // one null is a difference, NaN vs number too; NaN vs NaN and null vs null are equal
        let b = set(
            &base(),
            "peak1_mpa",
            Series::new("peak1_mpa".into(), [None, Some(3.0), None]),
        );
        let b = set(&b, "ratio", Series::new("ratio".into(), [f64::NAN, f64::NAN, 1.0]));
        let r = compare(&base(), &b, 0.5);
        let cells: Vec<(&str, &str, &str, &str)> = r
            .rows
            .iter()
            .map(|d| (d.case.as_str(), d.column.as_str(), d.a.as_str(), d.b.as_str()))
            .collect();
        assert_eq!(cells, vec![("a", "peak1_mpa", "2", "null"), ("b", "ratio", "0", "NaN")]);
        assert!(r.rows.iter().all(|d| d.rel.is_infinite()));
        assert_eq!(rel_diff(f64::INFINITY, f64::INFINITY), 0.0);
        assert_eq!(rel_diff(f64::INFINITY, 1.0), f64::INFINITY);
        assert_eq!(rel_diff(0.0, 1e-30), 1.0);
    }

    #[test]
    fn missing_cases_listed() {
        let b = base().slice(0, 2);
        let extra = df!("case" => ["a", "d"], "peak1_mpa" => [2.0, 1.0]).unwrap();
        let r = compare(&base(), &b, 0.0);
        assert_eq!((r.only_a.clone(), r.only_b.clone()), (vec!["c".to_string()], vec![]));
        assert!(!r.within() && r.rows.is_empty());
        assert!(r.to_string().contains("only in a: c"));
        let r = compare(&base(), &extra, 0.0);
        assert_eq!(r.only_a, vec!["b", "c"]);
        assert_eq!(r.only_b, vec!["d"]);
        assert!(r.rows.is_empty(), "a's peak for case a equals: {r}");
    }

    #[test]
    fn string_column_change() {
        let b = set(
            &base(),
            "status",
            Series::new("status".into(), ["ok", "failed", "failed"]),
        );
        let r = compare(&base(), &b, 1.0);
        assert_eq!(r.rows.len(), 1, "{r}");
        let d = &r.rows[0];
        assert_eq!(
            (d.case.as_str(), d.column.as_str(), d.a.as_str(), d.b.as_str()),
            ("b", "status", "ok", "failed")
        );
        assert!(d.rel.is_infinite());
        assert!(r.to_string().contains("inf"));
        // text against numbers: parsed when possible
        let t = set(
            &base(),
            "sigma0_mpa",
            Series::new("sigma0_mpa".into(), ["1.0", "2", "three"]),
        );
        let r = compare(&base(), &t, 0.0);
        assert_eq!(r.rows.len(), 1);
        assert_eq!((r.rows[0].case.as_str(), r.rows[0].b.as_str()), ("c", "three"));
    }

    #[test]
    fn missing_case_column() {
        let no_case = df!("id" => ["a"]).unwrap();
        let r = compare(&base(), &no_case, 0.0);
        assert!(!r.within());
        assert_eq!((r.rows[0].column.as_str(), r.rows[0].b.as_str()), ("case", "missing"));
    }
}
