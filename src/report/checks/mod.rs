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
//! A check stating a figure or claim of the paper that is known not to be reproduced carries
//! `known_deviation: "<why, with the measured value>"`: its failing results are
//! [`CheckStatus::Deviation`], reported apart and not failing the run, and once none fails every
//! result is a failure asking for the mark to be removed (a strict mark, so none outlives its
//! cause). Balances, physical bounds and verification checks are never marked.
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

use crate::report::table::{strings, text_table};

pub use definition::{Check, CheckError, CheckResult, CheckStatus, ChecksConfig, Direction, Scalar};
use evaluate::evaluate_one;
use selection::Summary;

/// Evaluates all checks, in order, each with its `known_deviation` mark applied. Bounds/equals give one
/// result per usable case (or one failing result if there is none); the other kinds give one result each.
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

/// The results as a DataFrame with columns `check`, `cases`, `value`, `expected` (strings), `pass`
/// (bool: true for a pass only, so readers of the older files count a deviation as not passing),
/// `status` (`pass`, `fail` or `deviation`) and `known_deviation` (the check's mark, empty if none).
pub fn results_frame(r: &[CheckResult]) -> DataFrame {
    let col = |f: fn(&CheckResult) -> &str| r.iter().map(|x| f(x).to_string()).collect::<Vec<_>>();
    df!(
        "check" => col(|x| &x.check),
        "cases" => col(|x| &x.cases),
        "value" => col(|x| &x.value),
        "expected" => col(|x| &x.expected),
        "pass" => r.iter().map(|x| x.passed()).collect::<Vec<_>>(),
        "status" => col(|x| x.status.as_str()),
        "known_deviation" => col(|x| x.known_deviation.as_deref().unwrap_or_default()),
    )
    .expect("columns have equal length")
}

/// The results back from a [`results_frame`] as `checks.csv` keeps it. A file written before
/// the `status` column existed has `pass` only: a result is then a pass or a failure.
pub fn results_from_frame(df: &DataFrame) -> PolarsResult<Vec<CheckResult>> {
    let text = |name: &str| strings(df.column(name)?);
    let optional = |name: &str| match df.column(name) {
        Ok(c) => strings(c).map(Some),
        Err(_) => Ok(None),
    };
    let (check, cases, value, expected) = (text("check")?, text("cases")?, text("value")?, text("expected")?);
    let status: Vec<CheckStatus> = match optional("status")? {
        Some(words) => words
            .iter()
            .map(|w| {
                CheckStatus::from_word(w)
                    .ok_or_else(|| polars_err!(ComputeError: "status `{w}`: expected pass, fail or deviation"))
            })
            .collect::<PolarsResult<_>>()?,
        None => text("pass")?
            .iter()
            .map(|p| {
                if p == "true" {
                    CheckStatus::Pass
                } else {
                    CheckStatus::Fail
                }
            })
            .collect(),
    };
    let marks = optional("known_deviation")?.unwrap_or_else(|| vec![String::new(); df.height()]);
    Ok((0..df.height())
        .map(|i| CheckResult {
            check: check[i].clone(),
            cases: cases[i].clone(),
            value: value[i].clone(),
            expected: expected[i].clone(),
            status: status[i],
            known_deviation: Some(marks[i].clone()).filter(|m| !m.is_empty()),
            // Read back for display only: the marks were applied when the file was written.
            unmeasured: false,
        })
        .collect())
}

