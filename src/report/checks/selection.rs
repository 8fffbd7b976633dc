//! Access to the summary table of a study: case ids, labels and status, typed column reads,
//! and the selection of the cases a check applies to (`cases`, `where`).

use polars::prelude::*;

use super::definition::{Check, CheckError, Scalar};
use crate::report::table::{cells, strings, Cell};

/// The summary table with its case ids, labels (empty if none) and ok flags, one per row.
pub(super) struct Summary<'a> {
    df: &'a DataFrame,
    pub(super) case: Vec<String>,
    pub(super) label: Vec<String>,
    pub(super) ok: Vec<bool>,
}

impl<'a> Summary<'a> {
    pub(super) fn new(df: &'a DataFrame) -> Result<Self, CheckError> {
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

    pub(super) fn numeric(&self, check: &str, name: &str) -> Result<Vec<Option<f64>>, CheckError> {
        numeric_column(check, name, self.column(check, name)?)
    }

    pub(super) fn cells(&self, check: &str, name: &str) -> Result<Vec<Cell>, CheckError> {
        cells(self.column(check, name)?).map_err(|e| CheckError::Summary(e.to_string()))
    }

    /// Rows matching `r` by case id or (non-empty) label.
    pub(super) fn matching(&self, r: &str, among: &[usize]) -> Vec<usize> {
        among
            .iter()
            .copied()
            .filter(|&i| self.case[i] == r || (!self.label[i].is_empty() && self.label[i] == r))
            .collect()
    }

    pub(super) fn ids(&self, rows: &[usize]) -> String {
        if rows.is_empty() {
            return "-".into();
        }
        rows.iter()
            .map(|&i| self.case[i].as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

pub(super) fn unknown_column(check: &str, column: &str, table: &str, df: &DataFrame) -> CheckError {
    CheckError::UnknownColumn {
        check: check.to_string(),
        column: column.to_string(),
        table: table.to_string(),
        available: df.get_column_names_str().iter().map(|s| s.to_string()).collect(),
    }
}

/// Numbers of a column: numeric types cast to f64, strings parsed (a non-empty unparsable value is an
/// error, so a text column is never silently read as "all missing"), all-null columns give nulls.
pub(super) fn numeric_column(check: &str, name: &str, col: &Column) -> Result<Vec<Option<f64>>, CheckError> {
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
pub(super) fn cell_matches(cell: &Cell, want: &Scalar) -> bool {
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
pub(super) struct Selection {
    pub(super) usable: Vec<usize>,
    pub(super) failed: Vec<usize>,
}

pub(super) fn select(s: &Summary, check: &Check) -> Result<Selection, CheckError> {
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

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use polars::prelude::*;

    use super::super::fixtures::{one, run};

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
        assert!(r[0].passed() && r[0].value.contains("skipped, no x: c"), "{r:?}");
        let z = one("{ name: z, kind: bounds, expr: z, min: 0 }");
        let r = run(&[z], &df, &HashMap::new());
        assert!(r.iter().all(|x| !x.passed() && x.value == "missing z"), "{r:?}");
    }
}
