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

mod definition;
mod evaluate;
mod expr;
mod selection;

use std::collections::HashMap;

use polars::prelude::*;

use crate::report::table::text_table;

pub use definition::{Check, CheckError, CheckResult, ChecksConfig, Direction, Scalar};
use evaluate::evaluate_one;
use selection::Summary;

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

/// Study examples and summaries shared by the tests of the submodules.
#[cfg(test)]
pub(super) mod fixtures {
    use std::collections::HashMap;

    use polars::prelude::*;

    use super::{evaluate, Check, CheckResult, ChecksConfig};

    pub const EXAMPLE: &str = r#"
checks:
  - { name: "peak steps with sigma0", kind: slope, x: sigma0_mpa, y: peak1_mpa, expected: 1.0, tolerance: 0.15 }
  - { name: "length falls with sigma0", kind: monotonic, x: sigma0_mpa, y: fracture_length_mm, direction: decreasing }
  - { name: "first peak just above total stress", kind: bounds, expr: "peak1_mpa - (1 + sigma0_mpa)", min: 0.0, max: 1.0 }
  - { name: "(7,5) turns vertical", kind: equals, column: orientation, value: vertical, cases: ["7-5"] }
  - { name: "stiffer boundary keeps pA higher", kind: ordering, series: pw_A_mpa, higher: "kn=480", lower: "kn=0", from: 5000, to: 20000 }
"#;

    pub fn config() -> Vec<Check> {
        serde_yaml::from_str::<ChecksConfig>(EXAMPLE).unwrap().checks
    }

    pub fn one(yaml: &str) -> Check {
        serde_yaml::from_str(yaml).unwrap()
    }

    /// A summary consistent with every check of the example (plus one failed case with garbage values).
    pub fn good_summary() -> DataFrame {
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

    pub fn series(shift_low: f64) -> HashMap<String, DataFrame> {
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

    pub fn run(checks: &[Check], df: &DataFrame, ts: &HashMap<String, DataFrame>) -> Vec<CheckResult> {
        evaluate(checks, df, ts).unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::fixtures::{config, good_summary, run, series};
    use super::*;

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