/// Aligned plain-text table of the results, a line counting passed, known-deviation and failed
/// result rows, then each known deviation with its reason. Long case lists are shortened (the full
/// list is in [`results_frame`]).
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
            vec![
                x.check.clone(),
                cases,
                x.value.clone(),
                x.expected.clone(),
                x.status.as_str().to_uppercase(),
            ]
        })
        .collect();
    let mut s = text_table(&["check", "cases", "value", "expected", "status"], &rows);
    let count = |status| r.iter().filter(|x| x.status == status).count();
    let deviations = count(CheckStatus::Deviation);
    s += &format!(
        "checks: {} passed, {deviations} known deviation{}, {} failed\n",
        count(CheckStatus::Pass),
        if deviations == 1 { "" } else { "s" },
        count(CheckStatus::Fail)
    );
    // One line per marked check, with the cases of its deviating rows.
    let mut listed: Vec<(&str, Vec<&str>, &str)> = Vec::new();
    for x in r.iter().filter(|x| x.status == CheckStatus::Deviation) {
        match listed.iter_mut().find(|(check, ..)| *check == x.check) {
            Some((_, cases, _)) => cases.push(&x.cases),
            None => listed.push((
                &x.check,
                vec![&x.cases],
                x.known_deviation.as_deref().unwrap_or_default(),
            )),
        }
    }
    if !listed.is_empty() {
        s += "known deviations (not counted as failures):\n";
        for (check, cases, why) in listed {
            s += &format!("  {check} ({}): {why}\n", cases.join(", "));
        }
    }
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
    use super::fixtures::{config, good_summary, one, run, series};
    use super::*;

    #[test]
    fn frame_and_table() {
        let r = run(&config(), &good_summary(), &series(0.6));
        let f = results_frame(&r);
        assert_eq!(
            f.get_column_names_str(),
            [
                "check",
                "cases",
                "value",
                "expected",
                "pass",
                "status",
                "known_deviation"
            ]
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
        let counts = format!("checks: {} passed, 0 known deviations, 1 failed\n", r.len() - 1);
        assert!(t.contains("FAIL") && t.ends_with(&counts), "{t}");
    }

    #[test]
    fn results_read_back_from_the_frame_and_from_older_files() {
        let mut checks = config();
        checks[4] = one(
            "{ name: pA higher, kind: ordering, series: pw_A_mpa, higher: kn=480, lower: kn=0, \
             known_deviation: 'lies above' }",
        );
        let r = run(&checks, &good_summary(), &series(0.6));
        assert_eq!(results_from_frame(&results_frame(&r)).unwrap(), r);
        // A checks.csv from before the status column: pass only.
        let old = results_frame(&r).drop_many(["status", "known_deviation"]);
        let back = results_from_frame(&old).unwrap();
        let status: Vec<CheckStatus> = back.iter().map(|x| x.status).collect();
        let want: Vec<CheckStatus> = r
            .iter()
            .map(|x| {
                if x.passed() {
                    CheckStatus::Pass
                } else {
                    CheckStatus::Fail
                }
            })
            .collect();
        assert_eq!(status, want);
        assert!(back.iter().all(|x| x.known_deviation.is_none()));
    }

    #[test]
    fn deviations_are_counted_and_listed_apart_with_their_reason() {
        let mut checks = config();
        // The example's ordering, failing on a lifted lower curve, marked.
        checks[4] = one(
            "{ name: pA higher, kind: ordering, series: pw_A_mpa, higher: kn=480, lower: kn=0, \
             known_deviation: 'pA(kn=0) lies 0.1 MPa above from 5000 s (run 7)' }",
        );
        let r = run(&checks, &good_summary(), &series(0.6));
        let status: Vec<CheckStatus> = r.iter().map(|x| x.status).collect();
        assert_eq!(status[..9], [CheckStatus::Pass; 9]);
        assert_eq!(status[9], CheckStatus::Deviation);
        let f = results_frame(&r);
        let text = |c: &str| f.column(c).unwrap().str().unwrap().get(9).unwrap().to_string();
        assert_eq!(text("status"), "deviation");
        assert_eq!(
            text("known_deviation"),
            "pA(kn=0) lies 0.1 MPa above from 5000 s (run 7)"
        );
        assert_eq!(f.column("pass").unwrap().bool().unwrap().get(9), Some(false));
        assert_eq!(f.column("status").unwrap().str().unwrap().get(0), Some("pass"));
        assert_eq!(f.column("known_deviation").unwrap().str().unwrap().get(0), Some(""));
        let t = print_table(&r);
        assert!(t.contains("DEVIATION"), "{t}");
        assert!(
            t.ends_with(
                "checks: 9 passed, 1 known deviation, 0 failed\n\
                 known deviations (not counted as failures):\n  \
                 pA higher (k480, k0): pA(kn=0) lies 0.1 MPa above from 5000 s (run 7)\n"
            ),
            "{t}"
        );
    }
}
